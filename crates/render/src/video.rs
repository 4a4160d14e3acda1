//! Animations: frames at exact frame times from the integrator's dense output, rendered with
//! the scene renderer and written as GIF (fixed palette) and/or MP4 (through `ffmpeg`).

use std::borrow::Cow;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;
use std::process::{Child, Command, Stdio};

use anyhow::{Context, Result, anyhow, bail};
use rotpend_core::model::{Model, Point3, PoleDrive, State, StickSlip, WithPole};
use rotpend_core::ode::Solver;
use serde::{Deserialize, Serialize};

use rotpend_scenario::Scenario;

use crate::paint_skia::SceneRenderer;
use crate::palette::{Quantizer, TRANSPARENT};
use crate::scene::{Overlay, ViewFrame, ViewSpec, key_colors};

/// Which files an animation is written to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VideoFormat {
    /// `animation.gif`.
    Gif,
    /// `animation.mp4`, through ffmpeg.
    Mp4,
    /// Both.
    Both,
    /// No animation.
    None,
}

impl VideoFormat {
    fn gif(self) -> bool {
        matches!(self, VideoFormat::Gif | VideoFormat::Both)
    }
    fn mp4(self) -> bool {
        matches!(self, VideoFormat::Mp4 | VideoFormat::Both)
    }
}

/// Longest trail sample spacing, s of simulated time (the trail is sampled finer than frames).
const TRAIL_SPACING: f64 = 0.01;

/// How to make the animation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VideoOptions {
    /// Files to write.
    pub format: VideoFormat,
    /// Camera frame.
    pub view: ViewFrame,
    /// Camera azimuth and elevation, degrees; `None` picks the view's default.
    pub camera_deg: Option<(f64, f64)>,
    /// Frame size, px.
    pub width: u32,
    /// Frame size, px.
    pub height: u32,
    /// Frames per second of playback.
    pub fps: f64,
    /// Simulated seconds per second of playback.
    pub speed: f64,
    /// Length of the tip's trail, simulated seconds.
    pub trail_secs: f64,
}

impl Default for VideoOptions {
    fn default() -> Self {
        Self {
            format: VideoFormat::Gif,
            view: ViewFrame::World,
            camera_deg: None,
            width: 640,
            height: 640,
            fps: 30.0,
            speed: 1.0,
            trail_secs: 2.0,
        }
    }
}

impl VideoOptions {
    /// Camera azimuth and elevation, rad.
    pub fn camera(&self) -> (f64, f64) {
        match self.camera_deg {
            Some((az, el)) => (az.to_radians(), el.to_radians()),
            None => self.view.default_camera(),
        }
    }

    /// Checks what cannot be checked by the flag parsers alone (run before any output exists).
    pub fn validate(&self) -> Result<()> {
        if self.format.mp4() {
            if self.width % 2 == 1 || self.height % 2 == 1 {
                bail!("--size: MP4 (yuv420p) needs an even width and height (got {}x{})", self.width, self.height);
            }
            ffmpeg_available()?;
        }
        Ok(())
    }

    /// Number of frames for a run of `t_end` s: one every `speed / fps` simulated seconds,
    /// from t = 0 to the last frame time not after `t_end`.
    pub fn frame_count(&self, t_end: f64) -> u64 {
        (t_end * self.fps / self.speed + 1e-9).floor() as u64 + 1
    }

    /// Playback delay of frame `k` in centiseconds, spread so that the first `k + 1` frames
    /// last `round(100 (k + 1) / fps)` cs in all (GIF delays are whole centiseconds).
    pub fn gif_delay(&self, k: u64) -> u16 {
        let end = |i: u64| (100.0 * i as f64 / self.fps).round() as i64;
        (end(k + 1) - end(k)).clamp(1, u16::MAX as i64) as u16
    }
}

/// Fails with an installation hint when `ffmpeg` cannot be started.
pub fn ffmpeg_available() -> Result<()> {
    match Command::new("ffmpeg").arg("-version").stdout(Stdio::null()).stderr(Stdio::null()).status() {
        Ok(s) if s.success() => Ok(()),
        _ => bail!(
            "--video mp4: the ffmpeg program is not on PATH; install it (Debian/Ubuntu: apt-get install ffmpeg; macOS: brew install ffmpeg) or use --video gif"
        ),
    }
}

/// What was written, for the summary.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AnimationInfo {
    pub files: Vec<String>,
    pub frames: u64,
    pub fps: f64,
    pub speed: f64,
    pub view: String,
    pub width: u32,
    pub height: u32,
}

/// One instant of an animation: the time, the links' state and the pole's angle and rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// s.
    pub t: f64,
    /// The links.
    pub state: State,
    /// φ, rad.
    pub pole_angle: f64,
    /// Ω, rad/s.
    pub pole_rate: f64,
}

