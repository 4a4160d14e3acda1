//! `rotpend presets`.

use anyhow::{Result, anyhow, bail};

use crate::cli::PresetsArgs;
use rotpend_scenario::{EXAMPLES, PRESETS, Source};

pub fn presets(args: &PresetsArgs) -> Result<()> {
    match &args.toml {
        Some(name) => match Source::preset(name).map_err(|e| anyhow!(e.replace("--preset", "--toml")))? {
            Source::Preset(p) => crate::terminal::text(&p.to_toml())?,
            Source::Example(e) => crate::terminal::text(e.toml)?,
            Source::File(_) | Source::Text { .. } => bail!("--toml: \"{name}\" is not a preset"),
        },
        None => {
            crate::say!("The report's ten scenarios (m = 1 kg, l = 1 m, g = 9.81 m/s², 20 s, DOP853 at 1e-10):")?;
            for p in &PRESETS {
                crate::say!("{}", p.describe())?;
            }
            crate::say!("\nExamples of a real rig (docs/physics.md §10), by name:")?;
            for e in &EXAMPLES {
                crate::say!("    {:<10}  {}", e.name, e.summary)?;
            }
            crate::say!(
                "\nRun one with `rotpend run --preset N` or `--preset NAME`, the ten with `rotpend run --all`;"
            )?;
            crate::say!("`rotpend presets --toml N` (or NAME) prints one as a scenario file to edit.")?;
        }
    }
    Ok(())
}
