"""The analysis functions give the analysis commands' numbers."""

import json
import math

import pytest

import rotpend


def test_equilibria_equal_the_cli_json(cli, tmp_path):
    expected = json.loads(cli(["equilibria", "--preset", "4", "--json"], tmp_path).stdout)
    assert rotpend.equilibria(rotpend.Scenario.preset(4)) == expected
    stable = [e for e in expected if e["kind"] == "stable"]
    assert len(stable) == 2 and abs(abs(stable[0]["theta1"]) - 0.6861586314) < 1e-9


def test_bifurcation_finds_the_critical_spins(cli, tmp_path):
    expected = json.loads(cli(["bifurcation", "--preset", "1", "--pole-rate", "0:12", "--json", "--out", "b"], tmp_path).stdout)
    got = rotpend.bifurcation(rotpend.Scenario.preset(1), pole_rate=(0, 12), steps=400)
    for steps in [0, -1, 2.5]:
        with pytest.raises(rotpend.ScenarioError, match="^steps: must be a whole number ≥ 1"):
            rotpend.bifurcation(rotpend.Scenario.preset(1), steps=steps)
    assert [c["pole_rate"] for c in got["critical"]] == [c["pole_rate"] for c in expected]
    rates = [round(c["pole_rate"], 9) for c in got["critical"]]
    assert rates == [2.680114012, 3.93897985, 4.891230284, 7.18867087]
    assert all(len(b["pole_rate"]) == len(b["theta1"]) == len(b["kind"]) for b in got["branches"])


def test_lyapunov_equals_the_cli_and_sums_to_the_trace(cli, tmp_path):
    expected = json.loads(cli(["lyapunov", "--preset", "4", "--t-end", "100", "--json", "--out", "l"], tmp_path).stdout)
    got = rotpend.lyapunov(rotpend.Scenario.preset(4), t_end=100)
    assert got["exponents"] == expected["exponents"]
    assert math.isclose(got["sum"], got["mean_minus_trace"], rel_tol=0.05)
    assert got["history"]["exponents"].shape == (200, 4)
    with pytest.raises(rotpend.ScenarioError, match="t_end"):
        rotpend.lyapunov(rotpend.Scenario.preset(4), t_end=-1)
