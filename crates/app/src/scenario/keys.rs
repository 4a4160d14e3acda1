//! The key names a scenario file may use, for unknown-key errors with suggestions and for
//! `--set` overrides.

/// Every table of a scenario file, by dotted path.
pub const TABLES: &[&str] = &["model", "model.link1", "model.link2", "model.damping", "initial", "simulate"];

/// Every value of a scenario file, by dotted path.
pub const VALUES: &[&str] = &[
    "name",
    "model.g",
    "model.pole_rate",
    "model.link1.m",
    "model.link1.l",
    "model.link1.a",
    "model.link1.j",
    "model.link1.axial",
    "model.link2.m",
    "model.link2.l",
    "model.link2.a",
    "model.link2.j",
    "model.link2.axial",
    "model.damping.kind",
    "model.damping.c1",
    "model.damping.c2",
    "model.damping.c12",
    "model.damping.matrix",
    "initial.theta1",
    "initial.theta2",
    "initial.theta1_dot",
    "initial.theta2_dot",
    "simulate.t_end",
    "simulate.dt_out",
    "simulate.integrator",
    "simulate.rtol",
    "simulate.atol",
    "simulate.dt",
    "simulate.max_steps",
];

/// The known key closest to `unknown`, if any is plausibly meant.
pub fn suggest(unknown: &str) -> Option<&'static str> {
    let last = |p: &str| p.rsplit('.').next().unwrap_or(p).to_string();
    let unknown_last = last(unknown);
    TABLES
        .iter()
        .chain(VALUES)
        .map(|&k| {
            let full = strsim::levenshtein(unknown, k);
            // The right name in the wrong table counts as close.
            let by_name = strsim::levenshtein(&unknown_last, &last(k)) + 1;
            (full.min(by_name), k)
        })
        .min()
        .filter(|(d, _)| *d <= 3.max(unknown_last.len() / 3))
        .map(|(_, k)| k)
}

/// Describes an unknown key with the nearest valid one.
pub fn unknown_key_message(path: &str) -> String {
    match suggest(path) {
        Some(k) => format!("{path}: unknown key; did you mean `{k}`?"),
        None => format!("{path}: unknown key (valid keys: {})", VALUES.join(", ")),
    }
}

/// Checks every key of a parsed file (recursively) against the known ones.
pub fn check(table: &toml::Table, prefix: &str) -> Result<(), String> {
    for (key, value) in table {
        let path = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
        if TABLES.contains(&path.as_str()) {
            match value {
                toml::Value::Table(t) => check(t, &path)?,
                _ => return Err(format!("{path}: must be a table ([{path}])")),
            }
        } else if !VALUES.contains(&path.as_str()) {
            return Err(unknown_key_message(&path));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_find_the_nearest_key() {
        assert_eq!(suggest("model.pole_rat"), Some("model.pole_rate"));
        assert_eq!(suggest("model.link1.mm"), Some("model.link1.m"));
        assert_eq!(suggest("model.link2.axail"), Some("model.link2.axial"));
        assert_eq!(suggest("pole_rate"), Some("model.pole_rate"));
        assert_eq!(suggest("simulate.tend"), Some("simulate.t_end"));
        assert_eq!(suggest("initial.theta_1"), Some("initial.theta1"));
        assert_eq!(suggest("completely.unrelated.thing"), None);
    }
}
