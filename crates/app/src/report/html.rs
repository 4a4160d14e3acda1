//! The page itself: plain HTML and CSS, no external assets, every path relative.

use std::fmt::Write;
use std::path::Path;

use rotpend_core::model::Damping;

use super::RunRecord;
use super::claims::{self, Verdict};
use crate::output::drive_text::drive_text;

/// Escapes text for HTML content and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// An id safe for `href="#…"`.
fn anchor(name: &str) -> String {
    let s: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '-' }).collect();
    format!("run-{s}")
}

const STYLE: &str = r#"
body { font-family: "DejaVu Sans", Verdana, sans-serif; margin: 0 auto; max-width: 1280px; padding: 1.5em; color: #1e1e24; background: #fbfbfd; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccd; padding-bottom: 0.2em; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.92em; }
th, td { border: 1px solid #d5d5de; padding: 0.3em 0.6em; text-align: left; vertical-align: top; }
th { background: #eef0f6; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
.verdict { font-weight: bold; padding: 0.1em 0.5em; border-radius: 0.3em; }
.holds { background: #d8f0d8; } .fails { background: #f6d6d6; } .partly { background: #f6ecc8; } .unchecked { background: #e4e4ea; }
.claim { border-left: 4px solid #ccd; padding: 0.2em 1em; margin: 1em 0; background: #fff; }
.claim blockquote { font-style: italic; margin: 0.3em 0; }
.figures { display: flex; flex-wrap: wrap; gap: 1em; align-items: flex-start; }
.figures img, .figures video { max-width: 100%; border: 1px solid #d5d5de; background: #fff; }
.figures .anim { width: 420px; } .figures .plot { width: 560px; }
code { background: #eef0f6; padding: 0 0.25em; }
.small { color: #555; font-size: 0.88em; }
"#;

/// Self-check for automated tests and for readers: counts images that loaded.
const SCRIPT: &str = r#"
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var bad = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); });
  document.body.setAttribute('data-images-loaded', (imgs.length - bad.length) + '/' + imgs.length);
  document.body.setAttribute('data-images-failed', bad.map(function (i) { return i.getAttribute('src'); }).join(' '));
});
"#;

fn damping_text(d: &Damping) -> String {
    match *d {
        Damping::Absolute { c1, c2, c12 } if c1 == 0.0 && c2 == 0.0 && c12 == 0.0 => "none".into(),
        Damping::Absolute { c1, c2, c12 } => format!("absolute: c1 = {c1}, c2 = {c2}, c12 = {c12} N·m·s/rad"),
        Damping::Joint { c1, c2 } => format!("joint: c1 = {c1}, c2 = {c2} N·m·s/rad"),
        Damping::Matrix(m) => format!("matrix D = [[{}, {}], [{}, {}]] N·m·s/rad", m[0][0], m[0][1], m[1][0], m[1][1]),
    }
}

fn ending(r: &RunRecord) -> String {
    let f = &r.summary.r#final;
    if let Some(d) = &r.summary.dry_friction
        && let (Some(t), Some([a, b])) = (d.at_rest_from, d.stuck_at)
    {
        // Dry friction holds it where it stopped: not an equilibrium of U.
        return format!("stuck at rest by dry friction from t = {t:.4} s at ({a:.4}, {b:.4}) rad");
    }
    match &r.summary.final_equilibrium {
        Some(eq) if eq.at_rest() => {
            format!("at rest on the {} equilibrium ({:.4}, {:.4}) rad", eq.kind.name(), eq.theta1, eq.theta2)
        }
        Some(eq) => format!(
            "settling onto the {} equilibrium ({:.4}, {:.4}) rad ({:.0e} rad away, {:.0e} rad/s)",
            eq.kind.name(),
            eq.theta1,
            eq.theta2,
            eq.distance,
            eq.max_rate
        ),
        None => format!(
            "moving: θ = ({:.3}, {:.3}) rad, θ̇ = ({:.3}, {:.3}) rad/s",
            f.theta1, f.theta2, f.theta1_dot, f.theta2_dot
        ),
    }
}

/// The whole page.
pub fn page(runs: &[RunRecord], page_dir: &Path) -> String {
    let mut h = String::new();
    let version = env!("CARGO_PKG_VERSION");
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>rotpend report</title>\n<style>{STYLE}</style>\n<script>{SCRIPT}</script>\n</head>\n<body>\n"
    );
    let _ = write!(
        h,
        "<h1>Double pendulum on a spinning pole</h1>\n<p class=\"small\">{} run(s), made by rotpend {version}. The model is the corrected one (see <a href=\"#errata\">errata</a>); every number below comes from the runs' own <code>summary.json</code>.</p>\n",
        runs.len()
    );
    overview(&mut h, runs);
    claims_section(&mut h, runs);
    errata(&mut h);
    for r in runs {
        run_section(&mut h, r, page_dir);
    }
    h.push_str("</body>\n</html>\n");
    h
}

fn overview(h: &mut String, runs: &[RunRecord]) {
    h.push_str("<h2 id=\"overview\">Overview</h2>\n<table>\n<tr><th>run</th><th>pole</th><th>start θ₁, θ₂ (rad)</th><th>damping</th><th>how it ends (t_end)</th><th>max |h − h(0)| (J)</th><th>energy-balance residual (J)</th></tr>\n");
    for r in runs {
        let s = &r.scenario;
        let _ = writeln!(
            h,
            "<tr><td><a href=\"#{}\">{}</a></td><td>{}</td><td class=\"num\">{:.4}, {:.4}</td><td>{}</td><td>{} ({} s)</td><td class=\"num\">{}</td><td class=\"num\">{:.2e}</td></tr>",
            anchor(&s.name),
            escape(&s.name),
            escape(&drive_text(&s.params)),
            s.initial.theta1,
            s.initial.theta2,
            escape(&damping_text(&s.params.damping)),
            escape(&ending(r)),
            s.spec.t_end,
            r.summary.max_jacobi_drift.map_or("— (Ω varies)".to_string(), |d| format!("{d:.2e}")),
            r.summary.energy_balance_residual
        );
    }
    h.push_str("</table>\n<p class=\"small\">With friction h falls by design, so max |h − h(0)| is the energy dissipated; without friction it measures the integrator's error. The energy balance E(t) − E(0) = W_motor − W_diss closes in every run.</p>\n");
}

fn claims_section(h: &mut String, runs: &[RunRecord]) {
    h.push_str("<h2 id=\"claims\">The report's claims (§7.2), checked</h2>\n");
    for c in claims::check(runs) {
        let class = match c.verdict {
            Verdict::Holds => "holds",
            Verdict::Fails => "fails",
            Verdict::Partly => "partly",
            Verdict::NotChecked => "unchecked",
        };
        let _ = write!(
            h,
            "<div class=\"claim\"><blockquote>{}</blockquote><p><span class=\"verdict {class}\">{}</span></p><ul>",
            escape(c.quote),
            c.verdict.label()
        );
        for e in &c.evidence {
            let _ = write!(h, "<li>{}</li>", escape(e));
        }
        let _ = writeln!(h, "</ul><p>{}</p></div>", escape(&c.comment));
    }
}

fn errata(h: &mut String) {
    h.push_str(r#"<h2 id="errata">Errata in the report's equations</h2>
<ol>
<li>Its kinetic energy (§5.3) drops the factor ½ of the rods' rotational energy, so equations 6.1.5–6.1.8 and 6.2.5–6.2.8 have 17 and 5 where 16 and 4 are right: they are the correct equations for rods with twice the true inertia (J = ml²/6 instead of ml²/12).</li>
<li>6.1.6 and 6.2.6 print +6 θ̇₁² sin(θ₁ − θ₂); the sign is minus (its own 6.1.7/6.1.8 use minus).</li>
<li>6.2.6 has 6(g/l) sin θ₁ where sin θ₂ is right.</li>
<li>The Rayleigh forces are Q = −∂F/∂θ̇, so the cross term gives −(c12/2) θ̇₂, not −c12 θ̇₂.</li>
<li>§7.2: total energy is not constant when Ω ≠ 0 (only the Jacobi integral is), and the states (mπ, nπ) with m, n even are not stable above the critical spin Ω ≈ 2.68 rad/s.</li>
</ol>
"#);
}

fn run_section(h: &mut String, r: &RunRecord, page_dir: &Path) {
    let s = &r.scenario;
    let sum = &r.summary;
    let p = &s.params;
    let _ = write!(h, "<h2 id=\"{}\">{}</h2>\n<div class=\"figures\">\n", anchor(&s.name), escape(&s.name));
    if let Some(anim) = &sum.animation {
        for f in &anim.files {
            let src = escape(&r.asset(page_dir, f));
            if f.ends_with(".gif") {
                let _ = writeln!(h, "<img class=\"anim\" src=\"{src}\" alt=\"3-D animation of {}\">", escape(&s.name));
            } else if f.ends_with(".mp4") && !anim.files.iter().any(|g| g.ends_with(".gif")) {
                let _ = writeln!(h, "<video class=\"anim\" src=\"{src}\" controls loop muted></video>");
            }
        }
    }
    for (file, alt) in [("states.png", "state plot"), ("energy.png", "energy plot")] {
        let _ = writeln!(
            h,
            "<img class=\"plot\" src=\"{}\" alt=\"{alt} of {}\">",
            escape(&r.asset(page_dir, file)),
            escape(&s.name)
        );
    }
    h.push_str("</div>\n<table>\n");
    let rows = [
        ("pole", drive_text(p)),
        (
            "link 1",
            format!(
                "m = {} kg, l = {} m, a = {} m, J = {} kg·m², A = {} kg·m²",
                p.link1.m, p.link1.l, p.link1.a, p.link1.j, p.link1.axial
            ),
        ),
        (
            "link 2",
            format!(
                "m = {} kg, l = {} m, a = {} m, J = {} kg·m², A = {} kg·m²",
                p.link2.m, p.link2.l, p.link2.a, p.link2.j, p.link2.axial
            ),
        ),
        ("g", format!("{} m/s²", p.g)),
        ("damping", damping_text(&p.damping)),
        (
            "dry friction",
            match &sum.dry_friction {
                Some(d) => format!(
                    "μ = ({}, {}) N·m in hinges 1, 2; {} stick–slip switches",
                    p.dry_friction.hinge1, p.dry_friction.hinge2, d.switches
                ),
                None => "none".to_string(),
            },
        ),
        (
            "start",
            format!(
                "θ = ({}, {}) rad, θ̇ = ({}, {}) rad/s",
                s.initial.theta1, s.initial.theta2, s.initial.theta1_dot, s.initial.theta2_dot
            ),
        ),
        (
            "integrator",
            format!(
                "{} ({}), {} steps, {} rejected, {} evaluations",
                sum.integrator.method,
                sum.integrator.settings(),
                sum.statistics.steps,
                sum.statistics.rejected_steps,
                sum.statistics.rhs_evaluations
            ),
        ),
        ("ends", ending(r)),
        ("E range", format!("[{:.6}, {:.6}] J", sum.energy_range[0], sum.energy_range[1])),
        ("Ω", format!("{:.4} → {:.4} rad/s", sum.initial.pole_rate, sum.r#final.pole_rate)),
        ("L_z", format!("{:.6} → {:.6} kg·m²/s", sum.initial.angular_momentum, sum.r#final.angular_momentum)),
        ("motor work", format!("{:.6} J", sum.r#final.motor_work)),
        (
            "h range",
            sum.jacobi_range.map_or("— (h is defined for a constant Ω only)".to_string(), |[lo, hi]| {
                format!("[{lo:.6}, {hi:.6}] J")
            }),
        ),
        ("max |h − h(0)|", sum.max_jacobi_drift.map_or("—".to_string(), |d| format!("{d:.3e} J"))),
        ("energy-balance residual", format!("{:.3e} J", sum.energy_balance_residual)),
    ];
    for (k, v) in rows {
        let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", escape(k), escape(&v));
    }
    if let Some(eq) = &sum.equilibrium_start {
        let _ = writeln!(h, "<tr><th>note</th><td>{}</td></tr>", escape(&eq.note));
    }
    h.push_str("</table>\n<p class=\"small\">Data: ");
    let links: Vec<String> = ["trajectory.csv", "summary.json", "scenario.toml", "states.svg", "energy.svg"]
        .iter()
        .map(|f| format!("<a href=\"{}\">{f}</a>", escape(&r.asset(page_dir, f))))
        .collect();
    h.push_str(&links.join(" · "));
    h.push_str("</p>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_covers_markup_and_quotes() {
        assert_eq!(escape("<b>\"x\" & 'y'</b>"), "&lt;b&gt;&quot;x&quot; &amp; &#39;y&#39;&lt;/b&gt;");
        assert_eq!(anchor("a b<c>"), "run-a-b-c-");
    }
}
