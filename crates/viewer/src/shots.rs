//! Screenshots for tests: at given wall-clock times the window captures itself, writes PNGs
//! and, after the last, prints the frame rate and closes.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use eframe::egui;

use crate::error::ViewerError;

/// When to take which screenshot.
pub struct ShotPlan {
    dir: PathBuf,
    times: Vec<f64>,
    next: usize,
    pending: Arc<Mutex<usize>>,
    frames: u64,
    started: Option<f64>,
}

impl ShotPlan {
    /// Parses `1,2` into times and checks the folder can be written.
    pub fn new(dir: &Path, times: &str) -> Result<Self, ViewerError> {
        let times: Vec<f64> = times
            .split(',')
            .map(|t| {
                t.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite() && *v >= 0.0)
                    .ok_or_else(|| ViewerError::ScreenshotTime { text: t.to_string() })
            })
            .collect::<Result<_, _>>()?;
        if times.is_empty() {
            return Err(ViewerError::NoScreenshotTimes);
        }
        std::fs::create_dir_all(dir).map_err(|source| ViewerError::ScreenshotDir { dir: dir.to_path_buf(), source })?;
        Ok(Self { dir: dir.to_path_buf(), times, next: 0, pending: Arc::new(Mutex::new(0)), frames: 0, started: None })
    }

    /// Called every frame: requests due screenshots, closes the window when all are written.
    pub fn frame(&mut self, ctx: &egui::Context) {
        let now = ctx.input(|i| i.time);
        let start = *self.started.get_or_insert(now);
        self.frames += 1;
        if self.next < self.times.len() && now - start >= self.times[self.next] {
            self.next += 1;
            let path = self.dir.join(format!("shot-{}.png", self.next));
            let pending = Arc::clone(&self.pending);
            if let Ok(mut p) = pending.lock() {
                *p += 1;
            }
            ctx.request_screenshot(move |image: Arc<egui::ColorImage>| {
                let [w, h] = image.size;
                let rgba: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
                if let Err(e) = image::save_buffer(&path, &rgba, w as u32, h as u32, image::ColorType::Rgba8) {
                    eprintln!("error: {}: {e}", path.display());
                }
                if let Ok(mut p) = pending.lock() {
                    *p -= 1;
                }
            });
        }
        let done = self.next == self.times.len() && self.pending.lock().map(|p| *p == 0).unwrap_or(true);
        if done {
            let secs = now - start;
            eprintln!("viewer: {} frames in {secs:.2} s ({:.1} fps)", self.frames, self.frames as f64 / secs.max(1e-9));
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        ctx.request_repaint();
    }
}
