//! `rotpend presets`.

use anyhow::{Result, anyhow};

use crate::cli::PresetsArgs;
use rotpend_scenario::{PRESETS, Preset};

pub fn presets(args: &PresetsArgs) -> Result<()> {
    match args.toml {
        Some(n) => print!("{}", Preset::get(n).map_err(|e| anyhow!(e.replace("--preset", "--toml")))?.to_toml()),
        None => {
            println!("The report's ten scenarios (m = 1 kg, l = 1 m, g = 9.81 m/s², 20 s, DOP853 at 1e-10):");
            for p in &PRESETS {
                println!("{}", p.describe());
            }
            println!("\nRun one with `rotpend run --preset N`, all with `rotpend run --all`;");
            println!("`rotpend presets --toml N` prints one as a scenario file to edit.");
        }
    }
    Ok(())
}
