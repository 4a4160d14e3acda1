//! Animations and the report page, as a user makes them.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::{Command, Output};

fn rotpend(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotpend")).current_dir(dir).args(args).output().expect("the binary runs")
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Frame count and total delay (cs) of a GIF, and its size.
fn gif_timing(path: &Path) -> (usize, u64, (u16, u16)) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::Indexed);
    let mut d = opts.read_info(std::fs::File::open(path).unwrap()).unwrap();
    let size = (d.width(), d.height());
    let (mut n, mut cs) = (0, 0u64);
    while let Some(f) = d.read_next_frame().unwrap() {
        n += 1;
        cs += f.delay as u64;
    }
    (n, cs, size)
}

#[test]
fn gif_frames_and_timing_follow_t_end_fps_and_speed() {
    let dir = tempfile::tempdir().unwrap();
    for (t_end, fps, speed) in [("1", "20", "0.5"), ("2", "30", "1"), ("3", "25", "3")] {
        let o = rotpend(
            dir.path(),
            &[
                "run", "--preset", "3", "--t-end", t_end, "--fps", fps, "--speed", speed, "--size", "96x80", "--out",
                "g",
            ],
        );
        ok(&o);
        let (t, f, s): (f64, f64, f64) = (t_end.parse().unwrap(), fps.parse().unwrap(), speed.parse().unwrap());
        let frames = (t * f / s + 1e-9).floor() as usize + 1;
        let (n, cs, size) = gif_timing(&dir.path().join("g/animation.gif"));
        assert_eq!(size, (96, 80));
        assert_eq!(n, frames, "t_end {t_end}, fps {fps}, speed {speed}");
        assert_eq!(cs, (100.0 * frames as f64 / f).round() as u64, "playback lasts frames / fps");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.path().join("g/summary.json")).unwrap()).unwrap();
        assert_eq!(summary["animation"]["frames"], serde_json::json!(frames));
    }
}

#[test]
fn video_none_writes_no_animation_and_pole_view_runs() {
    let dir = tempfile::tempdir().unwrap();
    ok(&rotpend(dir.path(), &["run", "--preset", "4", "--t-end", "0.5", "--video", "none", "--out", "n"]));
    assert!(!dir.path().join("n/animation.gif").exists());
    ok(&rotpend(
        dir.path(),
        &[
            "run", "--preset", "4", "--t-end", "0.5", "--view", "pole", "--camera", "10,5", "--size", "64x64", "--out",
            "p",
        ],
    ));
    assert!(dir.path().join("p/animation.gif").is_file());
}

fn ffmpeg_present() -> bool {
    Command::new("ffmpeg").arg("-version").output().is_ok_and(|o| o.status.success())
}

#[test]
fn mp4_through_ffmpeg() {
    if !ffmpeg_present() {
        assert!(std::env::var_os("CI").is_none(), "CI must install ffmpeg");
        eprintln!("skipped: ffmpeg is not installed");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    ok(&rotpend(
        dir.path(),
        &["run", "--preset", "7", "--t-end", "1", "--video", "both", "--size", "64x48", "--out", "m"],
    ));
    let mp4 = dir.path().join("m/animation.mp4");
    assert!(mp4.is_file() && std::fs::metadata(&mp4).unwrap().len() > 1000);
    assert!(dir.path().join("m/animation.gif").is_file());
    let probe = Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-count_frames",
            "-select_streams",
            "v:0",
            "-show_entries",
            "stream=nb_read_frames,width,height",
            "-of",
            "csv=p=0",
        ])
        .arg(&mp4)
        .output()
        .unwrap();
    assert_eq!(String::from_utf8_lossy(&probe.stdout).trim(), "64,48,31");
}

#[test]
fn mp4_without_ffmpeg_says_how_to_install_it() {
    let dir = tempfile::tempdir().unwrap();
    let empty = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_rotpend"))
        .current_dir(dir.path())
        .env("PATH", empty.path())
        .args(["run", "--preset", "1", "--t-end", "0.5", "--video", "mp4"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2));
    assert!(err.contains("ffmpeg") && err.contains("apt-get install ffmpeg") && err.lines().count() == 1, "{err}");
    assert!(!dir.path().join("out").exists(), "nothing written");
}

