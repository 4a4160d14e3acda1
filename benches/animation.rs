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

use rotpend_core::model::State;
use rotpend_core::ode::Solver;
use rotpend_render::lzw::LzwEncoder;
use rotpend_render::paint_skia::SceneRenderer;
use rotpend_render::palette::{Quantizer, TRANSPARENT};
use rotpend_render::scene::{Overlay, ViewFrame, ViewSpec, key_colors};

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
    lzw_against_weezl();
    let best = (0..2).map(|_| run_all_secs()).fold(f64::INFINITY, f64::min);
    println!("run_all_with_gifs_wall: {best:.1} s (best of 2; ten 20 s runs, 6010 frames)");
    divan::main();
}

/// Our GIF LZW against weezl's (the gif crate's) on what a GIF frame of preset 3 holds: the
/// palette indices of frame 31 with the pixels unchanged since frame 30 transparent.
fn lzw_against_weezl() {
    let s = scenario::load(&Source::Preset(Preset::get(3).unwrap()), &[]).unwrap();
    let model = s.params.validate().unwrap();
    let (azimuth, elevation) = ViewFrame::World.default_camera();
    let view = ViewSpec { frame: ViewFrame::World, azimuth, elevation, width: 640, height: 640 };
    let mut renderer = SceneRenderer::new(model.clone(), view, "bench");
    let mut solver = Solver::new(&model, 0.0, s.initial.to_array(), 2.0, s.spec.solver).unwrap();
    let frames: Vec<_> = (30..32)
        .map(|k| {
            let t = k as f64 / 30.0;
            let state = State::from_array(&solver.advance_to(t).unwrap());
            let mut p = renderer.new_pixmap();
            renderer.render(&mut p, &state, Overlay::constant_rate(&model, t, &state), &[]);
            p
        })
        .collect();
    let q = Quantizer::from_samples(&frames, &key_colors());
    let (mut a, mut b) = (Vec::new(), Vec::new());
    q.indices(&frames[0], &mut a);
    q.indices(&frames[1], &mut b);
    let patch: Vec<u8> =
        b.iter().zip(&a).map(|(&now, &before)| if now == before { TRANSPARENT } else { now }).collect();
    let time = |f: &mut dyn FnMut() -> usize| {
        let (runs, t) = (200, Instant::now());
        let bytes = (0..runs).map(|_| f()).sum::<usize>() / runs;
        (t.elapsed().as_secs_f64() / runs as f64 * 1e6, bytes)
    };
    let mut ours = LzwEncoder::new();
    let mut out = Vec::new();
    let (us, ours_len) = time(&mut || {
        out.clear();
        ours.encode(&patch, &mut out);
        out.len()
    });
    let (them, their_len) =
        time(&mut || weezl::encode::Encoder::new(weezl::BitOrder::Lsb, 8).encode(&patch).unwrap().len() + 1);
    println!("lzw_frame_640px_ours: {us:.0} us ({ours_len} bytes)");
    println!("lzw_frame_640px_weezl: {them:.0} us ({their_len} bytes)");
    println!("lzw_weezl_over_ours: {:.1} x", them / us);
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
