//! The command line, declared with clap: doc comments become `--help`.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::metric::Metric;
use rotpend_scenario::expr::quote;
use rotpend_scenario::file::IntegratorKind;

/// rotpend: a double pendulum hanging from a vertical pole that spins.
///
/// Simulates the report's ten scenarios (a constant spin Ω), the named examples of a real rig
/// (a spin-up, a motor, a free pole, a hinge off the axis, dry friction) and any scenario file,
/// writing the trajectory (CSV), a summary (JSON) and state and energy plots (PNG, SVG) for each run.
#[derive(Debug, Parser)]
#[command(name = "rotpend", version, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a scenario file, a preset, or all ten presets.
    Run(Box<RunArgs>),
    /// List the report's ten scenarios, or print one as an editable scenario file.
    Presets(PresetsArgs),
    /// Every key a scenario file may hold: its path (for --set and --grid), unit, default and
    /// meaning.
    Keys(KeysArgs),
    /// Gather run folders into one HTML page (index.html): an overview, the report's claims
    /// checked against the runs, and a section per run.
    Report(ReportArgs),
    /// Every relative equilibrium of the scenario's model, with its kind and eigenvalues.
    Equilibria(EquilibriaArgs),
    /// Equilibrium branches as Ω varies, with the critical spins where stability changes.
    Bifurcation(BifurcationArgs),
    /// Poincaré section: crossings of θ = c, for several starts of the scenario's Jacobi integral.
    Poincare(PoincareArgs),
    /// The full Lyapunov spectrum from the variational equations.
    Lyapunov(LyapunovArgs),
    /// A grid of runs over one or two scenario keys, in parallel, with a heat map.
    Sweep(SweepArgs),
    /// Join the shard folders of a sweep run with --shard into one sweep.
    Merge(MergeArgs),
    /// Open the desktop viewer: the pendulum live in 3-D with linked plots and controls
    /// (needs a build with `--features viewer`).
    View(ViewArgs),
}

#[derive(Debug, Args)]
pub struct ViewArgs {
    /// The scenario to open [default: --preset 3].
    #[command(flatten)]
    pub scenario: ScenarioSource,

    /// Window size in pixels.
    #[arg(long, value_name = "WxH", value_parser = parse_size, default_value = "1280x800")]
    pub size: (u32, u32),

    /// Take screenshots after these many seconds of wall time (comma-separated), write them as
    /// DIR/shot-1.png, DIR/shot-2.png …, print the frame rate and exit (for tests).
    #[arg(long, value_name = "DIR", hide = true)]
    pub screenshot: Option<PathBuf>,

    /// Wall-clock times of the screenshots, seconds.
    #[arg(long, value_name = "T1,T2,…", default_value = "1,2", hide = true)]
    pub screenshot_at: String,
}

/// A scenario named on the command line: a file or a preset, with overrides.
#[derive(Debug, Args)]
pub struct ScenarioSource {
    /// Scenario file (TOML).
    #[arg(value_name = "FILE", conflicts_with = "preset")]
    pub file: Option<PathBuf>,

    /// A preset: one of the report's scenarios, 1 to 10, or a named example (spin-up, motor,
    /// free-pole, hub-offset, dry-friction; `rotpend presets` lists them).
    #[arg(long, value_name = "N|NAME")]
    pub preset: Option<String>,

    /// Override any scenario key by its dotted path (repeatable), e.g. --set model.pole_rate=2*pi.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
}

/// Which scenario an analysis command studies.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    #[command(flatten)]
    pub source: ScenarioSource,

    /// Print machine-readable JSON on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Where an analysis command writes its files.
#[derive(Debug, Args)]
pub struct OutArgs {
    /// Output folder [default: out/NAME-COMMAND].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,

    /// Print nothing but errors (and --json output).
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct EquilibriaArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
}

#[derive(Debug, Args)]
pub struct BifurcationArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub out: OutArgs,

    /// Range of the pole rate Ω, rad/s, as FROM:TO (expressions allowed, e.g. 0:4*pi).
    #[arg(long, value_name = "FROM:TO", allow_hyphen_values = true)]
    pub pole_rate: String,

    /// Continuation steps over the range.
    #[arg(long, default_value = "400")]
    pub steps: usize,
}

#[derive(Debug, Args)]
pub struct PoincareArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub out: OutArgs,

    /// The section, theta1=VALUE or theta2=VALUE (rad; expressions allowed), crossed with the
    /// angle increasing.
    #[arg(long, default_value = "theta1=0")]
    pub section: String,

    /// Number of starts, all with the Jacobi integral of the scenario's start.
    #[arg(long, default_value = "12")]
    pub starts: usize,

    /// Integration time per start, s.
    #[arg(long, value_name = "SECONDS", default_value = "500", allow_hyphen_values = true)]
    pub t_end: String,
}

