//! Every key a scenario file may hold, by its dotted path (the `--set` and `--grid` names): the
//! one list that unknown-key errors, `--set`, sweeps and typed get/set all read.
//!
//! A numeric key carries the place it fills in a [`ScenarioFile`], so setting a number needs no
//! TOML text and no parsing. A test checks that the list and the serde structs name the same keys.

use crate::error::KeyError;
use crate::file::{LinkSection, Num, PoleSection, ScenarioFile, TorqueSection};

/// The place of a numeric key in a scenario file.
type NumberSlot = fn(&mut ScenarioFile) -> &mut Option<Num>;

/// What a key holds.
#[derive(Debug, Clone, Copy)]
pub enum KeyKind {
    /// A number or an expression (`"pi/3"`, `"60 deg"`); reachable by typed get/set and sweeps.
    Number(NumberSlot),
    /// A whole number.
    Count(fn(&mut ScenarioFile) -> &mut Option<u64>),
    /// A word from a fixed set, or free text.
    Text,
    /// A 2×2 matrix of numbers.
    Matrix,
}

/// One key of a scenario file.
#[derive(Debug, Clone, Copy)]
pub struct Key {
    /// Dotted path, e.g. `model.link1.m`.
    pub path: &'static str,
    /// Meaning and unit, for help texts.
    pub doc: &'static str,
    /// What it holds.
    pub kind: KeyKind,
}

impl Key {
    /// Whether typed get/set and sweeps reach it.
    pub fn is_number(&self) -> bool {
        matches!(self.kind, KeyKind::Number(_))
    }

    /// The key's number in `file`, creating its table when absent; `None` for keys that are not
    /// numbers.
    pub fn slot<'a>(&self, file: &'a mut ScenarioFile) -> Option<&'a mut Option<Num>> {
        match self.kind {
            KeyKind::Number(slot) => Some(slot(file)),
            _ => None,
        }
    }
}

fn pole(f: &mut ScenarioFile) -> &mut PoleSection {
    f.model.pole.get_or_insert_with(Default::default)
}

fn torque(f: &mut ScenarioFile) -> &mut TorqueSection {
    pole(f).torque.get_or_insert_with(Default::default)
}

fn link1(f: &mut ScenarioFile) -> &mut LinkSection {
    f.model.link1.get_or_insert_with(Default::default)
}

fn link2(f: &mut ScenarioFile) -> &mut LinkSection {
    f.model.link2.get_or_insert_with(Default::default)
}

const fn number(path: &'static str, doc: &'static str, slot: NumberSlot) -> Key {
    Key { path, doc, kind: KeyKind::Number(slot) }
}

