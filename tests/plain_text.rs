//! What people read carries no Rust debug text: no `Some(`, `None` or `{:?}` shapes on the
//! report page, in the plots' SVG text or on the terminal.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::Command;

/// Shapes that only Rust's debug formatting produces.
const DEBUG_SHAPES: [&str; 6] = ["Some(", "None", "Ok(", "Err(", "{ ", " }"];

fn rotpend(dir: &Path, args: &[&str]) -> (String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_rotpend")).current_dir(dir).args(args).output().unwrap();
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    (String::from_utf8_lossy(&o.stdout).into_owned(), String::from_utf8_lossy(&o.stderr).into_owned())
}

/// The text a reader sees in an HTML page: everything outside tags, `<style>` and `<script>`.
fn visible_text(html: &str) -> String {
    let mut out = String::new();
    let mut rest = html;
    for block in ["style", "script"] {
        while let (Some(a), Some(b)) = (rest.find(&format!("<{block}")), rest.find(&format!("</{block}>"))) {
            if b < a {
                break;
            }
            out.push_str(&rest[..a]);
            rest = &rest[b + block.len() + 3..];
        }
    }
    out.push_str(rest);
    let mut text = String::new();
    let mut in_tag = false;
    for c in out.chars() {
        match c {
            '<' => in_tag = true,
            '>' => in_tag = false,
            c if !in_tag => text.push(c),
            _ => {}
        }
    }
    text
}

fn assert_plain(what: &str, text: &str) {
    for shape in DEBUG_SHAPES {
        assert!(!text.contains(shape), "{what} contains `{shape}`:\n{text}");
    }
}

#[test]
fn page_plots_and_terminal_carry_no_debug_text() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut terminal = String::new();
    for (preset, extra) in [("2", vec![]), ("4", vec!["--integrator", "rk4", "--dt", "0.001"])] {
        let mut args = vec!["run", "--preset", preset, "--t-end", "3", "--video", "none", "--out"];
        let out = format!("r{preset}");
        args.push(&out);
        args.extend(extra);
        let (o, e) = rotpend(d, &args);
        terminal.push_str(&o);
        terminal.push_str(&e);
    }
    let (o, e) = rotpend(d, &["report", "r2", "r4", "--out", "."]);
    terminal.push_str(&o);
    terminal.push_str(&e);
    assert_plain("the terminal", &terminal);
    let page = std::fs::read_to_string(d.join("index.html")).unwrap();
    let text = visible_text(&page);
    assert!(text.contains("dop853") && text.contains("rk4"), "the page names the integrators: {text}");
    assert_plain("the page", &text);
    for svg in ["r2/states.svg", "r2/energy.svg", "r4/energy.svg"] {
        let svg_text = visible_text(&std::fs::read_to_string(d.join(svg)).unwrap());
        assert_plain(svg, &svg_text);
    }
}
