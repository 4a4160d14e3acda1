//! `rotpend run`: simulate and write the outputs.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, anyhow, bail};
use indicatif::ProgressBar;
use rayon::prelude::*;
use rotpend_core::analysis::linear_stability::equilibrium_start;
use rotpend_core::simulate::{RunError, simulate};

use crate::cli::{RunArgs, VideoArg, VideoArgs, ViewArg};
use crate::output::plots::{self, PlotData};
use crate::output::staging::{StagedDir, check_replaceable};
use crate::output::summary::Summary;
use crate::output::trajectory::TrajectoryWriter;
use crate::report::{RunRecord, write_page};
use rotpend_render::scene::ViewFrame;
use rotpend_render::video::{self, VideoFormat, VideoOptions};
use rotpend_scenario::{self as scenario, PRESETS, Scenario, Source};

/// What one finished run reports.
#[derive(Debug)]
pub struct RunOutcome {
    pub dir: PathBuf,
    pub summary: Summary,
}

/// The overrides given by flags: `--set` pairs first, then the dedicated flags.
fn overrides(args: &RunArgs) -> Result<Vec<(String, String)>> {
    let mut out = super::common::parse_set(&args.set)?;
    let flags = [
        ("simulate.t_end", &args.t_end),
        ("simulate.dt_out", &args.dt_out),
        ("simulate.rtol", &args.rtol),
        ("simulate.atol", &args.atol),
        ("simulate.dt", &args.dt),
    ];
    for (key, value) in flags {
        if let Some(v) = value {
            out.push((key.to_string(), v.clone()));
        }
    }
    if let Some(i) = args.integrator {
        out.push(("simulate.integrator".into(), format!("\"{}\"", i.name())));
    }
    Ok(out)
}

/// The animation options from the flags.
pub fn video_options(v: &VideoArgs) -> VideoOptions {
    VideoOptions {
        format: match v.video {
            VideoArg::Gif => VideoFormat::Gif,
            VideoArg::Mp4 => VideoFormat::Mp4,
            VideoArg::Both => VideoFormat::Both,
            VideoArg::None => VideoFormat::None,
        },
        view: match v.view {
            ViewArg::World => ViewFrame::World,
            ViewArg::Pole => ViewFrame::Pole,
        },
        camera_deg: v.camera,
        width: v.size.0,
        height: v.size.1,
        fps: v.fps,
        speed: v.speed,
        trail_secs: v.trail,
    }
}

fn frames_of(s: &Scenario, video: &VideoOptions) -> u64 {
    if video.format == VideoFormat::None { 0 } else { video.frame_count(s.spec.t_end) }
}

pub fn run(args: &RunArgs) -> Result<()> {
    let overrides = overrides(args)?;
    let video = video_options(&args.video);
    video.validate()?;
    if args.all {
        return run_all(args, &overrides, &video);
    }
    let source = match (&args.file, &args.preset) {
        (Some(path), None) => Source::File(path),
        (None, Some(name)) => Source::preset(name).map_err(|e| anyhow!(e))?,
        _ => bail!("run: give a scenario FILE, --preset N or --all (see `rotpend run --help`)"),
    };
    let scenario = scenario::load(&source, &overrides)?;
    video.check_length(scenario.spec.t_end)?;
    let dir = args.out.clone().unwrap_or_else(|| Path::new("out").join(&scenario.name));
    let bar = super::common::progress_bar(frames_of(&scenario, &video), "frames", args.quiet);
    let outcome = run_one(&scenario, &dir, args.quiet, &video, &bar)?;
    bar.finish_and_clear();
    if !args.quiet {
        crate::say!("{}", one_line(&scenario, &outcome))?;
    }
    Ok(())
}

