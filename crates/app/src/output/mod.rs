//! What a run writes: the trajectory CSV, the summary JSON, the plots, all staged in a temporary
//! folder that is renamed into place only when complete.

pub mod drive_text;
pub mod heatmap;
pub mod plots;
pub mod staging;
pub mod summary;
pub mod ticks;
pub mod trajectory;