impl Pose {
    /// The pose at time `t` of a model turning at its constant rate.
    pub fn constant_rate(model: &Model, t: f64, state: State) -> Self {
        Self { t, state, pole_angle: model.pole_rate() * t, pole_rate: model.pole_rate() }
    }
}

/// The poses an animation needs: every trail sample, with frames every `substeps` samples.
struct Samples {
    poses: Vec<Pose>,
    substeps: usize,
}

/// The solver behind an animation: the links alone at a constant rate (as the report's rig has
/// always been drawn), the links with the pole's angle and rate for any other drive.
enum PoseSolver<'m> {
    Constant(&'m Model, Box<Solver<&'m Model, 4>>),
    Driven(Box<Solver<WithPole, 6>>),
    /// Dry friction: the event-driven stick–slip integration.
    StickSlip(Box<StickSlip<WithPole, 6>>),
}

impl<'m> PoseSolver<'m> {
    fn new(model: &'m Model, scenario: &Scenario) -> Result<Self> {
        let (start, t_end, options) = (&scenario.initial, scenario.spec.t_end, scenario.spec.solver);
        if model.has_dry_friction() {
            let system = WithPole(model.clone());
            let y0 = system.initial(start);
            let corners = match model.drive() {
                PoleDrive::Profile(p) => p.corners(),
                _ => Vec::new(),
            };
            return Ok(PoseSolver::StickSlip(Box::new(StickSlip::new(system, 0.0, y0, t_end, options, &corners)?)));
        }
        Ok(if model.has_constant_rate() {
            PoseSolver::Constant(model, Box::new(Solver::new(model, 0.0, start.to_array(), t_end, options)?))
        } else {
            let system = WithPole(model.clone());
            let y0 = system.initial(start);
            PoseSolver::Driven(Box::new(Solver::new(system, 0.0, y0, t_end, options)?))
        })
    }

    fn pose_at(&mut self, t: f64) -> Result<Pose> {
        Ok(match self {
            PoseSolver::Constant(model, solver) => {
                Pose::constant_rate(model, t, State::from_array(&solver.advance_to(t)?))
            }
            PoseSolver::Driven(solver) => {
                let y = solver.advance_to(t)?;
                Pose { t, state: WithPole::state(&y), pole_angle: y[4], pole_rate: y[5] }
            }
            PoseSolver::StickSlip(run) => {
                let y = run.advance_to(t)?;
                Pose { t, state: WithPole::state(&y), pole_angle: y[4], pole_rate: y[5] }
            }
        })
    }
}

fn sample(model: &Model, scenario: &Scenario, opts: &VideoOptions) -> Result<Samples> {
    let frames = opts.frame_count(scenario.spec.t_end);
    let dt_frame = opts.speed / opts.fps;
    let substeps = (dt_frame / TRAIL_SPACING).ceil().max(1.0) as usize;
    let dt = dt_frame / substeps as f64;
    let count = (frames as usize - 1) * substeps + 1;
    let mut solver = PoseSolver::new(model, scenario)?;
    let mut poses = Vec::with_capacity(count);
    for j in 0..count {
        // Frame k sits exactly at k · speed / fps.
        let t = if j % substeps == 0 { (j / substeps) as f64 * dt_frame } else { j as f64 * dt };
        poses.push(solver.pose_at(t.min(scenario.spec.t_end))?);
    }
    Ok(Samples { poses, substeps })
}

/// Renders the animation of `scenario` into `dir` (a staging folder); `progress` is told of
/// each frame written.
pub fn render(
    model: &Model,
    scenario: &Scenario,
    dir: &Path,
    opts: &VideoOptions,
    progress: &dyn Fn(u64),
) -> Result<AnimationInfo> {
    let samples = sample(model, scenario, opts).with_context(|| format!("{}: animation", scenario.name))?;
    let gif = opts.format.gif().then(|| dir.join("animation.gif"));
    let mp4 = opts.format.mp4().then(|| dir.join("animation.mp4"));
    encode(model, &scenario.name, &samples, opts, gif.as_deref(), mp4.as_deref(), progress)
}

/// Writes a GIF of given frames (poses at `opts.fps`, e.g. recorded by the viewer).
pub fn write_gif(
    model: &Model,
    title: &str,
    frames: &[Pose],
    opts: &VideoOptions,
    path: &Path,
) -> Result<AnimationInfo> {
    if frames.is_empty() {
        bail!("{}: nothing recorded", path.display());
    }
    let samples = Samples { poses: frames.to_vec(), substeps: 1 };
    encode(model, title, &samples, opts, Some(path), None, &|_| {})
}

/// The frames of an animation: the samples, drawn by the scene with the trail behind the tip.
struct Frames<'a> {
    model: Model,
    samples: &'a Samples,
    renderer: SceneRenderer,
    /// The tip at every sample, in the view frame.
    tips: Vec<Point3>,
    /// Samples of trail behind each frame.
    trail_samples: usize,
}

