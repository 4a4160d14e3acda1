//! The desktop viewer in a real window under Xvfb: `rotpend view --preset 3` takes two
//! screenshots of itself; the pendulum region must be drawn and must move between them.

#![cfg(feature = "viewer")]
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

fn xvfb_run() -> bool {
    Command::new("xvfb-run").arg("--help").output().is_ok()
}

#[test]
fn the_window_draws_the_pendulum_and_it_moves() {
    if !xvfb_run() {
        assert!(std::env::var_os("CI").is_none(), "CI must install xvfb");
        eprintln!("skipped: xvfb-run is not installed");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new("timeout")
        .args(["120", "xvfb-run", "-a", "-s", "-screen 0 1280x800x24"])
        .arg(env!("CARGO_BIN_EXE_rotpend"))
        .args(["view", "--preset", "3", "--screenshot"])
        .arg(dir.path())
        .args(["--screenshot-at", "1,2"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "viewer failed: {err}");
    assert!(err.contains("fps"), "{err}");
    let shot = |n: u32| image::open(dir.path().join(format!("shot-{n}.png"))).unwrap().to_rgba8();
    let (a, b) = (shot(1), shot(2));
    assert_eq!(a.dimensions(), (1280, 800));
    // The 3-D view sits between the 300 px controls and the plots.
    let region = |img: &image::RgbaImage| -> Vec<[u8; 4]> {
        let mut px = Vec::new();
        for y in (40..760).step_by(2) {
            for x in (320..780).step_by(2) {
                px.push(img.get_pixel(x, y).0);
            }
        }
        px
    };
    let (ra, rb) = (region(&a), region(&b));
    // Not blank: the bob's red and the rods' blue are there.
    let red = ra.iter().filter(|p| p[0] > 150 && p[1] < 80 && p[2] < 80).count();
    let blue = ra.iter().filter(|p| p[2] > 130 && p[0] < 90).count();
    assert!(red > 20 && blue > 20, "pendulum drawn: {red} red, {blue} blue pixels");
    // And it moved.
    let changed = ra.iter().zip(&rb).filter(|(p, q)| p != q).count();
    assert!(changed > 500, "only {changed} pixels changed between the shots");
}
