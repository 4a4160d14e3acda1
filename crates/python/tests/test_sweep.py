"""Sweeps equal `rotpend sweep`'s CSV; shards merge back, also when Dask runs them."""

import csv
import warnings

import numpy as np
import pytest

import rotpend


def cli_sweep(cli, tmp_path, args, out):
    cli(["sweep", *args, "--out", out, "--quiet"], tmp_path)
    with open(tmp_path / out / "sweep.csv", newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.filterwarnings("ignore:report-04 integrates with dop853:UserWarning")  # the preset's own method, on purpose
@pytest.mark.parametrize(
    "metric,t_end,column",
    [("final-state", "8", "outcome"), ("flip-time", "5", "flip_time"), ("lyapunov", "5", "lambda_max"), ("jacobi-drift", "2", "jacobi_drift")],
)
def test_sweep_equals_the_cli_csv(metric, t_end, column, cli, tmp_path):
    rows = cli_sweep(
        cli,
        tmp_path,
        ["--preset", "4", "--grid", "initial.theta1=-pi:pi:9", "--grid", "initial.theta2=-2:2:7", "--metric", metric, "--t-end", t_end],
        "cli",
    )
    grid = {"initial.theta1": rotpend.grid(-np.pi, np.pi, 9), "initial.theta2": rotpend.grid(-2, 2, 7)}
    got = rotpend.sweep(rotpend.Scenario.preset(4), grid=grid, metric=metric, t_end=float(t_end))
    assert got.shape == (9, 7)
    for r in rows:
        i = int(r["index"])
        i1, i2 = i % 9, i // 9
        assert float(r["initial.theta1"]) == grid["initial.theta1"][i1]
        assert float(r["initial.theta2"]) == grid["initial.theta2"][i2]
        value = got[i1, i2]
        if metric == "final-state":
            assert value == r[column]
        elif r[column] == "":
            assert np.isnan(value)
        else:
            assert value == float(r[column]), (i, value, r[column])


@pytest.mark.filterwarnings("ignore:report-04 integrates with dop853:UserWarning")  # the preset's own method, on purpose
def test_shards_merge_into_the_whole_and_threads_do_not_matter():
    sc = rotpend.Scenario.preset(4)
    grid = {"initial.theta1": np.linspace(-3, 3, 11), "initial.theta2": np.linspace(-2, 2, 5)}
    whole = rotpend.sweep(sc, grid=grid, metric="final-state", t_end=6, threads=2)
    assert np.array_equal(whole, rotpend.sweep(sc, grid=grid, metric="final-state", t_end=6, threads=1))
    parts = [rotpend.sweep(sc, grid=grid, metric="final-state", t_end=6, shard=(k, 3)) for k in (3, 1, 2)]
    assert np.array_equal(rotpend.merge(parts), whole)
    with pytest.raises(rotpend.ScenarioError, match="missing"):
        rotpend.merge(parts[:2])
    with pytest.raises(rotpend.ScenarioError, match="twice"):
        rotpend.merge([parts[0], parts[0], parts[1]])
    with pytest.raises(rotpend.ScenarioError, match="not a shard"):
        rotpend.merge([whole_part := rotpend.sweep(sc, grid=grid, metric="final-state", t_end=6, shard=(1, 1)), parts[1]])
    assert whole_part.shard == (1, 1)
    other = rotpend.sweep(sc, grid=grid, metric="flip-time", t_end=6, shard=(1, 3))
    with pytest.raises(rotpend.ScenarioError, match="different sweeps"):
        rotpend.merge([parts[1], other, parts[2]])


def test_grid_refuses_what_the_cli_refuses():
    assert list(rotpend.grid(0, 1, 1)) == [0.0] and list(rotpend.grid(0, 1, 3)) == [0.0, 0.5, 1.0]
    for n in [0, -1, 2.5, True]:
        with pytest.raises(rotpend.ScenarioError, match="grid: N must be a whole number"):
            rotpend.grid(0, 1, n)
    with pytest.raises(rotpend.ScenarioError, match="grid: the ends must be finite"):
        rotpend.grid(0, float("nan"), 3)


def test_bad_sweeps_say_why():
    sc = rotpend.Scenario.preset(3)
    with pytest.raises(rotpend.ScenarioError, match="did you mean"):
        rotpend.sweep(sc, grid={"model.pole_rat": [1, 2]}, metric="lyapunov")
    with pytest.raises(rotpend.ScenarioError, match="is not a number"):
        rotpend.sweep(sc, grid={"model.damping.kind": [1, 2]}, metric="lyapunov")
    with pytest.raises(rotpend.ScenarioError, match="unknown metric"):
        rotpend.sweep(sc, grid={"model.pole_rate": [1, 2]}, metric="energy")
    with pytest.raises(rotpend.ScenarioError, match="model.link1.m"):
        rotpend.sweep(sc, grid={"model.link1.m": [-1, 1]}, metric="lyapunov")
    with pytest.raises(rotpend.ScenarioError, match="shard"):
        rotpend.sweep(sc, grid={"model.pole_rate": [1, 2]}, metric="lyapunov", shard=(3, 2))
    for bad in [{"threads": -1}, {"threads": 0}, {"shard": (-1, 2)}]:
        name = next(iter(bad))
        with pytest.raises(rotpend.ScenarioError, match=f"^{name}: must be a whole number ≥ 1"):
            rotpend.sweep(sc, grid={"model.pole_rate": [1, 2]}, metric="lyapunov", **bad)
    # The metrics that need a smooth flow refuse dry friction, in the scenario or on an axis, as
    # `rotpend sweep` does (before any point runs); jacobi-drift refuses a varying drive.
    dry = rotpend.Scenario.preset("dry-friction")
    for metric in ["lyapunov", "flip-time", "jacobi-drift"]:
        with pytest.raises(rotpend.ScenarioError, match=f"^metric={metric}: not available with dry friction"):
            rotpend.sweep(dry, grid={"initial.theta1": [0.0, 0.5]}, metric=metric, t_end=1)
        with pytest.raises(rotpend.ScenarioError, match="not available with dry friction"):
            rotpend.sweep(sc, grid={"model.dry_friction.hinge1": [0.0, 0.5]}, metric=metric, t_end=1)
        with pytest.raises(rotpend.ScenarioError, match="not available with dry friction"):
            rotpend.sweep(sc, grid={"model.dry_friction.hinge1": [0.0, 0.5, 0.0]}, metric=metric, t_end=1)
    with pytest.raises(rotpend.ScenarioError, match="^metric=jacobi-drift: the Jacobi integral is only conserved"):
        rotpend.sweep(rotpend.Scenario.preset("spin-up"), grid={"initial.theta1": [0.0, 0.5]}, metric="jacobi-drift")


@pytest.mark.filterwarnings("ignore:report-04 integrates with dop853:UserWarning")  # the preset's own method, on purpose
def test_dask_runs_the_shards_and_merge_equals_one_process():
    distributed = pytest.importorskip("distributed")
    sc = rotpend.Scenario.preset(4)
    grid = {"initial.theta1": np.linspace(-3, 3, 9), "initial.theta2": np.linspace(-2, 2, 6)}
    whole = rotpend.sweep(sc, grid=grid, metric="final-state", t_end=6)
    n = 4
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            futures = client.map(
                lambda k: rotpend.sweep(sc, grid=grid, metric="final-state", t_end=6, shard=(k, n), threads=1),
                range(1, n + 1),
            )
            parts = client.gather(futures)
    assert np.array_equal(rotpend.merge(parts), whole)


def test_final_state_sweeps_on_simd_lanes_equal_the_cli_and_do_not_depend_on_threads(cli, tmp_path):
    # `auto` at 1e-8 runs Vern9, which integrates the points in batches on SIMD lanes; 300
    # points make two batches, and the torus includes starts that never settle.
    tol = {"simulate.integrator": "auto", "simulate.rtol": 1e-8, "simulate.atol": 1e-8}
    sc = rotpend.Scenario.preset(4).with_(tol)
    rows = cli_sweep(
        cli,
        tmp_path,
        [
            "--preset", "4",
            "--set", 'simulate.integrator="auto"', "--set", "simulate.rtol=1e-8", "--set", "simulate.atol=1e-8",
            "--grid", "initial.theta1=-pi:pi:20", "--grid", "initial.theta2=-pi:pi:15",
            "--metric", "final-state", "--t-end", "6",
        ],
        "lanes",
    )
    grid = {"initial.theta1": rotpend.grid(-np.pi, np.pi, 20), "initial.theta2": rotpend.grid(-np.pi, np.pi, 15)}
    got = rotpend.sweep(sc, grid=grid, metric="final-state", t_end=6, threads=2)
    assert len(rows) == 300
    for r in rows:
        i = int(r["index"])
        assert got[i % 20, i // 20] == r["outcome"], i
    assert np.array_equal(got, rotpend.sweep(sc, grid=grid, metric="final-state", t_end=6, threads=1))
    parts = [rotpend.sweep(sc, grid=grid, metric="final-state", t_end=6, shard=(k, 2)) for k in (1, 2)]
    assert np.array_equal(rotpend.merge(parts), got)


def test_a_sweep_that_could_run_on_simd_lanes_says_how():
    # The preset names dop853; `auto` would run Vern9 on lanes: a UserWarning at the caller's line.
    grid = {"initial.theta1": np.linspace(-3, 3, 4), "initial.theta2": [0.5]}
    with pytest.warns(UserWarning, match=r'with scenario\.with_\(\{"simulate\.integrator": "auto"\}\) this sweep would run on SIMD lanes') as seen:
        rotpend.sweep(rotpend.Scenario.preset(4), grid=grid, metric="final-state", t_end=2)
    assert [w.filename for w in seen] == [__file__]
    assert "report-04 integrates with dop853" in str(seen[0].message)
    # Already on lanes, another metric, or a swept model parameter: no warning.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rotpend.sweep(rotpend.Scenario.preset(4).with_({"simulate.integrator": "auto"}), grid=grid, metric="final-state", t_end=2)
        rotpend.sweep(rotpend.Scenario.preset(4), grid=grid, metric="flip-time", t_end=2)
        rotpend.sweep(rotpend.Scenario.preset(4), grid={"model.pole_rate": [2.0, 3.0]}, metric="final-state", t_end=2)
