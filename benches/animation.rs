//! Speed of the animation pipeline: `cargo bench --bench animation`.
//!
//! Renders preset 3 (2 s, 61 frames at 30 fps) at 640×640 into a GIF, the whole pipeline:
//! dense sampling, the 3-D scene, the palette, frame differencing and LZW encoding (target: at
//! least 60 frames per second on a 2-core machine); our LZW against weezl's, and the shapes
//! painted by distance (`shade`, `stroke`) against tiny-skia's filler; then times
//! `rotpend run --all` (the ten presets with plots and GIFs, the release binary) into a
//! temporary folder. Prints
//! `NAME: VALUE UNIT` lines.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;
use std::time::Instant;

use rotpend_core::model::State;
use rotpend_core::ode::Solver;
use rotpend_render::lzw::LzwEncoder;
use rotpend_render::paint_skia::SceneRenderer;
use rotpend_render::palette::{Quantizer, TRANSPARENT};
use rotpend_render::pixel_box::PixelBoxes;
use rotpend_render::primitive::{Fill, Pt, Stop};
use rotpend_render::scene::{Overlay, ViewFrame, ViewSpec, key_colors};
use rotpend_render::shade::Shading;
use rotpend_render::stroke::StrokeMask;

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
    painters_against_tiny_skia();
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

/// The shapes painted by distance against tiny-skia's path filler on the same shapes: the
/// world view's pole (a quad 23 × 360 px with a four-stop gradient across) and a trail band (30
/// links of a curve, 2.4 px wide, translucent).
fn painters_against_tiny_skia() {
    use tiny_skia::{FillRule, GradientStop, LinearGradient, Paint, PathBuilder, Pixmap, Point, SpreadMode, Stroke};
    let time = |f: &mut dyn FnMut()| {
        let (runs, t) = (300, Instant::now());
        (0..runs).for_each(|_| f());
        t.elapsed().as_secs_f64() / runs as f64 * 1e6
    };
    let mut pixmap = Pixmap::new(640, 640).unwrap();
    let quad = [Pt::new(300.2, 100.0), Pt::new(323.4, 100.0), Pt::new(323.4, 460.0), Pt::new(300.2, 460.0)];
    let stop = |offset, color| Stop { offset, color };
    let stops = vec![
        stop(0.0, [120, 120, 130, 255]),
        stop(0.3, [210, 210, 220, 255]),
        stop(0.6, [150, 150, 160, 255]),
        stop(1.0, [60, 60, 70, 255]),
    ];
    let (from, to) = (Pt::new(300.2, 280.0), Pt::new(323.4, 280.0));
    let fill = Fill::Linear { from, to, stops: stops.clone() };
    let mut shader = Shading::new();
    let ours = time(&mut || assert!(shader.fill_convex(&mut pixmap, &quad, &fill)));
    let mut pb = PathBuilder::new();
    pb.move_to(quad[0].x, quad[0].y);
    quad[1..].iter().for_each(|p| pb.line_to(p.x, p.y));
    pb.close();
    let path = pb.finish().unwrap();
    let skia_stops = stops
        .iter()
        .map(|s| GradientStop::new(s.offset, tiny_skia::Color::from_rgba8(s.color[0], s.color[1], s.color[2], 255)));
    let shader = LinearGradient::new(
        Point::from_xy(from.x, from.y),
        Point::from_xy(to.x, to.y),
        skia_stops.collect(),
        SpreadMode::Pad,
        tiny_skia::Transform::identity(),
    )
    .unwrap();
    let paint = Paint { shader, ..Paint::default() };
    let theirs =
        time(&mut || pixmap.fill_path(&path, &paint, FillRule::Winding, tiny_skia::Transform::identity(), None));
    println!("shade_pole_ours: {ours:.1} us");
    println!("shade_pole_tiny_skia: {theirs:.1} us");
    println!("shade_pole_over_tiny_skia: {:.1} x", theirs / ours);

    let curve: Vec<Pt> = (0..=30)
        .map(|k| k as f32 / 30.0)
        .map(|s| Pt::new(100.0 + 400.0 * s, 300.0 + 120.0 * (5.0 * s).sin()))
        .collect();
    let color = [196, 36, 36, 150];
    let mut mask = StrokeMask::new();
    let mut touched = PixelBoxes::default();
    let ours = time(&mut || mask.stroke(&mut pixmap, &curve, 2.4, color, &mut touched));
    let mut pb = PathBuilder::new();
    pb.move_to(curve[0].x, curve[0].y);
    curve[1..].iter().for_each(|p| pb.line_to(p.x, p.y));
    let path = pb.finish().unwrap();
    let mut paint = Paint::default();
    paint.set_color_rgba8(color[0], color[1], color[2], color[3]);
    let stroke = Stroke {
        width: 2.4,
        line_cap: tiny_skia::LineCap::Round,
        line_join: tiny_skia::LineJoin::Round,
        ..Stroke::default()
    };
    let theirs = time(&mut || pixmap.stroke_path(&path, &paint, &stroke, tiny_skia::Transform::identity(), None));
    println!("stroke_trail_band_ours: {ours:.1} us");
    println!("stroke_trail_band_tiny_skia: {theirs:.1} us");
    println!("stroke_trail_band_over_tiny_skia: {:.1} x", theirs / ours);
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
