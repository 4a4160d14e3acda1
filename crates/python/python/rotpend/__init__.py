"""rotpend: a double pendulum hanging from a spinning pole, simulated by a Rust engine.

The same scenarios, keys, expressions and numbers as the ``rotpend`` command line, with numpy
arrays out. SI units and radians throughout.

>>> import rotpend
>>> sc = rotpend.Scenario.preset(3)                       # the report's scenario 3
>>> run = rotpend.simulate(sc.with_({"model.pole_rate": "2*pi"}), t_end=2)
>>> run.theta1[:3]                                        # rad, one value per dt_out
array([...])

Long calls release the GIL; ``simulate``, ``sweep`` and ``lyapunov`` stop on Ctrl-C
(KeyboardInterrupt) within a second (``save``, ``animate``, ``equilibria`` and ``bifurcation``
raise it when they end). Bad input raises :class:`ScenarioError` (a ``ValueError``)
with the command line's one-line message; a failed integration raises :class:`IntegrationError`.
"""

from __future__ import annotations

import base64
import html
import json
import os
import tempfile
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _rotpend
from ._rotpend import COLUMNS, IntegrationError, Scenario, ScenarioError, SweepPart, __version__

__all__ = [
    "COLUMNS",
    "IntegrationError",
    "Scenario",
    "ScenarioError",
    "SweepPart",
    "Trajectory",
    "animate",
    "bifurcation",
    "equilibria",
    "grid",
    "lyapunov",
    "merge",
    "simulate",
    "sweep",
    "__version__",
]

Number = Union[int, float, str]


class Trajectory:
    """One run: the columns of ``trajectory.csv`` as numpy arrays (``run.t``, ``run.theta1``, …,
    ``run.dissipated_work``), the summary as a dict (``run.summary``, as ``summary.json``), and
    the scenario that was run (``run.scenario``).

    Columns and units: ``t`` (s); ``theta1``, ``theta2`` (rad from straight down);
    ``theta1_dot``, ``theta2_dot`` (rad/s); ``theta1_ddot``, ``theta2_ddot`` (rad/s²);
    ``kinetic``, ``potential``, ``energy``, ``jacobi`` (J); ``motor_torque`` (N·m);
    ``motor_power`` (W); ``motor_work``, ``dissipated_work`` (J).
    """

    def __init__(self, columns: Dict[str, np.ndarray], summary_json: str, scenario: Scenario):
        self._columns = columns
        self.summary: Dict[str, Any] = json.loads(summary_json)
        self.scenario = scenario

    def __getattr__(self, name: str) -> np.ndarray:
        columns = self.__dict__.get("_columns", {})
        if name in columns:
            return columns[name]
        raise AttributeError(f"Trajectory has no column {name!r} (columns: {', '.join(COLUMNS)})")

    def __getitem__(self, name: str) -> np.ndarray:
        return self._columns[name]

    def __len__(self) -> int:
        return len(self._columns["t"])

    def __dir__(self) -> Iterable[str]:
        return list(super().__dir__()) + list(COLUMNS)

    @property
    def columns(self) -> Tuple[str, ...]:
        """The column names, in ``trajectory.csv``'s order."""
        return tuple(COLUMNS)

    def to_pandas(self):
        """The columns as a pandas DataFrame indexed by ``t`` (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Trajectory.to_pandas needs pandas: pip install pandas") from e
        frame = pd.DataFrame({name: self._columns[name] for name in COLUMNS})
        return frame.set_index("t")

    def save(self, directory: Union[str, os.PathLike], video: str = "gif", **animation: Any) -> str:
        """Writes the files ``rotpend run`` writes into ``directory`` (trajectory.csv,
        summary.json, scenario.toml, the plots and the animation unless ``video="none"``),
        whole or not at all. Returns the folder."""
        return str(_rotpend.save(self.scenario, os.fspath(directory), video=video, **animation))

    def animate(self, path: Union[str, os.PathLike], **options: Any) -> str:
        """Writes the run's animation to ``path`` (.gif, or .mp4 through ffmpeg); see :func:`animate`."""
        return animate(self, path, **options)

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"Trajectory({self.scenario.name!r}, {len(self)} samples to t = {s['final']['t']} s, "
            f"energy balance {s['energy_balance_residual']:.1e} J)"
        )

    def _summary_rows(self) -> Sequence[Tuple[str, str]]:
        s = self.summary
        integ = s["integrator"]
        settings = ", ".join(
            f"{name} {integ[name]}" for name in ("rtol", "atol", "dt") if integ.get(name) is not None
        )
        ending = s.get("final_equilibrium")
        if ending:
            ends = (
                f"{ending['motion']} on the {ending['kind']} equilibrium "
                f"({ending['theta1']:.4f}, {ending['theta2']:.4f}) rad"
            )
        else:
            f = s["final"]
            ends = f"moving: θ = ({f['theta1']:.3f}, {f['theta2']:.3f}) rad"
        if s["drive"] == "constant":
            pole = ("Ω", f"{s['initial']['pole_rate']:.4f} rad/s")
        else:
            # A profile or a free pole: no single Ω (and no Jacobi integral); say what it did.
            pole = (
                f"pole ({s['drive']})",
                f"Ω {s['initial']['pole_rate']:.4f} → {s['final']['pole_rate']:.4f} rad/s, "
                f"motor work {s['final']['motor_work']:+.4f} J",
            )
        rows = [
            ("scenario", self.scenario.name),
            pole,
            ("integrator", f"{integ['method']} ({settings})"),
            ("steps", f"{s['statistics']['steps']} ({s['statistics']['rejected_steps']} rejected)"),
            ("samples", str(s["statistics"]["samples"])),
            ("ends", ends),
        ]
        if s["max_jacobi_drift"] is not None:
            rows.append(("max |h − h(0)|", f"{s['max_jacobi_drift']:.3e} J"))
        rows.append(("energy balance", f"{s['energy_balance_residual']:.3e} J"))
        rows += [("warning", w) for w in s.get("warnings", [])]
        return rows

    def _repr_html_(self) -> str:
        """The summary table and the animation inline (a small GIF), for notebooks."""
        table = "".join(
            f"<tr><th style='text-align:left'>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>"
            for k, v in self._summary_rows()
        )
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "preview.gif")
            animate(self, path, size=(320, 320), fps=15)
            with open(path, "rb") as f:
                gif = base64.b64encode(f.read()).decode("ascii")
        return (
            "<div style='display:flex;gap:1em;align-items:flex-start'>"
            f"<table>{table}</table>"
            f"<img alt='animation of {html.escape(self.scenario.name)}' src='data:image/gif;base64,{gif}'/>"
            "</div>"
        )