#[derive(Debug, Args)]
pub struct LyapunovArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub out: OutArgs,

    /// Integration time, s.
    #[arg(long, value_name = "SECONDS", default_value = "1000", allow_hyphen_values = true)]
    pub t_end: String,

    /// Time between re-orthonormalizations of the tangent vectors, s.
    #[arg(long, value_name = "SECONDS", default_value = "0.5", allow_hyphen_values = true)]
    pub every: String,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub out: OutArgs,

    /// A grid axis KEY=FROM:TO:N over a scenario key (N points, ends included), e.g.
    /// --grid initial.theta1=-pi:pi:256. Give one or two.
    #[arg(long, value_name = "KEY=FROM:TO:N", required = true, allow_hyphen_values = true)]
    pub grid: Vec<String>,

    /// What to record for each run.
    #[arg(long, value_enum)]
    pub metric: Metric,

    /// Length of each run, s [default: the scenario's simulate.t_end].
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub t_end: Option<String>,

    /// Worker threads [default: all cores]. Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,

    /// Run only part K of N (1-based, interleaved points), for array jobs; join with `rotpend merge`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard folders written by `rotpend sweep --shard K/N`.
    #[arg(value_name = "SHARD_DIR", required = true)]
    pub shards: Vec<PathBuf>,

    /// Output folder for the joined sweep.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Run folders written by `rotpend run` (each holds a summary.json).
    #[arg(value_name = "RUN_DIR", required = true)]
    pub runs: Vec<PathBuf>,

    /// Folder to write index.html into.
    #[arg(long, value_name = "DIR", default_value = ".")]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML); `rotpend keys` and docs/scenarios.md list its keys. Output goes to
    /// out/NAME by default.
    #[arg(value_name = "FILE", conflicts_with_all = ["preset", "all"])]
    pub file: Option<PathBuf>,

    /// Run the report's scenario N (1 to 10, the report's §7.2 numbering; output out/report-NN) or
    /// a named example (spin-up, motor, free-pole, hub-offset, dry-friction; output out/NAME).
    #[arg(long, value_name = "N|NAME", conflicts_with = "all")]
    pub preset: Option<String>,

    /// Run all ten presets into DIR/report-01 … DIR/report-10 (DIR defaults to out).
    #[arg(long)]
    pub all: bool,

    /// Output folder [default: out/NAME for one run, out for --all].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,

    /// End time, s [default: 20, or the file's simulate.t_end].
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub t_end: Option<String>,

    /// Output interval, s: one CSV row per dt-out [default: 0.01, or the file's].
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub dt_out: Option<String>,

    /// Integrator [default: auto (the fastest for the tolerance), or the file's; the presets name dop853].
    #[arg(long, value_enum)]
    pub integrator: Option<IntegratorArg>,

    /// Relative tolerance of the adaptive integrators, in (0, 1) [default: 1e-10].
    #[arg(long, value_name = "TOL", allow_hyphen_values = true)]
    pub rtol: Option<String>,

    /// Absolute tolerance of the adaptive integrators, in (0, 1) [default: 1e-10].
    #[arg(long, value_name = "TOL", allow_hyphen_values = true)]
    pub atol: Option<String>,

    /// Fixed step of rk4, s [default: 0.001].
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub dt: Option<String>,

    /// Override any scenario key by its dotted path, e.g. --set model.pole_rate=2*pi
    /// --set model.link2.m=0.5 (repeatable; values may be expressions like pi/3 or "60 deg").
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,

    #[command(flatten)]
    pub video: VideoArgs,

    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

/// How the 3-D animation of each run is made.
#[derive(Debug, Args)]
pub struct VideoArgs {
    /// Animation files to write beside the plots: animation.gif, animation.mp4 (needs ffmpeg),
    /// both, or none.
    #[arg(long, value_enum, default_value = "gif")]
    pub video: VideoArg,

    /// Camera frame: `world` (fixed camera, the pole turns) or `pole` (the camera turns with the
    /// pole, so the swing plane faces the viewer).
    #[arg(long, value_enum, default_value = "world")]
    pub view: ViewArg,

    /// Camera azimuth and elevation in degrees, e.g. --camera 35,16 [default: 35,16 for the
    /// world view, 0,10 for the pole view].
    #[arg(long, value_name = "AZ,EL", value_parser = parse_camera, allow_hyphen_values = true)]
    pub camera: Option<(f64, f64)>,

