//! Animations: frames at exact frame times from the integrator's dense output, rendered with
//! the scene renderer and written as GIF (fixed palette) and/or MP4 (through `ffmpeg`).

use std::borrow::Cow;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;
use std::process::{Child, Command, Stdio};

use anyhow::{Context, Result, anyhow, bail};
use rotpend_core::model::{Model, Point3, State};
use rotpend_core::simulate::{Integration, Sample, Start};
use serde::{Deserialize, Serialize};

use rotpend_scenario::Scenario;

use crate::lzw::LzwEncoder;
use crate::paint_skia::{Canvas, SceneRenderer};
use crate::palette::{Quantizer, TRANSPARENT};
use crate::pixel_box::{PixelBox, PixelBoxes};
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

/// Most frames one animation may have (an hour of video at 30 fps, some 500 MB of GIF at
/// 640 × 640), so that a typo in `--speed` cannot fill memory or a disk.
pub const MAX_FRAMES: u64 = 108_000;

/// Most instants one animation samples (frames and the trail's samples between them).
pub const MAX_POSES: u64 = 10_000_000;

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

    /// Checks that an animation of a run of `t_end` s stays within [`MAX_FRAMES`] frames and
    /// [`MAX_POSES`] poses (frames and the trail's finer samples between them); with
    /// [`VideoFormat::None`] there is none, and nothing to check.
    pub fn check_length(&self, t_end: f64) -> Result<()> {
        if self.format == VideoFormat::None {
            return Ok(());
        }
        let frames = t_end * self.fps / self.speed;
        if !(frames <= MAX_FRAMES as f64) {
            let frames = if frames < 1e12 { format!("{}", frames.floor() + 1.0) } else { format!("{frames:.3e}") };
            bail!(
                "--speed {}: would give {frames} frames over t_end = {t_end} s at --fps {}, more than {MAX_FRAMES}; raise --speed or lower --fps, or make no animation (--video none)",
                self.speed,
                self.fps
            );
        }
        let poses = frames * (self.speed / self.fps / TRAIL_SPACING).ceil().max(1.0);
        if !(poses < MAX_POSES as f64) {
            bail!(
                "t_end: an animation of {t_end} s would sample the trail at {poses:.3e} instants (one every {TRAIL_SPACING} s at most), more than {MAX_POSES}; animate a shorter run (--video none for no animation)"
            );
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

/// The samples an animation needs: every trail sample, with frames every `substeps` samples.
struct Samples {
    poses: Vec<Sample>,
    substeps: usize,
}

fn sample(model: &Model, scenario: &Scenario, opts: &VideoOptions) -> Result<Samples> {
    opts.check_length(scenario.spec.t_end)?;
    let frames = opts.frame_count(scenario.spec.t_end);
    let dt_frame = opts.speed / opts.fps;
    let substeps = (dt_frame / TRAIL_SPACING).ceil().max(1.0) as usize;
    let dt = dt_frame / substeps as f64;
    let count = (frames as usize - 1) * substeps + 1;
    // The run's own integration, so that the animation shows the trajectory of trajectory.csv.
    let start = Start::at_zero(model, scenario.initial);
    let mut run = Integration::new(model, &start, scenario.spec.t_end, scenario.spec.solver)?;
    let mut poses = Vec::with_capacity(count);
    for j in 0..count {
        // Frame k sits exactly at k · speed / fps.
        let t = if j % substeps == 0 { (j / substeps) as f64 * dt_frame } else { j as f64 * dt };
        poses.push(run.sample_at(t.min(scenario.spec.t_end))?);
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

/// Writes a GIF of given frames (samples at `opts.fps`, e.g. recorded by the viewer).
pub fn write_gif(
    model: &Model,
    title: &str,
    frames: &[Sample],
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

    /// The sample of frame `k`, its state and its overlay.
    fn content(&self, k: u64) -> (usize, State, Overlay) {
        let j = k as usize * self.samples.substeps;
        let p = &self.samples.poses[j];
        let jacobi = self.model.has_constant_rate().then(|| self.model.energies(&p.state).jacobi);
        (j, p.state, Overlay { t: p.t, pole_angle: p.pole_angle, pole_rate: p.pole_rate, jacobi })
    }

    /// Draws frame `k` into `pixmap`.
    fn draw(&mut self, pixmap: &mut tiny_skia::Pixmap, k: u64) {
        let (j, state, overlay) = self.content(k);
        let trail = &self.tips[j.saturating_sub(self.trail_samples)..=j];
        self.renderer.render(pixmap, &state, overlay, trail);
    }

    /// Draws frame `k` on `canvas` (which holds an earlier frame, or nothing): the pixels that
    /// may have changed.
    fn draw_next(&mut self, canvas: &mut Canvas, k: u64) -> PixelBoxes {
        let (j, state, overlay) = self.content(k);
        let trail = &self.tips[j.saturating_sub(self.trail_samples)..=j];
        self.renderer.render_canvas(canvas, &state, overlay, trail)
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

    let mut canvas = frames.renderer.new_canvas();
    let mut indices = Vec::new();
    for k in 0..frames.count() {
        // Only the pixels that may have changed are quantized and compared.
        let changed = frames.draw_next(&mut canvas, k);
        if let Some((g, q)) = gif.as_mut() {
            q.update_indices(canvas.pixmap(), &changed, &mut indices);
            g.write(&indices, &changed, opts.gif_delay(k))?;
        }
        if let Some(m) = mp4.as_mut() {
            m.write(canvas.pixmap().data())?;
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
    lzw: LzwEncoder,
    compressed: Vec<u8>,
}

impl GifOut {
    fn create(path: &Path, opts: &VideoOptions, palette: &[u8]) -> Result<Self> {
        let name = file_name(path);
        let file = File::create(path).with_context(|| format!("{name}: cannot create"))?;
        let (width, height) = (opts.width as u16, opts.height as u16);
        let mut encoder = gif::Encoder::new(BufWriter::with_capacity(1 << 20, file), width, height, palette)
            .map_err(|e| anyhow!("{name}: {e}"))?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(|e| anyhow!("{name}: {e}"))?;
        let (previous, patch, compressed) = (Vec::new(), Vec::new(), Vec::new());
        Ok(Self { name, encoder, width, height, previous, patch, lzw: LzwEncoder::new(), compressed })
    }

    /// Writes the frame of palette `indices`, which differ from the previous frame's only
    /// within `changed`: as the box of the pixels that differ, unchanged ones transparent.
    fn write(&mut self, indices: &[u8], changed: &PixelBoxes, delay: u16) -> Result<()> {
        let w = self.width as usize;
        self.compressed.clear();
        let frame = if self.previous.len() != indices.len() {
            self.previous.clear();
            self.previous.extend_from_slice(indices);
            self.lzw.encode(indices, &mut self.compressed);
            gif::Frame {
                width: self.width,
                height: self.height,
                buffer: Cow::Borrowed(&self.compressed),
                delay,
                ..gif::Frame::default()
            }
        } else {
            let differ = changed.boxes().iter().filter_map(|b| difference(indices, &self.previous, w, *b));
            let (x0, y0, x1, y1) =
                differ.reduce(|a, b| (a.0.min(b.0), a.1.min(b.1), a.2.max(b.2), a.3.max(b.3))).unwrap_or((0, 0, 1, 1));
            self.patch.clear();
            for y in y0..y1 {
                let row = y * w + x0..y * w + x1;
                let (now, before) = (&indices[row.clone()], &self.previous[row]);
                self.patch.extend(now.iter().zip(before).map(|(&a, &b)| if a == b { TRANSPARENT } else { a }));
            }
            for row in changed.boxes().iter().flat_map(|b| b.rows(w, 1)) {
                self.previous[row.clone()].copy_from_slice(&indices[row]);
            }
            self.lzw.encode(&self.patch, &mut self.compressed);
            gif::Frame {
                left: x0 as u16,
                top: y0 as u16,
                width: (x1 - x0) as u16,
                height: (y1 - y0) as u16,
                buffer: Cow::Borrowed(&self.compressed),
                transparent: Some(TRANSPARENT),
                dispose: gif::DisposalMethod::Keep,
                delay,
                ..gif::Frame::default()
            }
        };
        self.encoder.write_lzw_pre_encoded_frame(&frame).map_err(|e| anyhow!("{}: cannot write: {e}", self.name))
    }

    fn finish(self) -> Result<()> {
        let name = self.name;
        let mut writer = self.encoder.into_inner().map_err(|e| anyhow!("{name}: cannot write: {e}"))?;
        writer.flush().with_context(|| format!("{name}: cannot write"))
    }
}

/// The box `(x0, y0, x1, y1)` (half-open) of the pixels where `now` and `before` (rows of
/// `width`) differ, looked for within `within`; `None` when none does.
fn difference(now: &[u8], before: &[u8], width: usize, within: PixelBox) -> Option<(usize, usize, usize, usize)> {
    let mut found: Option<(usize, usize, usize, usize)> = None;
    for (y, row) in (within.y0 as usize..).zip(within.rows(width, 1)) {
        let (a, b) = (&now[row.clone()], &before[row]);
        // Most rows are unchanged: one slice comparison each.
        if a == b {
            continue;
        }
        let first = a.iter().zip(b).position(|(p, q)| p != q).unwrap_or(0);
        let last = a.len() - a.iter().rev().zip(b.iter().rev()).position(|(p, q)| p != q).unwrap_or(0);
        let (x0, x1) = (within.x0 as usize + first, within.x0 as usize + last);
        found = Some(match found {
            None => (x0, y, x1, y + 1),
            Some((fx0, fy0, fx1, _)) => (fx0.min(x0), fy0, fx1.max(x1), y + 1),
        });
    }
    found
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
    fn the_difference_is_the_box_of_the_pixels_that_differ() {
        let (w, h) = (7, 5);
        let before = vec![3u8; w * h];
        let mut now = before.clone();
        let all = PixelBox::full(w as u32, h as u32);
        assert_eq!(difference(&now, &before, w, all), None);
        now[w + 2] = 9;
        now[3 * w + 5] = 1;
        assert_eq!(difference(&now, &before, w, all), Some((2, 1, 6, 4)));
        assert_eq!(difference(&now, &before, w, PixelBox { x0: 0, y0: 2, x1: 7, y1: 5 }), Some((5, 3, 6, 4)));
    }

    /// An animation too long for memory is refused with the flag to change, before anything is
    /// sampled: a tiny `--speed` (many frames), one so small that the frame count overflows an
    /// integer, and a run so long that the trail's samples alone are too many.
    #[test]
    fn an_animation_beyond_the_limits_is_refused() {
        let with = |speed: f64| VideoOptions { speed, ..VideoOptions::default() };
        assert!(with(1.0).check_length(20.0).is_ok());
        assert!(with(1.0).check_length(3600.0).is_ok(), "an hour at 30 fps");
        assert!(with(1.0).check_length(3600.1).is_err());
        for speed in [1e-4, 1e-9, 1e-300, f64::MIN_POSITIVE] {
            let err = with(speed).check_length(1.0).expect_err("too many frames").to_string();
            assert!(err.starts_with(&format!("--speed {speed}: would give ")) && err.contains("frames"), "{err}");
        }
        let err = with(1e3).check_length(2e5).expect_err("too many trail samples").to_string();
        assert!(err.starts_with("t_end: an animation of 200000 s would sample the trail at"), "{err}");
        let mut s = load(&Source::Preset(Preset::get(3).unwrap()), &[]).unwrap();
        s.spec.t_end = 1.0;
        let model = s.params.validate().unwrap();
        assert!(sample(&model, &s, &with(1e-9)).is_err(), "render's own sampling refuses it too");
    }

    /// Decoded, the GIF's frames are the frames drawn afresh, pixel for pixel through the
    /// palette (the frames are written as changed boxes with transparent unchanged pixels).
    #[test]
    fn a_gif_decodes_to_the_frames_drawn_afresh() {
        let mut s = load(&Source::Preset(Preset::get(3).unwrap()), &[]).unwrap();
        s.spec.t_end = 0.5;
        let model = s.params.validate().unwrap();
        let opts = VideoOptions { width: 96, height: 80, ..VideoOptions::default() };
        let dir = std::env::temp_dir().join(format!("rotpend-gif-frames-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let info = render(&model, &s, &dir, &opts, &|_| {}).unwrap();
        let samples = sample(&model, &s, &opts).unwrap();
        let mut frames = Frames::new(&model, &s.name, &samples, &opts);
        let quantizer = frames.palette();
        let mut decoder = gif::DecodeOptions::new();
        decoder.set_color_output(gif::ColorOutput::Indexed);
        let mut d = decoder.read_info(File::open(dir.join("animation.gif")).unwrap()).unwrap();
        let (w, h) = (opts.width as usize, opts.height as usize);
        let mut screen = vec![0u8; w * h];
        let (mut fresh, mut want) = (frames.renderer.new_pixmap(), Vec::new());
        for k in 0..info.frames {
            let f = d.read_next_frame().unwrap().unwrap();
            for y in 0..f.height as usize {
                for x in 0..f.width as usize {
                    let v = f.buffer[y * f.width as usize + x];
                    if Some(v) != f.transparent {
                        screen[(f.top as usize + y) * w + f.left as usize + x] = v;
                    }
                }
            }
            frames.draw(&mut fresh, k);
            quantizer.indices(&fresh, &mut want);
            assert!(screen == want, "frame {k}");
        }
        assert!(d.read_next_frame().unwrap().is_none());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn recorded_frames_become_a_gif_with_one_frame_each() {
        let s = load(&Source::Preset(Preset::get(4).unwrap()), &[]).unwrap();
        let model = s.params.validate().unwrap();
        let mut run = Integration::new(&model, &Start::at_zero(&model, s.initial), 10.0, s.spec.solver).unwrap();
        let frames: Vec<Sample> = (0..12).map(|k| run.sample_at(k as f64 / 30.0).unwrap()).collect();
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
