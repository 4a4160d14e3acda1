"""The real rig from Python: named examples, the pole's columns, drives set by key, folds."""

import math

import numpy as np
import pytest

import rotpend


def test_named_examples_open_and_run_like_the_cli(cli, tmp_path):
    for name in ("spin-up", "motor", "free-pole", "hub-offset"):
        assert rotpend.Scenario.preset(name).get("name") == name
    cli(["run", "--preset", "motor", "--t-end", "3", "--video", "none", "--out", "m"], tmp_path)
    run = rotpend.simulate(rotpend.Scenario.preset("motor"), t_end=3)
    lines = (tmp_path / "m" / "trajectory.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert header == list(rotpend.COLUMNS)
    assert header[15:] == ["pole_angle", "pole_rate", "angular_momentum", "hinge1_stuck", "hinge2_stuck"]
    last = [float(x) if x else math.nan for x in lines[-1].split(",")]
    for name, value in zip(header, last):
        got = getattr(run, name)[-1]
        assert (math.isnan(value) and math.isnan(got)) or got == value, name
    assert run.pole_rate[0] == 0.0 and run.pole_rate[-1] > 2.0, "the motor spins the pole up"
    with pytest.raises(rotpend.ScenarioError, match="spin-up, motor, free-pole, hub-offset"):
        rotpend.Scenario.preset("spin-dn")


def test_h_is_undefined_while_the_rate_varies_and_a_free_pole_keeps_its_momentum():
    spin_up = rotpend.simulate(rotpend.Scenario.preset("spin-up"), t_end=6)
    assert np.isnan(spin_up.jacobi).all()
    assert spin_up.summary["max_jacobi_drift"] is None and spin_up.summary["drive"] == "ramp"
    free = rotpend.simulate(rotpend.Scenario.preset("free-pole"), t_end=10, rtol=1e-12, atol=1e-12)
    assert np.ptp(free.angular_momentum) < 1e-9 * abs(free.angular_momentum[0])
    assert np.ptp(free.energy) < 1e-8 * abs(free.energy).max()
    assert free.pole_rate.min() < 0.95 * 2 * math.pi, "the links slow the pole"


def test_drives_are_set_by_key_and_bad_ones_raise():
    sc = rotpend.Scenario.preset(3).with_({"model.pole.kind": "expression", "model.pole.rate": "pi*min(t/5, 1)"})
    run = rotpend.simulate(sc, t_end=6, dt_out=0.5)
    assert np.allclose(run.pole_rate, math.pi * np.minimum(run.t / 5, 1), rtol=0, atol=1e-15)
    # φ = ∫Ω: π t²/10 up to 5 s, then 5π/2 + π (t − 5).
    phi = np.where(run.t < 5, math.pi * run.t**2 / 10, 2.5 * math.pi + math.pi * (run.t - 5))
    assert np.allclose(run.pole_angle, phi, rtol=0, atol=1e-9)
    with pytest.raises(rotpend.ScenarioError, match="model.pole.inertia"):
        rotpend.Scenario.preset(3).with_({"model.pole.kind": "free", "model.pole.inertia": -1})
    with pytest.raises(rotpend.ScenarioError, match="needs a constant pole rate"):
        rotpend.equilibria(rotpend.Scenario.preset("spin-up"))


def test_an_offset_gives_folds_and_every_new_key_is_a_sweep_axis():
    got = rotpend.bifurcation(rotpend.Scenario.preset("hub-offset"), pole_rate=(0, 12), steps=400)
    assert got["critical"] and all(c["type"] == "fold" for c in got["critical"])
    table = rotpend.sweep(
        rotpend.Scenario.preset("spin-up"),
        grid={"model.hub_offset": [0.0, 0.3], "model.pole.to": [2.0, 6.0]},
        metric="final-state",
        t_end=2,
    )
    assert table.shape == (2, 2)


def test_dry_friction_sticks_exactly_and_the_stuck_flags_say_when():
    sc = rotpend.Scenario.preset(1).with_({
        "model.dry_friction.hinge1": 1.5,
        "model.dry_friction.hinge2": 0.8,
        "initial.theta1": 1.2,
        "initial.theta2": 0.4,
    })
    run = rotpend.simulate(sc, t_end=15)
    stuck = (run.hinge1_stuck == 1) & (run.hinge2_stuck == 1)
    assert stuck[-1] and not stuck[0]
    rest = np.argmax(stuck & np.flip(np.cumprod(np.flip(stuck)).astype(bool)))
    assert (run.theta1_dot[rest:] == 0).all() and (run.theta2_dot[rest:] == 0).all()
    assert run.summary["dry_friction"]["at_rest_from"] > 0.5
    assert run.summary["energy_balance_residual"] < 1e-7
    with pytest.raises(rotpend.ScenarioError, match="model.dry_friction.hinge1"):
        rotpend.Scenario.preset(1).with_({"model.dry_friction.hinge1": -1})
