"""Scenarios: keys round-trip, bad input raises the CLI's message, long calls release the GIL
and answer Ctrl-C."""

import math
import threading
import time
import _thread

import numpy as np
import pytest

import rotpend


def test_presets_by_number_and_name():
    assert rotpend.Scenario.preset(3) == rotpend.Scenario.preset("report-03")
    assert rotpend.Scenario.preset(9).get("model.pole_rate") == 2 * math.pi
    with pytest.raises(rotpend.ScenarioError, match="numbered 1 to 10"):
        rotpend.Scenario.preset(11)
    for wrong in (3.0, None, [3], True):
        with pytest.raises(TypeError, match="preset: expected a number 1…10 or a name"):
            rotpend.Scenario.preset(wrong)


def test_a_choice_of_the_wrong_type_names_the_choices():
    with pytest.raises(rotpend.ScenarioError, match='simulate.integrator: invalid type: integer `3`, expected one of "rk4"'):
        rotpend.Scenario.preset(3).with_({"simulate.integrator": 3})


@pytest.mark.parametrize("number", range(1, 11))
def test_every_key_round_trips(number, tmp_path):
    sc = rotpend.Scenario.preset(number)
    values = sc.to_dict()
    assert set(values) <= set(rotpend.Scenario.keys())
    # Every value set back gives the same scenario; the TOML text loads back the same.
    assert sc.with_(values) == sc
    assert rotpend.Scenario.from_toml(sc.to_toml()) == sc
    path = tmp_path / "s.toml"
    path.write_text(sc.to_toml())
    assert rotpend.Scenario.from_toml(str(path)) == sc
    for key, value in values.items():
        assert sc.get(key) == value, key
        if isinstance(value, float):
            changed = sc.with_({key: value * 0.5 + 0.25}) if key != "model.damping.c12" else None
            if changed is not None:
                assert changed.get(key) == value * 0.5 + 0.25, key


def test_scenarios_pickle_and_a_missing_file_says_so(tmp_path):
    import pickle

    sc = rotpend.Scenario.preset(4).with_({"model.pole_rate": "2*pi"})
    back = pickle.loads(pickle.dumps(sc))
    assert back == sc and back.name == "report-04"
    with pytest.raises(rotpend.ScenarioError, match="no such file"):
        rotpend.Scenario.from_toml(str(tmp_path / "scenaro.toml"))
    with pytest.raises(rotpend.ScenarioError, match="is a folder, not a file"):
        rotpend.Scenario.from_toml(str(tmp_path))
    # Blank text is an empty file, every key at its default (as `rotpend run empty.toml`).
    assert rotpend.Scenario.from_toml("").to_dict() == rotpend.Scenario().to_dict()


def test_keyword_and_nested_construction():
    a = rotpend.Scenario(**{"model.pole_rate": "pi", "initial.theta1": "60 deg"})
    b = rotpend.Scenario(model={"pole_rate": math.pi}, initial={"theta1": "pi/3"})
    assert a == b
    # Expressions are correctly rounded: "60 deg" is the double nearest π/3, which Python's
    # math.pi / 3 (rounded twice) is not.
    assert a.get("initial.theta1") == 1.0471975511965979 != math.pi / 3
    assert rotpend.Scenario(model={"link2": {"m": 0.5}}).get("model.link2.j") == 0.5 / 12, "j follows the mass"
    assert rotpend.Scenario().get("model.g") == 9.81


BAD = [
    ({"model.g": float("nan")}, ["--set", "model.g=nan"]),
    ({"model.pole_rte": 1}, ["--set", "model.pole_rte=1"]),
    ({"model.link2.m": -1}, ["--set", "model.link2.m=-1"]),
    ({"model.pole_rate": "2*"}, ["--set", "model.pole_rate=2*"]),
    ({"simulate.t_end": 0}, ["--set", "simulate.t_end=0"]),
    ({"model.damping.kind": "viscous"}, ["--set", "model.damping.kind=viscous"]),
    ({"model.pole_rate": "(" * 500 + "1" + ")" * 500}, ["--set", "model.pole_rate=" + "(" * 500 + "1" + ")" * 500]),
]


