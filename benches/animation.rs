//! Speed of the animation pipeline: `cargo bench --bench animation`.
//!
//! Renders preset 3 (2 s, 61 frames at 30 fps) at 640×640 into a GIF, the whole pipeline:
//! dense sampling, the 3-D scene, the palette, frame differencing and LZW encoding. The target
//! is at least 60 frames per second on a 2-core machine.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::time::Instant;

use rotpend_render::scene::ViewFrame;
use rotpend_render::video::{self, VideoFormat, VideoOptions};
use rotpend_scenario::{self as scenario, Preset, Source};

fn render(view: ViewFrame) -> u64 {
    let mut s = scenario::load(&Source::Preset(Preset::get(3).unwrap()), &[]).unwrap();
    s.spec.t_end = 2.0;
    let model = s.params.validate().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let opts = VideoOptions { format: VideoFormat::Gif, view, ..VideoOptions::default() };
    video::render(&model, &s, dir.path(), &opts, &|_| {}).unwrap().frames
}

fn main() {
    for view in [ViewFrame::World, ViewFrame::Pole] {
        render(view);
        let runs = 5;
        let t = Instant::now();
        let mut frames = 0;
        for _ in 0..runs {
            frames += render(view);
        }
        let secs = t.elapsed().as_secs_f64();
        println!("{view:?} view, 640x640 GIF: {:.0} frames/s ({frames} frames in {secs:.2} s)", frames as f64 / secs);
    }
    divan::main();
}

/// The whole pipeline for 61 frames, world view.
#[divan::bench(sample_count = 10)]
fn gif_61_frames_640px_world() -> u64 {
    render(ViewFrame::World)
}

/// The whole pipeline for 61 frames, pole view (the floor is redrawn every frame).
#[divan::bench(sample_count = 10)]
fn gif_61_frames_640px_pole() -> u64 {
    render(ViewFrame::Pole)
}
