"""`simulate` gives exactly the numbers `rotpend run` writes, for every preset."""

import csv
import json

import numpy as np
import pytest

import rotpend


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: np.array([float(r[i]) for r in body]) for i, name in enumerate(header)}


@pytest.mark.parametrize("number", range(1, 11))
def test_simulate_equals_the_cli_csv_bit_for_bit(number, cli, tmp_path):
    cli(["run", "--preset", str(number), "--video", "none", "--out", "run"], tmp_path)
    expected = read_csv(tmp_path / "run" / "trajectory.csv")
    run = rotpend.simulate(rotpend.Scenario.preset(number))
    assert list(expected) == list(rotpend.COLUMNS) == list(run.columns)
    for name, values in expected.items():
        got = getattr(run, name)
        assert got.dtype == np.float64 and got.shape == values.shape
        # Bit for bit: the CSV holds round-trip decimal text of the same doubles.
        assert np.array_equal(got.view(np.uint64), values.view(np.uint64)), name
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    for key in ("max_jacobi_drift", "energy_balance_residual", "energy_range", "statistics", "final", "final_equilibrium"):
        assert run.summary[key] == summary[key], key


def test_keyword_overrides_match_the_cli_flags(cli, tmp_path):
    cli(["run", "--preset", "4", "--t-end", "3", "--dt-out", "0.05", "--integrator", "dopri5", "--rtol", "1e-9",
         "--video", "none", "--out", "run"], tmp_path)
    expected = read_csv(tmp_path / "run" / "trajectory.csv")
    run = rotpend.simulate(rotpend.Scenario.preset(4), t_end=3, dt_out=0.05, integrator="dopri5", rtol=1e-9)
    assert np.array_equal(run.theta2, expected["theta2"])
    assert run.summary["integrator"]["method"] == "dopri5"


def test_save_writes_the_cli_files(cli, tmp_path):
    cli(["run", "--preset", "2", "--t-end", "2", "--video", "none", "--out", "cli"], tmp_path)
    run = rotpend.simulate(rotpend.Scenario.preset(2), t_end=2)
    out = run.save(tmp_path / "py", video="none")
    for name in ("trajectory.csv", "scenario.toml", "states.svg", "energy.svg", "states.png", "energy.png", "summary.json"):
        assert (tmp_path / "py" / name).is_file(), name
    assert (tmp_path / "py" / "trajectory.csv").read_bytes() == (tmp_path / "cli" / "trajectory.csv").read_bytes()
    assert out.endswith("py")


def test_pandas_frame_and_repr(tmp_path):
    pd = pytest.importorskip("pandas")
    run = rotpend.simulate(rotpend.Scenario.preset(4), t_end=1)
    frame = run.to_pandas()
    assert isinstance(frame, pd.DataFrame) and frame.index.name == "t"
    assert list(frame.columns) == list(rotpend.COLUMNS)[1:]
    assert frame["theta1"].iloc[-1] == run.theta1[-1]
    assert "report-04" in repr(run)
    page = run._repr_html_()
    assert "<table>" in page and "data:image/gif;base64," in page and "energy balance" in page


@pytest.mark.parametrize("name, drive, start", [("spin-up", "ramp", 0.0), ("motor", "free", 0.0),
                                                 ("free-pole", "free", 2 * np.pi)])
def test_a_run_whose_pole_rate_varies_displays_in_a_notebook(name, drive, start):
    run = rotpend.simulate(rotpend.Scenario.preset(name), t_end=1)
    rows = dict(run._summary_rows())
    assert f"pole ({drive})" in rows and "Ω" not in rows and "max |h − h(0)|" not in rows, rows
    assert rows[f"pole ({drive})"].startswith(f"Ω {start:.4f} → "), rows
    page = run._repr_html_()
    assert "data:image/gif;base64," in page and "energy balance" in page


def test_an_output_path_that_cannot_be_written_raises_os_error(tmp_path):
    run = rotpend.simulate(rotpend.Scenario.preset(3), t_end=0.5)
    (tmp_path / "file").write_text("x")
    with pytest.raises(OSError, match=f"^{tmp_path / 'file' / 'run'}: cannot create the output folder"):
        run.save(tmp_path / "file" / "run", video="none")
    with pytest.raises(OSError, match=f"^{tmp_path / 'file' / 'a.gif'}: "):
        rotpend.animate(run, tmp_path / "file" / "a.gif", size=(64, 64))
    # A folder of the user's own is refused, not replaced, and stays as it was.
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep")
    with pytest.raises(OSError, match="holds files rotpend did not write \\(notes.txt\\)"):
        run.save(tmp_path / "mine", video="none")
    assert [p.name for p in (tmp_path / "mine").iterdir()] == ["notes.txt"]
    # A folder rotpend wrote is replaced.
    run.save(tmp_path / "run", video="none")
    run.save(tmp_path / "run", video="none")
    assert (tmp_path / "run" / "trajectory.csv").is_file()


def test_animation_files(tmp_path):
    run = rotpend.simulate(rotpend.Scenario.preset(3), t_end=1)
    gif = rotpend.animate(run, tmp_path / "a.gif", size=(160, 120), fps=10)
    data = (tmp_path / "a.gif").read_bytes()
    assert gif.endswith("a.gif") and data[:6] == b"GIF89a"
    assert [p.name for p in tmp_path.iterdir()] == ["a.gif"], "no staging folder left"
    with pytest.raises(rotpend.ScenarioError, match="gif or .mp4"):
        rotpend.animate(run, tmp_path / "a.png")
    with pytest.raises(rotpend.ScenarioError, match="view"):
        rotpend.animate(run, tmp_path / "b.gif", view="side")
    for size in [(-640, 640), (640,), "640x640"]:
        with pytest.raises(rotpend.ScenarioError, match="^size: "):
            rotpend.animate(run, tmp_path / "c.gif", size=size)
    with pytest.raises(rotpend.ScenarioError, match="^speed=.*would give .* frames .* at fps=30.*raise speed or lower fps"):
        rotpend.animate(run, tmp_path / "d.gif", speed=1e-9)
    assert [p.name for p in tmp_path.iterdir()] == ["a.gif"], "nothing written by the refused calls"
