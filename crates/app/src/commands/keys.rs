//! `rotpend keys`: the scenario keys, for a person (one line each) or for docs/scenarios.md
//! (Markdown).

use anyhow::Result;

use crate::cli::KeysArgs;
use rotpend_scenario::key_table;

pub fn keys(args: &KeysArgs) -> Result<()> {
    let text = if args.markdown { key_table::markdown() } else { key_table::plain() };
    crate::terminal::text(&text)?;
    Ok(())
}
