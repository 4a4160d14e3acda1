//! The reference table of every scenario key — path, unit, default and meaning — as Markdown:
//! what `rotpend keys --markdown` prints and `docs/scenarios.md` holds (a test fails when the
//! committed page and this table disagree).

use crate::keys::{self, KEYS, Key, KeyKind};

/// The default of each key when a file leaves it out, as text: a number, a word, a formula
/// (`l/2`), or what decides it. A test checks every numeric default against the resolver.
const DEFAULTS: &[(&str, &str)] = &[
    ("name", "the file's name (`report-NN` for a preset)"),
    ("model.g", "9.81"),
    ("model.pole_rate", "0"),
    ("model.hub_offset", "0"),
    ("model.pole.kind", "constant"),
    ("model.pole.rate", "0 (required for expression)"),
    ("model.pole.from", "0"),
    ("model.pole.to", "required"),
    ("model.pole.start", "0"),
    ("model.pole.end", "required"),
    ("model.pole.shape", "linear"),
    ("model.pole.mean", "0"),
    ("model.pole.amplitude", "0"),
    ("model.pole.frequency", "required"),
    ("model.pole.phase", "0"),
    ("model.pole.inertia", "required"),
    ("model.pole.torque.kind", "none"),
    ("model.pole.torque.torque", "required"),
    ("model.pole.torque.gain", "required"),
    ("model.pole.torque.target", "required"),
    ("model.pole.torque.stall_torque", "required"),
    ("model.pole.torque.free_speed", "required"),
    ("model.link1.m", "1"),
    ("model.link1.l", "1"),
    ("model.link1.a", "l/2"),
    ("model.link1.j", "m l²/12"),
    ("model.link1.axial", "0"),
    ("model.link2.m", "1"),
    ("model.link2.l", "1"),
    ("model.link2.a", "l/2"),
    ("model.link2.j", "m l²/12"),
    ("model.link2.axial", "0"),
    ("model.damping.kind", "absolute"),
    ("model.damping.c1", "0"),
    ("model.damping.c2", "0"),
    ("model.damping.c12", "0"),
    ("model.damping.matrix", "required for matrix"),
    ("model.dry_friction.hinge1", "0"),
    ("model.dry_friction.hinge2", "0"),
    ("initial.theta1", "0"),
    ("initial.theta2", "0"),
    ("initial.theta1_dot", "0"),
    ("initial.theta2_dot", "0"),
    ("simulate.t_end", "20"),
    ("simulate.dt_out", "0.01"),
    ("simulate.integrator", "auto"),
    ("simulate.rtol", "1e-10"),
    ("simulate.atol", "1e-10"),
    ("simulate.dt", "0.001"),
    ("simulate.max_steps", "50000000"),
];

/// The default of `path` as the table writes it; `None` for a path that is not a key.
pub fn default_text(path: &str) -> Option<&'static str> {
    DEFAULTS.iter().find(|(p, _)| *p == path).map(|(_, d)| *d)
}

/// What the table's "type" column says of a key.
fn kind_text(key: &Key) -> &'static str {
    match key.kind {
        KeyKind::Number(_) => "number",
        KeyKind::Count(_) => "whole number",
        KeyKind::Text => "text",
        KeyKind::Matrix => "2×2 matrix",
    }
}

/// A table cell: `|` escaped, so that a meaning with alternatives (`a | b`) stays one cell.
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// Every key as a Markdown table, one section per table of the file (`[model]`,
/// `[model.pole]`, …), in the order a scenario file lists them.
pub fn markdown() -> String {
    let mut out = String::new();
    let mut section: Option<&str> = None;
    for key in KEYS {
        let table = key.path.rsplit_once('.').map_or("", |(table, _)| table);
        if section != Some(table) {
            let title = if table.is_empty() { "Top level".to_string() } else { format!("`[{table}]`") };
            out.push_str(&format!(
                "\n### {title}\n\n| key | type | unit | default | meaning |\n|---|---|---|---|---|\n"
            ));
            section = Some(table);
        }
        let unit = keys::unit(key.path).unwrap_or("—");
        let default = default_text(key.path).unwrap_or("—");
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            key.path,
            kind_text(key),
            cell(unit),
            cell(default),
            cell(key.doc)
        ));
    }
    out
}

/// Every key as plain text, one line each: path, meaning (with its unit) and default.
pub fn plain() -> String {
    let width = KEYS.iter().map(|k| k.path.len()).max().unwrap_or(0);
    let mut out = String::new();
    for key in KEYS {
        let default = default_text(key.path).unwrap_or("—");
        out.push_str(&format!("{:<width$}  {} (default: {default})\n", key.path, key.doc));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_has_a_default_and_every_default_a_key() {
        for key in KEYS {
            assert!(default_text(key.path).is_some(), "{} has no default in DEFAULTS", key.path);
        }
        for (path, _) in DEFAULTS {
            assert!(KEYS.iter().any(|k| k.path == *path), "DEFAULTS names {path}, which is not a key");
        }
    }

    #[test]
    fn a_meaning_with_alternatives_stays_one_cell() {
        let table = markdown();
        let row = table.lines().find(|l| l.starts_with("| `model.damping.kind`")).unwrap_or_default();
        assert_eq!(row.matches(" | ").count(), 4, "{row}");
        assert!(row.contains("absolute \\| joint \\| matrix"), "{row}");
    }
}