@pytest.mark.parametrize("values,flags", BAD)
def test_bad_input_raises_the_cli_message(values, flags, cli, tmp_path):
    done = cli(["run", "--preset", "3", *flags], tmp_path, check=False)
    assert done.returncode == 2
    message = done.stderr.strip().removeprefix("error: ")
    with pytest.raises(rotpend.ScenarioError) as caught:
        rotpend.Scenario.preset(3).with_(values)
    # The same message, but where the command line names its flag Python names the scenario.
    assert str(caught.value) == message.replace(f"--set {flags[1]}: ", "preset 3: ", 1)
    assert "--set" not in str(caught.value)
    assert isinstance(caught.value, ValueError)


def test_a_bad_key_names_the_scenario_it_was_set_on():
    says = r": model.pole_rte: unknown key; did you mean `model.pole_rate`\?$"
    with pytest.raises(rotpend.ScenarioError, match="^scenario" + says):
        rotpend.Scenario.from_toml("[model]\npole_rate = 1.0\n").with_({"model.pole_rte": 2})
    with pytest.raises(rotpend.ScenarioError, match=r"^Scenario\(\.\.\.\)" + says):
        rotpend.Scenario(**{"model.pole_rte": 2})


@pytest.mark.parametrize("value, says", [([1, 2], "cannot use a list as"), (None, "cannot use None as"),
                                         (10**400, "cannot use an integer too large for a double as")])
def test_a_value_that_is_no_scenario_value_names_its_key(value, says):
    with pytest.raises(rotpend.ScenarioError, match=f"^model.g: {says} a scenario value"):
        rotpend.Scenario(**{"model.g": value})


def test_a_nan_in_a_matrix_is_named_as_the_cli_names_it():
    values = {"model.damping.kind": "matrix", "model.damping.matrix": [[float("nan"), 0.0], [0.0, 0.0]]}
    with pytest.raises(rotpend.ScenarioError, match="model.damping.matrix.*must be a finite number"):
        rotpend.Scenario(**values)


def test_a_failed_integration_says_t_and_h():
    sc = rotpend.Scenario.preset(5).with_({"simulate.max_steps": 10})
    with pytest.raises(rotpend.IntegrationError, match=r"step budget of 10 steps exhausted at t = "):
        rotpend.simulate(sc)


def test_long_calls_release_the_gil():
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        time.sleep(0.05)
        before = len(ticks)
        started = time.perf_counter()
        rotpend.sweep(rotpend.Scenario.preset(3), grid={"initial.theta1": np.linspace(0, 3, 200)}, metric="lyapunov", t_end=20)
        elapsed = time.perf_counter() - started
    finally:
        stop.set()
        t.join()
    during = len(ticks) - before
    assert elapsed > 0.1, "the sweep must take long enough to tell"
    # The counting thread kept running while the sweep worked (about one tick per ms).
    assert during > 0.3 * elapsed / 0.001 * 0.5, (during, elapsed)


def test_ctrl_c_stops_a_long_call_within_a_second():
    sc = rotpend.Scenario.preset(3)
    huge = {"initial.theta1": np.linspace(-3, 3, 2000), "initial.theta2": np.linspace(-3, 3, 2000)}
    for call in (
        lambda: rotpend.sweep(sc, grid=huge, metric="lyapunov", t_end=50),
        lambda: rotpend.simulate(sc.with_({"simulate.rtol": 1e-13, "simulate.atol": 1e-13}), t_end=1e6, dt_out=1e3),
        lambda: rotpend.lyapunov(sc, t_end=1e7),
    ):
        timer = threading.Timer(0.3, _thread.interrupt_main)
        started = time.perf_counter()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            call()
        assert time.perf_counter() - started < 0.3 + 1.0
        timer.join()