def simulate(
    scenario: Scenario,
    t_end: Optional[Number] = None,
    dt_out: Optional[Number] = None,
    integrator: Optional[str] = None,
    rtol: Optional[Number] = None,
    atol: Optional[Number] = None,
) -> Trajectory:
    """Runs ``scenario`` (with any of ``t_end`` and ``dt_out`` in s, ``integrator`` =
    "rk4" | "dopri5" | "dop853" | "vern7" | "vern9" | "auto", ``rtol``, ``atol`` overriding it, as ``rotpend run``'s flags)
    and returns its :class:`Trajectory`. The numbers equal ``rotpend run``'s trajectory.csv."""
    columns, summary, ran = _rotpend.simulate(scenario, t_end, dt_out, integrator, rtol, atol)
    return Trajectory(columns, summary, ran)


def animate(
    run: Union[Trajectory, Scenario],
    path: Union[str, os.PathLike],
    view: str = "world",
    size: Tuple[int, int] = (640, 640),
    fps: float = 30.0,
    speed: float = 1.0,
    trail: float = 2.0,
) -> str:
    """Writes the 3-D animation of a run (or a scenario) to ``path``: a ``.gif``, or an ``.mp4``
    through the ffmpeg program. ``view`` is "world" (fixed camera) or "pole" (turning with the
    pole); ``size`` in px; ``fps`` frames per second of playback; ``speed`` simulated seconds per
    second; ``trail`` the tip's trail, simulated seconds. Returns the path."""
    scenario = run.scenario if isinstance(run, Trajectory) else run
    out = _rotpend.animate(scenario, os.fspath(path), view, _size(size), float(fps), float(speed), float(trail))
    return str(out)


def _size(size: Any) -> Tuple[int, int]:
    """A frame size as two whole numbers of pixels (the range is checked in Rust)."""
    try:
        w, h = size
    except (TypeError, ValueError):
        raise ScenarioError(f"size: give (width, height) in px (got {size!r})") from None
    if any(isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0 for v in (w, h)):
        raise ScenarioError(f"size: out of range (got {size!r}; 16 to 4096 px each)")
    return int(w), int(h)


def equilibria(scenario: Scenario) -> list:
    """Every relative equilibrium (as ``rotpend equilibria --json``): dicts with ``theta1``,
    ``theta2`` (rad), ``effective_potential`` (J), ``kind``, ``eigenvalues``,
    ``eigenvalues_damped`` ([re, im] in 1/s) and ``natural_frequencies`` (rad/s)."""
    return _rotpend.equilibria(scenario)