/// Every key, in the order a scenario file lists them.
pub const KEYS: &[Key] = &[
    Key { path: "name", doc: "name of the run and of its output folder", kind: KeyKind::Text },
    number("model.g", "gravity, m/s²", |f| &mut f.model.g),
    number("model.pole_rate", "Ω, the pole's spin, rad/s (shorthand for [model.pole] kind = \"constant\")", |f| {
        &mut f.model.pole_rate
    }),
    number("model.hub_offset", "hinge 1's distance from the pole axis, m, on the side of positive θ", |f| {
        &mut f.model.hub_offset
    }),
    Key { path: "model.pole.kind", doc: "constant | ramp | harmonic | expression | free", kind: KeyKind::Text },
    number(
        "model.pole.rate",
        "constant: Ω, rad/s; free: Ω(0), rad/s; expression: Ω(t) as text in t, e.g. \"pi*min(t/5, 1)\"",
        |f| &mut pole(f).rate,
    ),
    number("model.pole.from", "ramp: Ω before the ramp, rad/s", |f| &mut pole(f).from),
    number("model.pole.to", "ramp: Ω after the ramp, rad/s", |f| &mut pole(f).to),
    number("model.pole.start", "ramp: when it starts, s", |f| &mut pole(f).start),
    number("model.pole.end", "ramp: when it ends, s (after start)", |f| &mut pole(f).end),
    Key { path: "model.pole.shape", doc: "ramp: linear | smooth", kind: KeyKind::Text },
    number("model.pole.mean", "harmonic: mean Ω, rad/s", |f| &mut pole(f).mean),
    number("model.pole.amplitude", "harmonic: amplitude of Ω, rad/s", |f| &mut pole(f).amplitude),
    number("model.pole.frequency", "harmonic: frequency, Hz", |f| &mut pole(f).frequency),
    number("model.pole.phase", "harmonic: phase, rad", |f| &mut pole(f).phase),
    number("model.pole.inertia", "free: inertia of the pole and hub about the axis, kg·m² (> 0)", |f| {
        &mut pole(f).inertia
    }),
    Key {
        path: "model.pole.torque.kind",
        doc: "free pole's motor: none | constant | speed_control | dc_motor",
        kind: KeyKind::Text,
    },
    number("model.pole.torque.torque", "constant: torque, N·m", |f| &mut torque(f).torque),
    number("model.pole.torque.gain", "speed_control: gain, N·m·s", |f| &mut torque(f).gain),
    number("model.pole.torque.target", "speed_control: target Ω, rad/s", |f| &mut torque(f).target),
    number("model.pole.torque.stall_torque", "dc_motor: torque at Ω = 0, N·m", |f| &mut torque(f).stall_torque),
    number("model.pole.torque.free_speed", "dc_motor: Ω where the torque vanishes, rad/s", |f| {
        &mut torque(f).free_speed
    }),
    number("model.link1.m", "link 1 mass, kg", |f| &mut link1(f).m),
    number("model.link1.l", "link 1 length, m", |f| &mut link1(f).l),
    number("model.link1.a", "link 1 hinge to centre of mass, m (default l/2)", |f| &mut link1(f).a),
    number("model.link1.j", "link 1 transverse inertia about its centre, kg·m² (default m l²/12)", |f| {
        &mut link1(f).j
    }),
    number("model.link1.axial", "link 1 inertia about its own axis, kg·m²", |f| &mut link1(f).axial),
    number("model.link2.m", "link 2 mass, kg", |f| &mut link2(f).m),
    number("model.link2.l", "link 2 length, m", |f| &mut link2(f).l),
    number("model.link2.a", "link 2 hinge to centre of mass, m (default l/2)", |f| &mut link2(f).a),
    number("model.link2.j", "link 2 transverse inertia about its centre, kg·m² (default m l²/12)", |f| {
        &mut link2(f).j
    }),
    number("model.link2.axial", "link 2 inertia about its own axis, kg·m²", |f| &mut link2(f).axial),
    Key { path: "model.damping.kind", doc: "absolute | joint | matrix", kind: KeyKind::Text },
    number("model.damping.c1", "damping coefficient 1, N·m·s/rad", |f| &mut damping(f).c1),
    number("model.damping.c2", "damping coefficient 2, N·m·s/rad", |f| &mut damping(f).c2),
    number("model.damping.c12", "coupling damping coefficient, N·m·s/rad", |f| &mut damping(f).c12),
    Key {
        path: "model.damping.matrix",
        doc: "damping matrix [[d11, d12], [d21, d22]], N·m·s/rad",
        kind: KeyKind::Matrix,
    },
    number("model.dry_friction.hinge1", "Coulomb friction torque in the pole–link 1 hinge, N·m (≥ 0)", |f| {
        &mut dry(f).hinge1
    }),
    number("model.dry_friction.hinge2", "Coulomb friction torque in the link 1–link 2 hinge, N·m (≥ 0)", |f| {
        &mut dry(f).hinge2
    }),
    number("initial.theta1", "θ1(0), rad from straight down", |f| &mut f.initial.theta1),
    number("initial.theta2", "θ2(0), rad", |f| &mut f.initial.theta2),
    number("initial.theta1_dot", "θ̇1(0), rad/s", |f| &mut f.initial.theta1_dot),
    number("initial.theta2_dot", "θ̇2(0), rad/s", |f| &mut f.initial.theta2_dot),
    number("simulate.t_end", "length of the run, s", |f| &mut f.simulate.t_end),
    number("simulate.dt_out", "sampling interval, s", |f| &mut f.simulate.dt_out),
    Key { path: "simulate.integrator", doc: "rk4 | dopri5 | dop853 | vern7 | vern9 | auto", kind: KeyKind::Text },
    number("simulate.rtol", "relative tolerance", |f| &mut f.simulate.rtol),
    number("simulate.atol", "absolute tolerance", |f| &mut f.simulate.atol),
    number("simulate.dt", "RK4 step, s", |f| &mut f.simulate.dt),
    Key {
        path: "simulate.max_steps",
        doc: "step budget, accepted plus rejected",
        kind: KeyKind::Count(|f| &mut f.simulate.max_steps),
    },
];

fn dry(f: &mut ScenarioFile) -> &mut crate::file::DryFrictionSection {
    f.model.dry_friction.get_or_insert_with(Default::default)
}

fn damping(f: &mut ScenarioFile) -> &mut crate::file::DampingSection {
    f.model.damping.get_or_insert_with(Default::default)
}

/// `model.pole_rate` is shorthand for `[model.pole] kind = "constant"`: setting a key of one
/// (by `--set` or a sweep) drops the other, so that the later, more specific setting wins.
pub fn displace_shorthand(file: &mut ScenarioFile, path: &str) {
    if path.starts_with("model.pole.") {
        file.model.pole_rate = None;
    } else if path == "model.pole_rate" {
        file.model.pole = None;
    }
}

