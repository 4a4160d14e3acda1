//! The `rotpend` binary: parse, run, map the result to an exit code.

use std::process::ExitCode;

use clap::Parser;
use clap::error::ErrorKind;

fn main() -> ExitCode {
    let cli = match rotpend_app::cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e)
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) =>
        {
            e.exit()
        }
        Err(e) => {
            // clap's message on one line, without the usage footer.
            let text = e.render().to_string();
            let lines: Vec<&str> = text
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty() && !l.starts_with("Usage:") && !l.starts_with("For more information"))
                .collect();
            rotpend_app::note!("{}", lines.join(" "));
            return ExitCode::from(2);
        }
    };
    // Ctrl-C and SIGTERM remove the staging folders of unfinished output before exiting.
    if let Err(e) = rotpend_app::output::staging::remove_on_interrupt() {
        rotpend_app::note!("warning: {e:#}");
    }
    let result = match cli.command {
        #[cfg(feature = "viewer")]
        rotpend_app::cli::Command::View(args) => view(&args),
        _ => rotpend_app::run(cli),
    };
    match result {
        // Ctrl-C removed the output being written, so the run failed on it: not an error to show.
        Err(_) if rotpend_app::output::staging::was_interrupted() => {
            rotpend_app::output::staging::wait_for_cleanup();
            ExitCode::from(rotpend_app::output::staging::INTERRUPTED_EXIT_CODE as u8)
        }
        Ok(()) => ExitCode::SUCCESS,
        // The reader of standard output went away (`rotpend presets | head -1`): nothing to say.
        Err(e) if rotpend_app::terminal::is_closed_pipe(&e) => {
            ExitCode::from(rotpend_app::terminal::CLOSED_PIPE_EXIT_CODE)
        }
        Err(e) => {
            // One line: the error and its causes, joined by ": ".
            rotpend_app::note!("error: {}", format!("{e:#}").replace('\n', " "));
            ExitCode::from(2)
        }
    }
}

/// `rotpend view`: resolves the scenario (preset 3 when none is named) and opens the viewer.
#[cfg(feature = "viewer")]
fn view(args: &rotpend_app::cli::ViewArgs) -> anyhow::Result<()> {
    let scenario = rotpend_app::commands::common::load_source(&args.scenario, Some("3"), &[])?;
    let screenshots = match &args.screenshot {
        Some(dir) => Some(rotpend_viewer::ShotPlan::new(dir, &args.screenshot_at)?),
        None => None,
    };
    let options = rotpend_viewer::Options { size: args.size, screenshots };
    rotpend_viewer::run(scenario, options).map_err(|e| anyhow::Error::new(e).context("view"))
}