    /// Frame size in pixels.
    #[arg(long, value_name = "WxH", value_parser = parse_size, default_value = "640x640")]
    pub size: (u32, u32),

    /// Frames per second of playback.
    #[arg(long, value_parser = parse_fps, default_value = "30", allow_hyphen_values = true)]
    pub fps: f64,

    /// Playback speed: simulated seconds per second of video (1 = real time).
    #[arg(long, value_parser = parse_positive, default_value = "1", allow_hyphen_values = true)]
    pub speed: f64,

    /// Length of the tip's fading trail, in simulated seconds (0 for none).
    #[arg(long, value_name = "SECONDS", value_parser = parse_non_negative, default_value = "2", allow_hyphen_values = true)]
    pub trail: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VideoArg {
    /// animation.gif
    Gif,
    /// animation.mp4 (through ffmpeg)
    Mp4,
    /// Both files.
    Both,
    /// No animation.
    None,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ViewArg {
    /// Fixed camera; the pole turns.
    World,
    /// The camera turns with the pole.
    Pole,
}

/// `--size WxH`: whole pixels, 16 to 4096 each.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WIDTHxHEIGHT such as 640x640 (got \"{}\")", quote(s)))?;
    let parse =
        |v: &str| v.trim().parse::<u32>().map_err(|_| format!("\"{}\" is not a whole number of pixels", quote(v)));
    let (w, h) = (parse(w)?, parse(h)?);
    if !(16..=4096).contains(&w) || !(16..=4096).contains(&h) {
        return Err(format!("width and height must be between 16 and 4096 pixels (got {w}x{h})"));
    }
    Ok((w, h))
}

/// `--camera AZ,EL`: degrees, elevation in [−89, 89].
pub fn parse_camera(s: &str) -> Result<(f64, f64), String> {
    let (a, e) = s
        .split_once(',')
        .ok_or_else(|| format!("expected AZIMUTH,ELEVATION in degrees such as 35,16 (got \"{}\")", quote(s)))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("\"{}\" is not a number of degrees", quote(v)))
    };
    let (a, e) = (parse(a)?, parse(e)?);
    if !(-89.0..=89.0).contains(&e) {
        return Err(format!("elevation must lie in [-89, 89] degrees (got {e})"));
    }
    Ok((a, e))
}

/// A finite number > 0.
pub fn parse_positive(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("must be a finite number > 0 (got \"{}\")", quote(s))),
    }
}

/// A finite number ≥ 0.
pub fn parse_non_negative(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("must be a finite number ≥ 0 (got \"{}\")", quote(s))),
    }
}

/// `--fps`: a finite number in (0, 100].
pub fn parse_fps(s: &str) -> Result<f64, String> {
    let v = parse_positive(s)?;
    if v > 100.0 {
        return Err(format!("at most 100 frames per second (GIF delays are whole centiseconds; got {v})"));
    }
    Ok(v)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorArg {
    /// Classical fixed-step Runge–Kutta 4 (step --dt).
    Rk4,
    /// Dormand–Prince 5(4), adaptive.
    Dopri5,
    /// Hairer's DOP853, 8(5,3), adaptive.
    Dop853,
    /// Verner's "most efficient" 7(6) pair, adaptive.
    Vern7,
    /// Verner's "most efficient" 9(8) pair, adaptive.
    Vern9,
    /// The fastest for the tolerance: vern9 up to --rtol 1e-6, vern7 up to 1e-4, dop853 above.
    Auto,
}

impl From<IntegratorArg> for IntegratorKind {
    fn from(arg: IntegratorArg) -> Self {
        match arg {
            IntegratorArg::Rk4 => IntegratorKind::Rk4,
            IntegratorArg::Dopri5 => IntegratorKind::Dopri5,
            IntegratorArg::Dop853 => IntegratorKind::Dop853,
            IntegratorArg::Vern7 => IntegratorKind::Vern7,
            IntegratorArg::Vern9 => IntegratorKind::Vern9,
            IntegratorArg::Auto => IntegratorKind::Auto,
        }
    }
}

impl IntegratorArg {
    /// The name in scenario files.
    pub fn name(self) -> &'static str {
        IntegratorKind::from(self).name()
    }
}

#[derive(Debug, Args)]
pub struct KeysArgs {
    /// Print the keys as Markdown tables, one per table of the file (docs/scenarios.md holds
    /// them).
    #[arg(long)]
    pub markdown: bool,
}

#[derive(Debug, Args)]
pub struct PresetsArgs {
    /// Print preset N (1 to 10) or a named example as a scenario file (edit it, then
    /// `rotpend run FILE`).
    #[arg(long, value_name = "N|NAME")]
    pub toml: Option<String>,
}