def bifurcation(scenario: Scenario, pole_rate: Tuple[float, float] = (0.0, 12.0), steps: int = 400) -> dict:
    """Equilibrium branches against Ω over ``pole_rate`` (rad/s) in ``steps`` steps: a dict with
    ``branches`` (dicts of arrays ``pole_rate``, ``theta1``, ``theta2`` and a list ``kind``) and
    ``critical`` (the critical spins: ``pole_rate``, ``theta1``, ``theta2``, ``kind_below``,
    ``kind_above``)."""
    return _rotpend.bifurcation(scenario, (float(pole_rate[0]), float(pole_rate[1])), _count("steps", steps))


def lyapunov(scenario: Scenario, t_end: float = 1000.0, every: float = 0.5) -> dict:
    """The four Lyapunov exponents (1/s, largest first) over ``t_end`` s, re-orthonormalized every
    ``every`` s: a dict with ``exponents``, ``sum``, ``mean_minus_trace`` (what the sum tends to
    as t_end grows; over a finite time they differ by (ln det M(0) − ln det M(T)) / T),
    ``t_end`` and ``history`` (``t`` and the running ``exponents``, shape (n, 4))."""
    return _rotpend.lyapunov(scenario, float(t_end), float(every))


def _is_count(n: Any) -> bool:
    """Whether ``n`` is a whole number ≥ 1 (an int or a numpy integer, not a bool)."""
    return not isinstance(n, bool) and isinstance(n, (int, np.integer)) and n >= 1


def _count(name: str, n: Any) -> int:
    """``n`` as a whole number ≥ 1, or a :class:`ScenarioError` naming the argument."""
    if not _is_count(n):
        raise ScenarioError(f"{name}: must be a whole number ≥ 1 (got {n!r})")
    return int(n)


def grid(start: float, stop: float, n: int) -> np.ndarray:
    """``n`` values from ``start`` to ``stop``, ends included, computed exactly as
    ``rotpend sweep --grid KEY=START:STOP:N`` computes them (``np.linspace`` can differ in the
    last bit). Like ``--grid``, ``n`` must be a whole number ≥ 1 and the ends finite."""
    if not _is_count(n):
        raise ScenarioError(f"grid: N must be a whole number ≥ 1 (got {n!r})")
    if not (np.isfinite(start) and np.isfinite(stop)):
        raise ScenarioError(f"grid: the ends must be finite numbers (got {start!r}, {stop!r})")
    if n == 1:
        return np.array([float(start)])
    return np.array([start + (stop - start) * i / (n - 1) for i in range(n)], dtype=float)


def _as_grid_array(part: SweepPart, flat) -> np.ndarray:
    values = np.asarray(flat, dtype=float if part.metric != "final-state" else object)
    return values.reshape(tuple(part.shape), order="F")


def sweep(
    scenario: Scenario,
    grid: Mapping[str, Sequence[float]],
    metric: str = "final-state",
    t_end: Optional[float] = None,
    threads: Optional[int] = None,
    shard: Optional[Tuple[int, int]] = None,
):
    """Runs ``scenario`` at every point of ``grid`` (a dict of numeric key → values, up to three
    keys) on all cores, the GIL released, and records ``metric``: "final-state" (the outcome
    label, e.g. ``stable(+0.686159;+0.851606)[0;0]`` or ``moving``), "flip-time" (s, NaN if
    never), "lyapunov" (1/s) or "jacobi-drift" (J). Returns an array shaped like the grid
    (``result[i, j]`` for ``grid``'s i-th value of the first key and j-th of the second).

    "final-state" runs of a constant spin without dry friction go on SIMD lanes when the
    scenario's integrator is Vern9 (``"auto"`` at rtol ≤ 1e-6); a sweep that could but does not
    (the presets name DOP853) warns with a ``UserWarning`` naming the ``with_`` that would.

    With ``shard=(k, n)`` only every n-th point from the k-th (1-based) is run and a
    :class:`SweepPart` is returned: run the n parts anywhere (Dask, Slurm) and join them with
    :func:`merge`."""
    arrays = {key: [float(v) for v in np.asarray(values, dtype=float).ravel()] for key, values in grid.items()}
    threads = None if threads is None else _count("threads", threads)
    if shard is not None:
        shard = (_count("shard", shard[0]), _count("shard", shard[1]))
    part = _rotpend.sweep(scenario, arrays, metric, t_end, threads, shard)
    if shard is not None:
        return part
    return _as_grid_array(part, part.values)


def merge(parts: Sequence[SweepPart]) -> np.ndarray:
    """Joins the shards of one sweep into the array a single :func:`sweep` call returns."""
    parts = list(parts)
    flat = _rotpend.merge(parts)
    return _as_grid_array(parts[0], flat)
