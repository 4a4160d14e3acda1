//! `simulate`, `save`, `animate`: one run of a scenario, as numpy columns, files or a video.

use std::path::{Path, PathBuf};
use std::time::Instant;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rotpend_app::commands::run::run_one;
use rotpend_app::output::staging::{OutputError, StagedDir};
use rotpend_app::output::summary::Summary;
use rotpend_app::output::trajectory::{COLUMNS, row};
use rotpend_core::analysis::linear_stability::equilibrium_start;
use rotpend_core::simulate::{RunError, RunReport, simulate as run_simulation};
use rotpend_render::scene::ViewFrame;
use rotpend_render::video::{self, VideoFormat, VideoOptions};

use crate::errors::{bad_input, failed, write_failed};
use crate::interrupt::{Cancel, interruptible};
use crate::scenario::Scenario;

/// The columns of a run (as in `trajectory.csv`) and its report.
struct Columns {
    values: Vec<Vec<f64>>,
    report: RunReport,
}

/// The sample consumer's signal that Ctrl-C was pressed.
#[derive(Debug)]
struct Interrupted;

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("interrupted")
    }
}

/// Why a released run stopped early.
enum Stop {
    Interrupted,
    Failed(PyErr),
}

/// Runs the scenario, collecting every column; stops when `cancel` is requested.
fn collect(s: &rotpend_scenario::Scenario, cancel: Option<&Cancel>) -> Result<Columns, Stop> {
    let model = s.params.validate().map_err(|e| Stop::Failed(bad_input(anyhow::anyhow!("model.{e}"))))?;
    let count = s.spec.sample_count() as usize;
    let mut values: Vec<Vec<f64>> = (0..COLUMNS.len()).map(|_| Vec::with_capacity(count)).collect();
    let constant_rate = model.has_constant_rate();
    let report = run_simulation(&model, s.initial, &s.spec, |sample| {
        for (column, v) in values.iter_mut().zip(row(sample, constant_rate)) {
            column.push(v);
        }
        if cancel.is_some_and(Cancel::requested) { Err(Interrupted) } else { Ok(()) }
    })
    .map_err(|e| match e {
        RunError::Sink(Interrupted) => Stop::Interrupted,
        other => Stop::Failed(failed(anyhow::anyhow!("{}: integration failed: {other}", s.name))),
    })?;
    Ok(Columns { values, report })
}

/// The overrides that `simulate`'s keyword arguments stand for (as `rotpend run`'s flags).
fn run_overrides(
    t_end: Option<&Bound<'_, PyAny>>,
    dt_out: Option<&Bound<'_, PyAny>>,
    integrator: Option<&str>,
    rtol: Option<&Bound<'_, PyAny>>,
    atol: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<(String, String)>> {
    let mut out = Vec::new();
    for (key, value) in
        [("simulate.t_end", t_end), ("simulate.dt_out", dt_out), ("simulate.rtol", rtol), ("simulate.atol", atol)]
    {
        if let Some(v) = value {
            let text = if let Ok(s) = v.extract::<String>() { s } else { format!("{:?}", v.extract::<f64>()?) };
            out.push((key.to_string(), text));
        }
    }
    if let Some(i) = integrator {
        out.push(("simulate.integrator".into(), format!("\"{i}\"")));
    }
    Ok(out)
}

/// Runs `scenario` (with any of `t_end`, `dt_out`, `integrator`, `rtol`, `atol` overriding it),
/// the interpreter released. Returns `(columns, summary_json, scenario)`: a dict of numpy arrays
/// named as `trajectory.csv`'s columns, the run's summary as JSON text, and the scenario run.
#[pyfunction]
#[pyo3(signature = (scenario, t_end=None, dt_out=None, integrator=None, rtol=None, atol=None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    t_end: Option<&Bound<'py, PyAny>>,
    dt_out: Option<&Bound<'py, PyAny>>,
    integrator: Option<&str>,
    rtol: Option<&Bound<'py, PyAny>>,
    atol: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyDict>, String, Scenario)> {
    let sc = scenario.with_overrides(run_overrides(t_end, dt_out, integrator, rtol, atol)?)?;
    let s = sc.resolved.clone();
    let started = Instant::now();
    let columns = match interruptible(py, |cancel| collect(&s, Some(cancel)))? {
        Ok(c) => c,
        Err(Stop::Interrupted) => return Err(failed(anyhow::anyhow!("{}: interrupted", s.name))),
        Err(Stop::Failed(e)) => return Err(e),
    };
    let model = s.params.validate().map_err(|e| bad_input(anyhow::anyhow!("model.{e}")))?;
    let equilibrium = equilibrium_start(&model, &s.initial);
    let summary =
        Summary::new(&model, &s, &columns.report, equilibrium.as_ref(), None, started.elapsed().as_secs_f64());
    let json = serde_json::to_string(&summary).map_err(failed)?;
    let dict = PyDict::new(py);
    for (name, values) in COLUMNS.iter().zip(columns.values) {
        dict.set_item(name, PyArray1::from_vec(py, values))?;
    }
    Ok((dict, json, sc))
}

