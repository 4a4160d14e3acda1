//! Speed of the animation pipeline: `cargo bench --bench animation`.
//!
//! Renders preset 3 (2 s, 61 frames at 30 fps) at 640×640 into a GIF, the whole pipeline:
//! dense sampling, the 3-D scene, the palette, frame differencing and LZW encoding (target: at
//! least 60 frames per second on a 2-core machine); then times `rotpend run --all` (the ten
//! presets with plots and GIFs, the release binary) into a temporary folder. Prints
//! `NAME: VALUE UNIT` lines.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;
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
        let name = format!("{view:?}").to_lowercase();
        println!("gif_640px_{name}_view: {:.0} frames/s ({frames} frames in {secs:.2} s)", frames as f64 / secs);
    }
    let best = (0..2).map(|_| run_all_secs()).fold(f64::INFINITY, f64::min);
    println!("run_all_with_gifs_wall: {best:.1} s (best of 2; ten 20 s runs, 6010 frames)");
    divan::main();
}

/// Wall time of `rotpend run --all --quiet` into a fresh folder, s.
fn run_all_secs() -> f64 {
    let dir = tempfile::tempdir().unwrap();
    let t = Instant::now();
    let status =
        Command::new(env!("CARGO_BIN_EXE_rotpend")).args(["run", "--all", "--quiet", "--out"]).arg(dir.path()).status();
    assert!(status.unwrap().success(), "rotpend run --all failed");
    t.elapsed().as_secs_f64()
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
