//! What the analysis commands share: the scenario they study, `--set`, output folders, numbers.

use std::path::PathBuf;

use anyhow::{Result, anyhow, bail};

use crate::cli::{OutArgs, ScenarioArgs, ScenarioSource};
use rotpend_scenario::{self as scenario, Scenario, Source};

/// `KEY=VALUE` pairs of `--set`.
pub fn parse_set(set: &[String]) -> Result<Vec<(String, String)>> {
    set.iter()
        .map(|pair| {
            let (k, v) = pair.split_once('=').ok_or_else(|| {
                anyhow!("--set {}: expected KEY=VALUE, e.g. --set model.pole_rate=2*pi", scenario::expr::quote(pair))
            })?;
            Ok((k.trim().to_string(), v.trim().to_string()))
        })
        .collect()
}

/// The scenario of an analysis command (a file or a preset, with `--set` applied).
pub fn load(args: &ScenarioArgs, extra: &[(String, String)]) -> Result<Scenario> {
    load_source(&args.source, None, extra)
}

/// The scenario named by `source` (or preset `default` when it names none), with `--set` and
/// then `extra` applied.
pub fn load_source(source: &ScenarioSource, default: Option<&str>, extra: &[(String, String)]) -> Result<Scenario> {
    let mut overrides = parse_set(&source.set)?;
    overrides.extend_from_slice(extra);
    let from = match (&source.file, source.preset.as_deref().or(default)) {
        (Some(path), _) => Source::File(path),
        (None, Some(name)) => Source::preset(name).map_err(|e| anyhow!(e))?,
        (None, None) => bail!("give a scenario FILE or --preset N"),
    };
    Ok(scenario::load(&from, &overrides)?)
}

/// `--out`, or `out/NAME-COMMAND`.
pub fn out_dir(out: &OutArgs, scenario: &Scenario, command: &str) -> PathBuf {
    out.out.clone().unwrap_or_else(|| PathBuf::from("out").join(format!("{}-{command}", scenario.name)))
}

/// A number given on the command line, as an expression (`pi/3`, `1e3`), finite.
pub fn number(flag: &str, text: &str) -> Result<f64> {
    scenario::expr::evaluate(text)
        .map_err(|e| anyhow!("{flag}: cannot read \"{}\": {e}", scenario::expr::quote(text.trim())))
}

/// A number that must be > 0.
pub fn positive(flag: &str, text: &str) -> Result<f64> {
    let v = number(flag, text)?;
    if v <= 0.0 {
        bail!("{flag}: must be > 0 (got {v})");
    }
    Ok(v)
}

/// A progress bar on stderr counting `len` items called `unit` (hidden when `hidden` or empty).
pub fn progress_bar(len: u64, unit: &str, hidden: bool) -> indicatif::ProgressBar {
    if hidden || len == 0 {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    let template = format!("{{bar:30}} {{pos}}/{{len}} {unit}  {{msg}}  [{{elapsed}} < {{eta}}]");
    bar.set_style(
        indicatif::ProgressStyle::with_template(&template).unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

/// Prints a value as pretty JSON on stdout.
pub fn print_json(value: &impl serde::Serialize) -> Result<()> {
    crate::say!("{}", serde_json::to_string_pretty(value)?)?;
    Ok(())
}

/// Relative equilibria, their bifurcations and Poincaré sections of the rotating frame need a
/// constant Ω: any other drive stops `command` with a one-line error that says so.
pub fn require_constant_rate(s: &Scenario, command: &str) -> Result<()> {
    if s.params.drive != rotpend_core::model::PoleDrive::Constant {
        bail!(
            "{command}: needs a constant pole rate (relative equilibria and the rotating frame's invariants exist only then); {} has model.pole.kind = \"{}\" — give model.pole_rate instead, or use run, lyapunov or sweep",
            s.name,
            s.params.drive.kind()
        );
    }
    Ok(())
}

/// Variational equations and Poincaré sections need a smooth flow: dry friction's stick–slip
/// stops `command` with a one-line error that says so.
pub fn require_smooth_friction(s: &Scenario, command: &str) -> Result<()> {
    if s.params.dry_friction != rotpend_core::model::DryFriction::default() {
        bail!(
            "{command}: needs a smooth flow, and {} has dry friction (model.dry_friction), whose stick–slip is not; use run, or sweep --metric final-state",
            s.name
        );
    }
    Ok(())
}
