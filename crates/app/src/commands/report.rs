//! `rotpend report`.

use anyhow::Result;

use crate::cli::ReportArgs;
use crate::report::{RunRecord, write_page};

pub fn report(args: &ReportArgs) -> Result<()> {
    let runs = args.runs.iter().map(|d| RunRecord::load(d)).collect::<Result<Vec<_>>>()?;
    let page = write_page(&runs, &args.out)?;
    crate::say!("{} runs → {}", runs.len(), page.display())?;
    Ok(())
}