#[test]
fn bad_video_flags_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    for (args, field) in [
        (vec!["--size", "0x0"], "--size"),
        (vec!["--size", "640"], "--size"),
        (vec!["--fps", "0"], "--fps"),
        (vec!["--fps", "-3"], "--fps"),
        (vec!["--speed", "0"], "--speed"),
        (vec!["--view", "sideways"], "--view"),
        (vec!["--video", "avi"], "--video"),
        (vec!["--camera", "10"], "--camera"),
        (vec!["--camera", "10,95"], "--camera"),
        (vec!["--trail", "-1"], "--trail"),
        (vec!["--video", "mp4", "--size", "65x64"], "--size"),
    ] {
        let mut all = vec!["run", "--preset", "3", "--t-end", "0.2"];
        all.extend(&args);
        let o = rotpend(dir.path(), &all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.lines().count() == 1 && err.starts_with("error: ") && err.contains(field), "{args:?}: {err}");
    }
    assert!(!dir.path().join("out").exists());
}

/// Every `src="…"` and `href="…"` of a page that is not an anchor.
fn references(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for attr in ["src=\"", "href=\""] {
        for part in html.split(attr).skip(1) {
            let value = part.split('"').next().unwrap();
            if !value.starts_with('#') {
                out.push(
                    value
                        .replace("&amp;", "&")
                        .replace("&lt;", "<")
                        .replace("&gt;", ">")
                        .replace("&quot;", "\"")
                        .replace("&#39;", "'"),
                );
            }
        }
    }
    out
}

#[test]
fn report_page_lists_every_run_and_every_file_exists() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("odd.toml"),
        "name = \"odd<b>&'x'\"\n[model]\npole_rate = \"pi\"\n[initial]\ntheta1 = 1.0\n",
    )
    .unwrap();
    ok(&rotpend(dir.path(), &["run", "odd.toml", "--t-end", "0.5", "--size", "64x64", "--out", "runs/odd"]));
    ok(&rotpend(dir.path(), &["run", "--preset", "4", "--t-end", "0.5", "--size", "64x64", "--out", "runs/four"]));
    ok(&rotpend(dir.path(), &["report", "runs/odd", "runs/four", "--out", "page"]));
    let html = std::fs::read_to_string(dir.path().join("page/index.html")).unwrap();
    assert!(html.contains("odd&lt;b&gt;&amp;&#39;x&#39;") && !html.contains("odd<b>"), "names are escaped");
    assert!(html.contains("report-04"));
    let refs = references(&html);
    assert!(refs.len() >= 2 * 8, "{refs:?}");
    for r in &refs {
        assert!(!r.starts_with('/') && !r.contains("://"), "relative: {r}");
        assert!(dir.path().join("page").join(r).is_file(), "missing {r}");
    }
    // Not a run folder: a one-line error, no page.
    let o = rotpend(dir.path(), &["report", "page", "--out", "page2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no summary.json"));
    assert!(!dir.path().join("page2/index.html").exists());
}

fn chromium() -> Option<&'static str> {
    ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|c| Command::new(c).arg("--version").output().is_ok_and(|o| o.status.success()))
}

#[test]
fn report_page_loads_every_image_in_a_browser() {
    let Some(browser) = chromium() else {
        assert!(std::env::var_os("CI").is_none(), "CI must install chromium");
        eprintln!("skipped: chromium is not installed");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    ok(&rotpend(dir.path(), &["run", "--all", "--t-end", "0.5", "--size", "64x64", "--out", "all"]));
    let page = dir.path().join("all/index.html");
    let profile = tempfile::tempdir().unwrap();
    let o = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--virtual-time-budget=10000",
            "--dump-dom",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg(format!("file://{}", page.display()))
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&o.stdout);
    let loaded =
        dom.split("data-images-loaded=\"").nth(1).and_then(|s| s.split('"').next()).expect("the page's self-check ran");
    assert_eq!(
        loaded,
        "30/30",
        "failed: {}",
        dom.split("data-images-failed=\"").nth(1).and_then(|s| s.split('"').next()).unwrap_or("")
    );
    for n in 1..=10 {
        assert!(dom.contains(&format!("report-{n:02}")));
    }
}
