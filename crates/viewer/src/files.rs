//! What the viewer writes: the current setup as a scenario file, a recording as a GIF. Each
//! returns the line for the status bar.

use std::path::Path;

use rotpend_core::model::{Model, State};
use rotpend_render::video::{self, VideoFormat, VideoOptions};
use rotpend_scenario::Scenario;

use crate::simulation::LiveSim;

/// Frames per second of a written recording.
const RECORDING_FPS: f64 = 30.0;

fn make_parent(path: &Path) -> Result<(), String> {
    match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) => std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display())),
        None => Ok(()),
    }
}

/// Writes the current setup to `path`; `rotpend run FILE` reproduces the segment since the last
/// reset or parameter change.
pub fn save(sim: &LiveSim, base: &Scenario, path: &Path) -> String {
    let name = path.file_stem().map_or("viewer".into(), |s| s.to_string_lossy().into_owned());
    let text = match sim.to_scenario(&name, base).to_toml() {
        Ok(t) => t,
        Err(e) => return format!("not saved: {e:#}"),
    };
    if let Err(e) = make_parent(path) {
        return format!("not saved: {e}");
    }
    match std::fs::write(path, text) {
        Ok(()) => format!("saved {} (rotpend run {} reproduces it)", path.display(), path.display()),
        Err(e) => format!("not saved: {}: {e}", path.display()),
    }
}

/// How a recording is played back.
#[derive(Debug, Clone, Copy)]
pub struct Playback {
    /// Simulated seconds per wall second while it was recorded.
    pub speed: f64,
    /// The camera's frame.
    pub view: rotpend_render::scene::ViewFrame,
}

/// Writes recorded `(t, state)` frames to `path` as a GIF at 30 fps, keeping the frames nearest
/// to each 1/30 s of wall time.
pub fn write_recording(model: &Model, title: &str, frames: &[(f64, State)], playback: Playback, path: &Path) -> String {
    if frames.len() < 2 {
        return "nothing recorded".into();
    }
    let span = frames[frames.len() - 1].0 - frames[0].0;
    let wanted = ((span / playback.speed * RECORDING_FPS).floor() as usize).max(1) + 1;
    let picked: Vec<(f64, State)> =
        (0..wanted).map(|k| frames[(k * (frames.len() - 1)) / (wanted - 1).max(1)]).collect();
    let opts = VideoOptions {
        format: VideoFormat::Gif,
        view: playback.view,
        fps: RECORDING_FPS,
        speed: playback.speed,
        ..VideoOptions::default()
    };
    if let Err(e) = make_parent(path) {
        return format!("not written: {e}");
    }
    match video::write_gif(model, title, &picked, &opts, path) {
        Ok(info) => format!("wrote {} ({} frames)", path.display(), info.frames),
        Err(e) => format!("not written: {e:#}"),
    }
}