/// Setting `model.pole.kind`, `model.pole.torque.kind` or `model.damping.kind` by `--set` to
/// `kind` drops the keys of that table the new kind does not use, so that a file's ramp can
/// become a free pole, or its damping another form, from the command line.
pub fn prune_for_kind(table: &mut toml::Table, path: &str, kind: &str) {
    use crate::file::{DampingKind, PoleKind, TorqueKind};
    let (section, used): (&[&str], &[&str]) = match path {
        "model.damping.kind" => match DampingKind::ALL.iter().find(|k| k.name() == kind) {
            Some(k) => (&["model", "damping"], k.keys()),
            None => return,
        },
        "model.pole.kind" => match PoleKind::ALL.iter().find(|k| k.name() == kind) {
            Some(k) => (&["model", "pole"], k.keys()),
            None => return,
        },
        "model.pole.torque.kind" => match TorqueKind::ALL.iter().find(|k| k.name() == kind) {
            Some(k) => (&["model", "pole", "torque"], k.keys()),
            None => return,
        },
        _ => return,
    };
    let mut node = table;
    for part in section {
        match node.get_mut(*part) {
            Some(toml::Value::Table(t)) => node = t,
            _ => return,
        }
    }
    node.retain(|key, _| key == "kind" || used.contains(&key));
}

/// The same for a TOML table, before it is read into a file.
pub fn displace_shorthand_in(table: &mut toml::Table, path: &str) {
    let Some(toml::Value::Table(model)) = table.get_mut("model") else { return };
    if path.starts_with("model.pole.") {
        model.remove("pole_rate");
    } else if path == "model.pole_rate" {
        model.remove("pole");
    }
}

/// The key at `path`, or an unknown-key error with the nearest valid one.
pub fn find(path: &str) -> Result<&'static Key, KeyError> {
    KEYS.iter().find(|k| k.path == path).ok_or_else(|| unknown_key(path))
}

/// The numeric key at `path`, or an error that says why it is not one.
pub fn find_number(path: &str) -> Result<&'static Key, KeyError> {
    let key = find(path)?;
    if key.is_number() { Ok(key) } else { Err(KeyError::new(path, "is not a number")) }
}

/// The unit of each number key, in SI ("" for the tolerances, which are dimensionless or in
/// the units of each component): what plots write beside a key (`initial.theta1 (rad)`).
/// A test checks that it covers every number key and agrees with the key's `doc`.
const UNITS: &[(&str, &str)] = &[
    ("model.g", "m/s²"),
    ("model.pole_rate", "rad/s"),
    ("model.hub_offset", "m"),
    ("model.pole.rate", "rad/s"),
    ("model.pole.from", "rad/s"),
    ("model.pole.to", "rad/s"),
    ("model.pole.start", "s"),
    ("model.pole.end", "s"),
    ("model.pole.mean", "rad/s"),
    ("model.pole.amplitude", "rad/s"),
    ("model.pole.frequency", "Hz"),
    ("model.pole.phase", "rad"),
    ("model.pole.inertia", "kg·m²"),
    ("model.pole.torque.torque", "N·m"),
    ("model.pole.torque.gain", "N·m·s"),
    ("model.pole.torque.target", "rad/s"),
    ("model.pole.torque.stall_torque", "N·m"),
    ("model.pole.torque.free_speed", "rad/s"),
    ("model.link1.m", "kg"),
    ("model.link1.l", "m"),
    ("model.link1.a", "m"),
    ("model.link1.j", "kg·m²"),
    ("model.link1.axial", "kg·m²"),
    ("model.link2.m", "kg"),
    ("model.link2.l", "m"),
    ("model.link2.a", "m"),
    ("model.link2.j", "kg·m²"),
    ("model.link2.axial", "kg·m²"),
    ("model.damping.c1", "N·m·s/rad"),
    ("model.damping.c2", "N·m·s/rad"),
    ("model.damping.c12", "N·m·s/rad"),
    ("model.dry_friction.hinge1", "N·m"),
    ("model.dry_friction.hinge2", "N·m"),
    ("initial.theta1", "rad"),
    ("initial.theta2", "rad"),
    ("initial.theta1_dot", "rad/s"),
    ("initial.theta2_dot", "rad/s"),
    ("simulate.t_end", "s"),
    ("simulate.dt_out", "s"),
    ("simulate.rtol", ""),
    ("simulate.atol", ""),
    ("simulate.dt", "s"),
];

/// The SI unit of the number key at `path` (as plots label it); `None` for other paths and for the
/// dimensionless tolerances.
pub fn unit(path: &str) -> Option<&'static str> {
    UNITS.iter().find(|(p, _)| *p == path).map(|(_, u)| *u).filter(|u| !u.is_empty())
}

/// Whether `path` names a table (`model`, `model.link1`, …): a proper prefix of some key.
pub fn is_table(path: &str) -> bool {
    KEYS.iter().any(|k| k.path.len() > path.len() && k.path.starts_with(path) && k.path[path.len()..].starts_with('.'))
}