/// Animation options from the package's keyword arguments.
fn video_options(
    format: VideoFormat,
    view: &str,
    size: (u32, u32),
    fps: f64,
    speed: f64,
    trail: f64,
) -> PyResult<VideoOptions> {
    let view = match view {
        "world" => ViewFrame::World,
        "pole" => ViewFrame::Pole,
        other => return Err(bad_input(anyhow::anyhow!("view: unknown view \"{other}\" (use \"world\" or \"pole\")"))),
    };
    let check = |name: &str, v: f64, ok: bool| -> PyResult<()> {
        if ok { Ok(()) } else { Err(bad_input(anyhow::anyhow!("{name}: out of range (got {v})"))) }
    };
    check("size", size.0 as f64, (16..=4096).contains(&size.0) && (16..=4096).contains(&size.1))?;
    check("fps", fps, fps.is_finite() && fps > 0.0 && fps <= 100.0)?;
    check("speed", speed, speed.is_finite() && speed > 0.0)?;
    check("trail", trail, trail.is_finite() && trail >= 0.0)?;
    let opts =
        VideoOptions { format, view, camera_deg: None, width: size.0, height: size.1, fps, speed, trail_secs: trail };
    opts.validate().map_err(bad_input)?;
    Ok(opts)
}

/// Writes the files of `rotpend run` for `scenario` into `dir` (`trajectory.csv`, `summary.json`,
/// `scenario.toml`, the plots and, unless `video="none"`, the animation), whole or not at all.
#[pyfunction]
#[pyo3(signature = (scenario, dir, video="gif", view="world", size=(640, 640), fps=30.0, speed=1.0, trail=2.0))]
#[allow(clippy::too_many_arguments)]
pub fn save(
    py: Python<'_>,
    scenario: &Scenario,
    dir: PathBuf,
    video: &str,
    view: &str,
    size: (u32, u32),
    fps: f64,
    speed: f64,
    trail: f64,
) -> PyResult<PathBuf> {
    let format = match video {
        "gif" => VideoFormat::Gif,
        "mp4" => VideoFormat::Mp4,
        "both" => VideoFormat::Both,
        "none" => VideoFormat::None,
        other => {
            return Err(bad_input(anyhow::anyhow!("video: unknown format \"{other}\" (use gif, mp4, both or none)")));
        }
    };
    let opts = video_options(format, view, size, fps, speed, trail)?;
    let s = scenario.resolved.clone();
    opts.check_length(s.spec.t_end).map_err(too_long)?;
    let bar = indicatif::ProgressBar::hidden();
    let outcome = interruptible(py, |_| run_one(&s, &dir, true, &opts, &bar))?.map_err(|e| write_failed(e, None))?;
    Ok(outcome.dir)
}

/// Writes the animation of `scenario` to `path` (`.gif`, or `.mp4` through ffmpeg).
#[pyfunction]
#[pyo3(signature = (scenario, path, view="world", size=(640, 640), fps=30.0, speed=1.0, trail=2.0))]
#[allow(clippy::too_many_arguments)]
pub fn animate(
    py: Python<'_>,
    scenario: &Scenario,
    path: PathBuf,
    view: &str,
    size: (u32, u32),
    fps: f64,
    speed: f64,
    trail: f64,
) -> PyResult<PathBuf> {
    let (format, file) = match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("gif") => (VideoFormat::Gif, "animation.gif"),
        Some("mp4") => (VideoFormat::Mp4, "animation.mp4"),
        _ => return Err(bad_input(anyhow::anyhow!("{}: give a .gif or .mp4 path", path.display()))),
    };
    let opts = video_options(format, view, size, fps, speed, trail)?;
    let s = scenario.resolved.clone();
    opts.check_length(s.spec.t_end).map_err(too_long)?;
    interruptible(py, |_| write_animation(&s, &path, file, &opts))?.map_err(|e| write_failed(e, Some(&path)))?;
    Ok(path)
}

/// `VideoOptions::check_length`'s refusal, with the arguments named as Python passes them.
fn too_long(e: anyhow::Error) -> PyErr {
    let text = format!("{e}")
        .replace("raise --speed or lower --fps", "raise speed or lower fps")
        .replace("--speed ", "speed=")
        .replace("--fps ", "fps=")
        .replace("--video none", "video=\"none\"");
    bad_input(anyhow::anyhow!(text))
}

/// Renders into a staging folder beside `path`, then moves the one file into place.
fn write_animation(s: &rotpend_scenario::Scenario, path: &Path, file: &str, opts: &VideoOptions) -> anyhow::Result<()> {
    let model = s.params.validate().map_err(|e| anyhow::anyhow!("model.{e}"))?;
    let name = path.file_name().map_or("animation".into(), |n| n.to_string_lossy().into_owned());
    let staged = StagedDir::create(&path.with_file_name(format!("{name}.render")))?;
    video::render(&model, s, &staged.file(""), opts, &|_| {})?;
    std::fs::rename(staged.file(file), path)
        .map_err(|e| OutputError { path: path.to_path_buf(), reason: format!("cannot write the animation: {e}") })?;
    Ok(())
}

/// The best of `repeats` wall times (s) of the same run as `simulate` makes, timed inside
/// Rust with no Python around it: the reference for the package's overhead.
#[pyfunction]
pub fn time_simulate_in_rust(py: Python<'_>, scenario: &Scenario, repeats: usize) -> PyResult<f64> {
    let s = scenario.resolved.clone();
    py.detach(|| {
        let mut best = f64::INFINITY;
        for _ in 0..repeats.max(1) {
            let t = Instant::now();
            let c = collect(&s, None);
            best = best.min(t.elapsed().as_secs_f64());
            if let Err(Stop::Failed(e)) = c {
                return Err(e);
            }
        }
        Ok(best)
    })
}