impl<'a> Frames<'a> {
    fn new(model: &Model, title: &str, samples: &'a Samples, opts: &VideoOptions) -> Self {
        let (azimuth, elevation) = opts.camera();
        let view = ViewSpec { frame: opts.view, azimuth, elevation, width: opts.width, height: opts.height };
        let renderer = SceneRenderer::new(model.clone(), view, title);
        let tips = samples.poses.iter().map(|p| renderer.view_positions(p.pole_angle, &p.state).tip).collect();
        let n = samples.poses.len();
        let sample_dt = if n > 1 { (samples.poses[n - 1].t - samples.poses[0].t) / (n - 1) as f64 } else { 1.0 };
        let trail_samples = (opts.trail_secs / sample_dt.max(1e-12)).round() as usize;
        Self { model: model.clone(), samples, renderer, tips, trail_samples }
    }

    fn count(&self) -> u64 {
        ((self.samples.poses.len() - 1) / self.samples.substeps + 1) as u64
    }

    /// Draws frame `k` into `pixmap`.
    fn draw(&mut self, pixmap: &mut tiny_skia::Pixmap, k: u64) {
        let j = k as usize * self.samples.substeps;
        let p = &self.samples.poses[j];
        let jacobi = self.model.has_constant_rate().then(|| self.model.energies(&p.state).jacobi);
        let overlay = Overlay { t: p.t, pole_angle: p.pole_angle, pole_rate: p.pole_rate, jacobi };
        self.renderer.render(pixmap, &p.state, overlay, &self.tips[j.saturating_sub(self.trail_samples)..=j]);
    }

    /// One palette for the whole animation, from frames spread over it.
    fn palette(&mut self) -> Quantizer {
        let last = self.count() - 1;
        let picks: Vec<tiny_skia::Pixmap> = (0..6)
            .map(|i| {
                let mut p = self.renderer.new_pixmap();
                self.draw(&mut p, i * last / 5);
                p
            })
            .collect();
        Quantizer::from_samples(&picks, &key_colors())
    }
}

fn encode(
    model: &Model,
    title: &str,
    samples: &Samples,
    opts: &VideoOptions,
    gif_path: Option<&Path>,
    mp4_path: Option<&Path>,
    progress: &dyn Fn(u64),
) -> Result<AnimationInfo> {
    let mut frames = Frames::new(model, title, samples, opts);
    let mut files = Vec::new();
    let mut gif = None;
    if let Some(path) = gif_path {
        let quantizer = frames.palette();
        gif = Some((GifOut::create(path, opts, quantizer.palette())?, quantizer));
        files.push(file_name(path));
    }
    let mut mp4 = match mp4_path {
        Some(path) => {
            files.push(file_name(path));
            Some(Mp4Out::spawn(path, opts)?)
        }
        None => None,
    };

    let mut pixmap = frames.renderer.new_pixmap();
    let mut indices = Vec::new();
    for k in 0..frames.count() {
        frames.draw(&mut pixmap, k);
        if let Some((g, q)) = gif.as_mut() {
            q.indices(&pixmap, &mut indices);
            g.write(&indices, opts.gif_delay(k))?;
        }
        if let Some(m) = mp4.as_mut() {
            m.write(pixmap.data())?;
        }
        progress(1);
    }
    if let Some((g, _)) = gif {
        g.finish()?;
    }
    if let Some(m) = mp4 {
        m.finish()?;
    }
    Ok(AnimationInfo {
        files,
        frames: frames.count(),
        fps: opts.fps,
        speed: opts.speed,
        view: opts.view.name().into(),
        width: opts.width,
        height: opts.height,
    })
}

fn file_name(p: &Path) -> String {
    p.file_name().map_or_else(|| p.display().to_string(), |n| n.to_string_lossy().into_owned())
}

/// Errors name the file, not the (staging) folder it is written in: the caller knows which
/// folder the user asked for.
struct GifOut {
    name: String,
    encoder: gif::Encoder<BufWriter<File>>,
    width: u16,
    height: u16,
    previous: Vec<u8>,
    patch: Vec<u8>,
}

impl GifOut {
    fn create(path: &Path, opts: &VideoOptions, palette: &[u8]) -> Result<Self> {
        let name = file_name(path);
        let file = File::create(path).with_context(|| format!("{name}: cannot create"))?;
        let (width, height) = (opts.width as u16, opts.height as u16);
        let mut encoder = gif::Encoder::new(BufWriter::with_capacity(1 << 20, file), width, height, palette)
            .map_err(|e| anyhow!("{name}: {e}"))?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(|e| anyhow!("{name}: {e}"))?;
        Ok(Self { name, encoder, width, height, previous: Vec::new(), patch: Vec::new() })
    }

