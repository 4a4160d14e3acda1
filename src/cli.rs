//! The command line, declared with clap: doc comments become `--help`.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// rotpend: a double pendulum hanging from a vertical pole that spins at a constant rate Ω.
///
/// Simulates the report's ten scenarios and any scenario file, writing the trajectory (CSV),
/// a summary (JSON) and state and energy plots (PNG, SVG) for each run.
#[derive(Debug, Parser)]
#[command(name = "rotpend", version, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a scenario file, a preset, or all ten presets.
    Run(RunArgs),
    /// List the report's ten scenarios, or print one as an editable scenario file.
    Presets(PresetsArgs),
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML); see the README for its keys. Output goes to out/NAME by default.
    #[arg(value_name = "FILE", conflicts_with_all = ["preset", "all"])]
    pub file: Option<PathBuf>,

    /// Run the report's scenario N (1 to 10, the report's §7.2 numbering). Output: out/report-NN.
    #[arg(long, value_name = "N", conflicts_with = "all")]
    pub preset: Option<u8>,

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

    /// Integrator [default: dop853, or the file's].
    #[arg(long, value_enum)]
    pub integrator: Option<IntegratorArg>,

    /// Relative tolerance of dopri5/dop853, in (0, 1) [default: 1e-10].
    #[arg(long, value_name = "TOL", allow_hyphen_values = true)]
    pub rtol: Option<String>,

    /// Absolute tolerance of dopri5/dop853, in (0, 1) [default: 1e-10].
    #[arg(long, value_name = "TOL", allow_hyphen_values = true)]
    pub atol: Option<String>,

    /// Fixed step of rk4, s [default: 0.001].
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub dt: Option<String>,

    /// Override any scenario key by its dotted path, e.g. --set model.pole_rate=2*pi
    /// --set model.link2.m=0.5 (repeatable; values may be expressions like pi/3 or "60 deg").
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,

    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorArg {
    /// Classical fixed-step Runge–Kutta 4 (step --dt).
    Rk4,
    /// Dormand–Prince 5(4), adaptive.
    Dopri5,
    /// Hairer's DOP853, 8(5,3), adaptive.
    Dop853,
}

impl IntegratorArg {
    pub fn name(self) -> &'static str {
        match self {
            IntegratorArg::Rk4 => "rk4",
            IntegratorArg::Dopri5 => "dopri5",
            IntegratorArg::Dop853 => "dop853",
        }
    }
}

#[derive(Debug, Args)]
pub struct PresetsArgs {
    /// Print preset N as a scenario file (edit it, then `rotpend run FILE`).
    #[arg(long, value_name = "N")]
    pub toml: Option<u8>,
}
