//! The `rotpend` application: scenario files, the command line, CSV/JSON output, plots,
//! animations and reports, on top of the physics in [`rotpend_core`]. The `rotpend` binary only
//! maps [`run`]'s result to an exit code (and hands `view` to the viewer crate when built with
//! it).

pub mod cli;
pub mod commands;
pub mod metric;
pub mod output;
pub mod report;
pub mod terminal;

use anyhow::Result;

/// Runs the parsed command line.
pub fn run(cli: cli::Cli) -> Result<()> {
    match &cli.command {
        cli::Command::Run(args) => commands::run::run(args),
        cli::Command::Presets(args) => commands::presets::presets(args),
        cli::Command::Keys(args) => commands::keys::keys(args),
        cli::Command::Report(args) => commands::report::report(args),
        cli::Command::Equilibria(args) => commands::equilibria::equilibria(args),
        cli::Command::Bifurcation(args) => commands::bifurcation::bifurcation(args),
        cli::Command::Poincare(args) => commands::poincare::poincare(args),
        cli::Command::Lyapunov(args) => commands::lyapunov::lyapunov(args),
        cli::Command::Sweep(args) => commands::sweep::sweep(args),
        cli::Command::Merge(args) => commands::sweep::merge(args),
        cli::Command::View(_) => anyhow::bail!(
            "view: this rotpend was built without the desktop viewer; build and start it with `cargo run --release --features viewer -- view --preset 3`"
        ),
    }
}