    fn write(&mut self, indices: &[u8], delay: u16) -> Result<()> {
        let (w, h) = (self.width as usize, self.height as usize);
        let frame = if self.previous.len() != indices.len() {
            gif::Frame {
                width: self.width,
                height: self.height,
                buffer: Cow::Borrowed(indices),
                delay,
                ..gif::Frame::default()
            }
        } else {
            // Bounding box of the change.
            let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
            for y in 0..h {
                let (row, prev) = (&indices[y * w..(y + 1) * w], &self.previous[y * w..(y + 1) * w]);
                if let Some(first) = row.iter().zip(prev).position(|(a, b)| a != b) {
                    let last = w - 1 - row.iter().rev().zip(prev.iter().rev()).position(|(a, b)| a != b).unwrap_or(0);
                    (x0, x1, y0, y1) = (x0.min(first), x1.max(last), y0.min(y), y);
                }
            }
            if x0 > x1 {
                (x0, x1, y0, y1) = (0, 0, 0, 0);
            }
            self.patch.clear();
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let (a, b) = (indices[y * w + x], self.previous[y * w + x]);
                    self.patch.push(if a == b { TRANSPARENT } else { a });
                }
            }
            gif::Frame {
                left: x0 as u16,
                top: y0 as u16,
                width: (x1 - x0 + 1) as u16,
                height: (y1 - y0 + 1) as u16,
                buffer: Cow::Borrowed(&self.patch),
                transparent: Some(TRANSPARENT),
                dispose: gif::DisposalMethod::Keep,
                delay,
                ..gif::Frame::default()
            }
        };
        self.encoder.write_frame(&frame).map_err(|e| anyhow!("{}: cannot write: {e}", self.name))?;
        self.previous.clear();
        self.previous.extend_from_slice(indices);
        Ok(())
    }

    fn finish(self) -> Result<()> {
        let name = self.name;
        let mut writer = self.encoder.into_inner().map_err(|e| anyhow!("{name}: cannot write: {e}"))?;
        writer.flush().with_context(|| format!("{name}: cannot write"))
    }
}

struct Mp4Out {
    name: String,
    child: Child,
}

impl Mp4Out {
    fn spawn(path: &Path, opts: &VideoOptions) -> Result<Self> {
        let child = Command::new("ffmpeg")
            .args(["-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgba", "-s"])
            .arg(format!("{}x{}", opts.width, opts.height))
            .arg("-r")
            .arg(format!("{}", opts.fps))
            .args([
                "-i",
                "-",
                "-c:v",
                "libx264",
                "-preset",
                "veryfast",
                "-crf",
                "20",
                "-pix_fmt",
                "yuv420p",
                "-movflags",
                "+faststart",
            ])
            .arg(path)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .context("--video mp4: cannot start ffmpeg")?;
        Ok(Self { name: file_name(path), child })
    }

    fn write(&mut self, rgba: &[u8]) -> Result<()> {
        match self.child.stdin.as_mut() {
            Some(stdin) => {
                stdin.write_all(rgba).with_context(|| format!("{}: ffmpeg stopped reading frames", self.name))
            }
            None => bail!("{}: ffmpeg has no input", self.name),
        }
    }

    fn finish(mut self) -> Result<()> {
        drop(self.child.stdin.take());
        let out = self.child.wait_with_output().context("ffmpeg did not finish")?;
        if !out.status.success() {
            let msg = String::from_utf8_lossy(&out.stderr).trim().replace('\n', " ");
            bail!("{}: ffmpeg failed: {msg}", self.name);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use rotpend_scenario::{Preset, Source, load};

    #[test]
    fn recorded_frames_become_a_gif_with_one_frame_each() {
        let s = load(&Source::Preset(Preset::get(4).unwrap()), &[]).unwrap();
        let model = s.params.validate().unwrap();
        let mut solver = Solver::new(&model, 0.0, s.initial.to_array(), 10.0, s.spec.solver).unwrap();
        let frames: Vec<Pose> = (0..12)
            .map(|k| {
                let t = k as f64 / 30.0;
                Pose::constant_rate(&model, t, State::from_array(&solver.advance_to(t).unwrap()))
            })
            .collect();
        let dir = std::env::temp_dir().join(format!("rotpend-write-gif-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("rec.gif");
        let opts = VideoOptions { width: 64, height: 48, ..VideoOptions::default() };
        let info = write_gif(&model, "rec", &frames, &opts, &path).unwrap();
        assert_eq!(info.frames, 12);
        let mut d = gif::DecodeOptions::new().read_info(File::open(&path).unwrap()).unwrap();
        let mut n = 0;
        while d.read_next_frame().unwrap().is_some() {
            n += 1;
        }
        assert_eq!(n, 12);
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(write_gif(&model, "rec", &[], &opts, &path).is_err());
    }
}