/// The tables, by dotted path, in the order of [`KEYS`].
pub fn tables() -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for k in KEYS {
        let mut end = 0;
        while let Some(dot) = k.path[end..].find('.') {
            end += dot;
            let table = &k.path[..end];
            if !out.contains(&table) {
                out.push(table);
            }
            end += 1;
        }
    }
    out
}

/// The known key closest to `unknown`, if any is plausibly meant.
pub fn suggest(unknown: &str) -> Option<&'static str> {
    let last = |p: &str| p.rsplit('.').next().unwrap_or(p).to_string();
    let unknown_last = last(unknown);
    tables()
        .into_iter()
        .chain(KEYS.iter().map(|k| k.path))
        .map(|k| {
            let full = strsim::levenshtein(unknown, k);
            // The right name in the wrong table counts as close.
            let by_name = strsim::levenshtein(&unknown_last, &last(k)) + 1;
            (full.min(by_name), k)
        })
        .min()
        .filter(|(d, _)| *d <= 3.max(unknown_last.len() / 3))
        .map(|(_, k)| k)
}

/// An unknown key, described with the nearest valid one.
pub fn unknown_key(path: &str) -> KeyError {
    if is_table(path) {
        // A table, not a value: name a few of its keys.
        let prefix = format!("{path}.");
        let inside: Vec<&str> = KEYS.iter().filter_map(|k| k.path.strip_prefix(&prefix)).take(4).collect();
        return KeyError::new(
            path,
            format!("is a table, not a value: set one of its keys ({path}.{}, …)", inside.join(&format!(", {path}."))),
        );
    }
    let path = &crate::expr::quote(path);
    match suggest(path) {
        Some(k) => KeyError::new(path, format!("unknown key; did you mean `{k}`?")),
        None => {
            // The keys are too many for one line; their tables and the place to look are not.
            let sections: Vec<&str> = tables();
            KeyError::new(
                path,
                format!("unknown key (keys live in: name, {}; `rotpend keys` lists them all)", sections.join(", ")),
            )
        }
    }
}

/// Checks every key of a parsed file (recursively) against the known ones.
pub fn check(table: &toml::Table, prefix: &str) -> Result<(), KeyError> {
    for (key, value) in table {
        let path = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
        if is_table(&path) {
            match value {
                toml::Value::Table(t) => check(t, &path)?,
                _ => return Err(KeyError::new(&path, format!("must be a table ([{path}])"))),
            }
        } else if !KEYS.iter().any(|k| k.path == path) {
            return Err(unknown_key(&path));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_number_key_has_the_unit_its_doc_gives() {
        for key in KEYS.iter().filter(|k| k.is_number()) {
            let Some((_, unit)) = UNITS.iter().find(|(p, _)| *p == key.path) else {
                panic!("{}: no entry in UNITS", key.path);
            };
            if !unit.is_empty() {
                // The doc gives the unit as ", UNIT" followed by the end, a space, a comma or a semicolon.
                let at = key.doc.find(&format!(", {unit}")).map(|i| i + 2 + unit.len());
                let ends = at.is_some_and(|i| key.doc[i..].chars().next().is_none_or(|c| matches!(c, ' ' | ',' | ';')));
                assert!(ends, "{}: the doc {:?} does not give the unit {unit}", key.path, key.doc);
            }
        }
        for (path, _) in UNITS {
            assert!(find_number(path).is_ok(), "UNITS names {path}, which is not a number key");
        }
        assert_eq!(unit("initial.theta1"), Some("rad"));
        assert_eq!(unit("simulate.rtol"), None);
        assert_eq!(unit("name"), None);
    }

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

    #[test]
    fn tables_are_the_prefixes_of_the_keys() {
        assert_eq!(
            tables(),
            [
                "model",
                "model.pole",
                "model.pole.torque",
                "model.link1",
                "model.link2",
                "model.damping",
                "model.dry_friction",
                "initial",
                "simulate"
            ]
        );
        assert!(is_table("model.link1") && !is_table("model.link1.m") && !is_table("mod"));
    }

    #[test]
    fn each_numeric_slot_is_its_own_field() {
        // Write a distinct number through every slot; each must read back its own.
        let mut file = ScenarioFile::default();
        let numbers: Vec<&Key> = KEYS.iter().filter(|k| k.is_number()).collect();
        for (i, k) in numbers.iter().enumerate() {
            *k.slot(&mut file).unwrap_or_else(|| panic!("{}", k.path)) = Some(Num(i as f64));
        }
        for (i, k) in numbers.iter().enumerate() {
            assert_eq!(*k.slot(&mut file).unwrap_or_else(|| panic!("{}", k.path)), Some(Num(i as f64)), "{}", k.path);
        }
    }
}