fn run_all(args: &RunArgs, overrides: &[(String, String)], video: &VideoOptions) -> Result<()> {
    let root = args.out.clone().unwrap_or_else(|| PathBuf::from("out"));
    // Resolve every scenario first, so a bad override fails before anything is written.
    let scenarios =
        PRESETS.iter().map(|p| scenario::load(&Source::Preset(p), overrides)).collect::<Result<Vec<_>, _>>()?;
    for s in &scenarios {
        video.check_length(s.spec.t_end)?;
        // Every run's folder before any runs: none is written if one is a folder of the user's.
        check_replaceable(&root.join(&s.name))?;
    }
    let bar = super::common::progress_bar(scenarios.iter().map(|s| frames_of(s, video)).sum(), "frames", args.quiet);
    // The runs side by side, on every core (each writes its own folder, staged); the lines and
    // the page keep the presets' order, and the first failure is the one reported.
    let outcomes: Vec<Result<RunOutcome>> =
        scenarios.par_iter().map(|s| run_one(s, &root.join(&s.name), args.quiet, video, &bar)).collect();
    bar.finish_and_clear();
    let mut lines = Vec::new();
    let mut dirs = Vec::new();
    for (s, outcome) in scenarios.iter().zip(outcomes) {
        let outcome = outcome?;
        lines.push(one_line(s, &outcome));
        dirs.push(outcome.dir);
    }
    let records = dirs.iter().map(|d| RunRecord::load(d)).collect::<Result<Vec<_>>>()?;
    let page = write_page(&records, &root)?;
    if !args.quiet {
        for l in lines {
            crate::say!("{l}")?;
        }
        crate::say!("report page → {}", page.display())?;
    }
    Ok(())
}

