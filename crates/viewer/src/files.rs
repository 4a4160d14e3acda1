//! What the viewer writes: the current setup as a scenario file, a recording as a GIF. Each
//! returns the line for the status bar.

use std::path::Path;

use rotpend_core::model::Model;
use rotpend_core::simulate::Sample;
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
    let scenario = match sim.to_scenario(&name, base) {
        Ok(s) => s,
        Err(e) => return format!("not saved: {e}"),
    };
    let text = match scenario.to_toml() {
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

/// Writes recorded frames (the sample at each) to `path` as a GIF at 30 fps, keeping the frames
/// nearest to each 1/30 s of wall time.
pub fn write_recording(model: &Model, title: &str, frames: &[Sample], playback: Playback, path: &Path) -> String {
    if frames.len() < 2 {
        return "nothing recorded".into();
    }
    let span = frames[frames.len() - 1].t - frames[0].t;
    let wanted = ((span / playback.speed * RECORDING_FPS).floor() as usize).max(1) + 1;
    let picked: Vec<Sample> = (0..wanted).map(|k| frames[(k * (frames.len() - 1)) / (wanted - 1).max(1)]).collect();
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use rotpend_scenario::{Source, load};

    #[test]
    fn a_recording_of_a_turning_free_pole_writes_its_poses() {
        let s = load(&Source::preset("motor").unwrap(), &[]).unwrap();
        let mut sim = LiveSim::new(&s).unwrap();
        let mut frames = vec![sim.pose()];
        for _ in 0..20 {
            sim.advance_by(1.0 / 30.0).unwrap();
            frames.push(sim.pose());
        }
        assert!(frames.last().unwrap().pole_angle > 0.0, "the motor turns the pole");
        let dir = std::env::temp_dir().join(format!("rotpend-viewer-gif-{}", std::process::id()));
        let path = dir.join("motor.gif");
        let playback = Playback { speed: 1.0, view: rotpend_render::scene::ViewFrame::World };
        let status = write_recording(sim.model(), "motor", &frames, playback, &path);
        let written = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(status.starts_with("wrote") && status.contains("(21 frames)"), "{status}");
        assert!(written > 1000, "{written} bytes");
        assert_eq!(write_recording(sim.model(), "motor", &frames[..1], playback, &path), "nothing recorded");
    }
}
