//! One module per subcommand.

pub mod presets;
pub mod report;
pub mod run;