fn one_line(s: &Scenario, o: &RunOutcome) -> String {
    let st = &o.summary.statistics;
    let frictionless = s.params.damping.matrix().iter().flatten().all(|v| *v == 0.0)
        && s.params.dry_friction == rotpend_core::model::DryFriction::default();
    // Without friction the drift of h is the integrator's error; with it, the energy dissipated.
    let (first, last) = (&o.summary.initial, &o.summary.r#final);
    let jacobi = match (o.summary.max_jacobi_drift, first.jacobi, last.jacobi) {
        (Some(drift), _, _) if frictionless => format!("max|Δh| = {drift:.1e} J"),
        (Some(_), Some(h0), Some(h1)) => format!("h: {:+.3} J by friction", h1 - h0),
        // With a varying Ω there is no h: say what the pole did instead.
        _ => format!(
            "{} pole: Ω {:.3} → {:.3} rad/s, motor work {:+.3} J",
            o.summary.drive, first.pole_rate, last.pole_rate, last.motor_work
        ),
    };
    let omega = if s.params.drive == rotpend_core::model::PoleDrive::Constant {
        format!("Ω = {:<7.4} rad/s", s.params.pole_rate)
    } else {
        format!("Ω(0) = {:<7.4} rad/s", first.pole_rate)
    };
    let rest = o.summary.dry_friction.as_ref().map_or(String::new(), |d| match (d.at_rest_from, d.stuck_at) {
        (Some(t), Some([a, b])) => format!("  stuck at rest from t = {t:.4} s at ({a:.4}, {b:.4}) rad"),
        _ => format!("  {} stick–slip switches", d.switches),
    });
    let mut line = format!(
        "{:<10} {omega}  {} samples  {} steps ({} rejected)  {jacobi}{rest}  energy balance {:.1e} J  → {}",
        s.name,
        st.samples,
        st.steps,
        st.rejected_steps,
        o.summary.energy_balance_residual,
        o.dir.display()
    );
    for w in &o.summary.warnings {
        line.push_str(&format!("\nwarning: {}: {w}", s.name));
    }
    line
}

/// Runs one scenario into `dir` (staged, then moved into place).
pub fn run_one(
    scenario: &Scenario,
    dir: &Path,
    quiet: bool,
    video: &VideoOptions,
    progress: &ProgressBar,
) -> Result<RunOutcome> {
    let started = Instant::now();
    let model = scenario.params.validate().map_err(|e| anyhow!("{}: model.{e}", scenario.name))?;
    let staged = StagedDir::create(dir)?;
    // A relative equilibrium needs a constant Ω.
    let equilibrium = if model.has_constant_rate() { equilibrium_start(&model, &scenario.initial) } else { None };
    if let Some(eq) = &equilibrium
        && let Some(tau) = eq.e_folding_time()
        && !quiet
    {
        progress.suspend(|| crate::note!(
            "note: {} starts at rest on an unstable equilibrium (θ1 = {:.6}, θ2 = {:.6} rad); when and which way it leaves is set by round-off. Fastest e-folding time {tau:.4} s.",
            scenario.name, scenario.initial.theta1, scenario.initial.theta2
        ));
    }
    let mut writer = TrajectoryWriter::create(&staged.file("trajectory.csv"), model.has_constant_rate())?;
    let count = scenario.spec.sample_count();
    let mut plot = PlotData::new(count, model.has_constant_rate());
    let mut index = 0u64;
    let report = simulate(&model, scenario.initial, &scenario.spec, |s| {
        index += 1;
        plot.push(s, index == count);
        writer.write(s)
    })
    .map_err(|e| match e {
        RunError::Sink(io) => anyhow!("{}: cannot write trajectory.csv: {io}", dir.display()),
        other => anyhow!("{}: integration failed: {other}", scenario.name),
    })?;
    writer.finish()?;
    let outputs = || -> Result<Summary> {
        let toml = scenario.to_toml().context("scenario.toml: cannot encode")?;
        std::fs::write(staged.file("scenario.toml"), toml).context("scenario.toml: cannot write")?;
        let title = title(scenario);
        plots::states(&staged.file(""), &format!("{title} — states"), &plot)?;
        plots::energy(&staged.file(""), &format!("{title} — energy"), &plot)?;
        let animation = if video.format == VideoFormat::None {
            None
        } else {
            Some(video::render(&model, scenario, &staged.file(""), video, &|frames| progress.inc(frames))?)
        };
        let summary =
            Summary::new(&model, scenario, &report, equilibrium.as_ref(), animation, started.elapsed().as_secs_f64());
        let json = serde_json::to_string_pretty(&summary).context("summary.json: cannot encode")?;
        std::fs::write(staged.file("summary.json"), json + "\n").context("summary.json: cannot write")?;
        Ok(summary)
    };
    let summary = outputs().with_context(|| dir.display().to_string())?;
    let dir = staged.commit()?;
    Ok(RunOutcome { dir, summary })
}

/// "report-03: Ω = 3.1416 rad/s, start (1.0472, 1.5708) rad, c1 = 0, c2 = 0".
fn title(s: &Scenario) -> String {
    let d = s.params.damping.matrix();
    let dry = s.params.dry_friction;
    let damping = if d.iter().flatten().all(|v| *v == 0.0) {
        if dry == rotpend_core::model::DryFriction::default() {
            "no friction".to_string()
        } else {
            format!("dry friction μ = ({}, {}) N·m", dry.hinge1, dry.hinge2)
        }
    } else if dry != rotpend_core::model::DryFriction::default() {
        format!(
            "{} damping D = [[{}, {}], [{}, {}]] N·m·s/rad, dry friction μ = ({}, {}) N·m",
            s.params.damping.kind(),
            d[0][0],
            d[0][1],
            d[1][0],
            d[1][1],
            dry.hinge1,
            dry.hinge2
        )
    } else {
        format!(
            "{} damping D = [[{}, {}], [{}, {}]] N·m·s/rad",
            s.params.damping.kind(),
            d[0][0],
            d[0][1],
            d[1][0],
            d[1][1]
        )
    };
    format!(
        "{}: {}, θ(0) = ({:.4}, {:.4}) rad, {damping}",
        s.name,
        crate::output::drive_text::drive_short(&s.params),
        s.initial.theta1,
        s.initial.theta2
    )
}
