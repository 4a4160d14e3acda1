//! Scenarios as a user meets them: presets, files, `--set`, typed keys.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use rotpend_core::model::{Damping, Link};
use rotpend_scenario::file::ScenarioFile;
use rotpend_scenario::keys::{self, KEYS, KeyKind};
use rotpend_scenario::{PRESETS, Preset, Scenario, Source, load};

fn preset(n: u8) -> Scenario {
    load(&Source::Preset(Preset::get(n).unwrap()), &[]).unwrap()
}

#[test]
fn presets_resolve_to_the_report_values() {
    let s = preset(4);
    assert_eq!(s.name, "report-04");
    assert_eq!(s.params.pole_rate, std::f64::consts::PI);
    assert_eq!(s.initial.theta1, std::f64::consts::FRAC_PI_3);
    assert_eq!(s.params.damping, Damping::Absolute { c1: 2.0, c2: 2.0, c12: 0.0 });
    assert_eq!(s.params.link1, Link::uniform_rod(1.0, 1.0));
    assert_eq!(preset(9).params.pole_rate, std::f64::consts::TAU);
}

#[test]
fn resolved_toml_loads_back_identically() {
    for p in &PRESETS {
        let s = preset(p.number);
        let dir = std::env::temp_dir().join(format!("rotpend-roundtrip-{}-{}", std::process::id(), p.number));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("s.toml");
        std::fs::write(&path, s.to_toml().unwrap()).unwrap();
        assert_eq!(load(&Source::File(&path), &[]).unwrap(), s);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn overrides_take_expressions_and_create_tables() {
    let p = Source::Preset(Preset::get(1).unwrap());
    let s = load(&p, &[("model.pole_rate".into(), "2*pi".into()), ("model.link2.m".into(), "0.5".into())]).unwrap();
    assert_eq!(s.params.pole_rate, std::f64::consts::TAU);
    assert_eq!(s.params.link2.m, 0.5);
    assert_eq!(s.params.link2.j, 0.5 / 12.0, "j follows the new mass");
    let err = load(&p, &[("model.pole_rat".into(), "1".into())]).unwrap_err().to_string();
    assert!(err.contains("did you mean `model.pole_rate`"), "{err}");
    // A table is not a value: its keys are named (it once suggested the table itself).
    let err = load(&p, &[("model.link1".into(), "3".into())]).unwrap_err().to_string();
    assert!(err.contains("model.link1: is a table, not a value: set one of its keys (model.link1.m, "), "{err}");
}

/// A preset's damping can take another form from the command line: setting the kind drops the
/// keys the new form does not use (as the pole's kind does), in either form's direction.
#[test]
fn setting_the_damping_kind_drops_the_keys_it_does_not_use() {
    let p = Source::Preset(Preset::get(4).unwrap());
    let set = |pairs: &[(&str, &str)]| {
        load(&p, &pairs.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect::<Vec<_>>())
    };
    let joint = set(&[("model.damping.kind", "joint")]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(joint.params.damping, Damping::Joint { c1: 2.0, c2: 2.0 });
    let matrix = set(&[("model.damping.kind", "matrix"), ("model.damping.matrix", "[[1, 0], [0, 2]]")])
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(matrix.params.damping, Damping::Matrix([[1.0, 0.0], [0.0, 2.0]]));
    let back = set(&[
        ("model.damping.kind", "matrix"),
        ("model.damping.matrix", "[[1, 0], [0, 2]]"),
        ("model.damping.kind", "absolute"),
        ("model.damping.c2", "0.5"),
    ])
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(back.params.damping, Damping::Absolute { c1: 0.0, c2: 0.5, c12: 0.0 });
    // Setting a key the kind does not use after it is still an error.
    let err = set(&[("model.damping.kind", "joint"), ("model.damping.c12", "1")]).unwrap_err().to_string();
    assert!(err.contains("model.damping.c12: not used by kind = \"joint\""), "{err}");
}

/// Every dotted path of the values in a TOML table.
fn value_paths(table: &toml::Table, prefix: &str, out: &mut Vec<String>) {
    for (k, v) in table {
        let path = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            toml::Value::Table(t) => value_paths(t, &path, out),
            _ => out.push(path),
        }
    }
}

#[test]
fn every_key_of_every_preset_file_round_trips_through_typed_get_and_set() {
    for p in &PRESETS {
        let text = p.to_toml();
        let s = preset(p.number);
        let mut paths = Vec::new();
        value_paths(&text.parse().unwrap(), "", &mut paths);
        assert!(paths.len() >= 20, "preset {}: {paths:?}", p.number);
        for path in &paths {
            let key = keys::find(path).unwrap_or_else(|e| panic!("preset {}: {e}", p.number));
            if !key.is_number() {
                continue;
            }
            let v = s.number(path).unwrap();
            // The same number set back changes nothing; a new one reads back as itself.
            assert_eq!(s.with_numbers(&[(key, v)]).unwrap(), s, "{path}");
            let changed = v * 0.5 + 0.25;
            let mut t = s.clone();
            let typed = t.set_number(path, changed);
            // Typed set and `--set` agree, in what they give and in what they refuse.
            let by_text = load(&Source::Preset(p), &[(path.clone(), format!("{changed:?}"))]);
            match (typed, by_text) {
                (Ok(()), Ok(by_text)) => {
                    assert_eq!(t.number(path).unwrap(), changed, "{path}");
                    assert_ne!(t, s, "{path}");
                    assert_eq!(t, by_text, "{path}");
                }
                (Err(typed), Err(by_text)) => assert_eq!(Some(&typed), by_text.key_error(), "{path}"),
                (typed, by_text) => panic!("{path}: typed {typed:?}, --set {by_text:?}"),
            }
        }
    }
}

#[test]
fn the_key_list_and_the_file_structs_name_the_same_keys() {
    // Every key of the list is a field of the file (the structs deny unknown fields)…
    let mut table = toml::Table::new();
    for k in KEYS {
        let raw = match k.kind {
            KeyKind::Number(_) => "1.0",
            KeyKind::Count(_) => "7",
            KeyKind::Matrix => "[[1, 0], [0, 1]]",
            KeyKind::Text if k.path == "model.pole.kind" => "free",
            KeyKind::Text if k.path == "model.pole.torque.kind" => "dc_motor",
            KeyKind::Text if k.path == "model.pole.shape" => "smooth",
            KeyKind::Text if k.path.ends_with("kind") => "joint",
            KeyKind::Text if k.path.ends_with("integrator") => "rk4",
            KeyKind::Text => "x",
        };
        rotpend_scenario::apply_override(&mut table, k.path, raw).unwrap();
    }
    // `--set` of a `[model.pole]` key drops the `model.pole_rate` shorthand (the later setting
    // wins), so the shorthand goes in by hand: the structs must still know both.
    assert!(!table["model"].as_table().unwrap().contains_key("pole_rate"));
    table["model"].as_table_mut().unwrap().insert("pole_rate".into(), toml::Value::Float(1.0));
    let file: ScenarioFile = toml::Value::Table(table).try_into().unwrap();
    // …and every field of the file is in the list.
    let mut paths = Vec::new();
    value_paths(&toml::to_string(&file).unwrap().parse().unwrap(), "", &mut paths);
    let mut listed: Vec<String> = KEYS.iter().map(|k| k.path.to_string()).collect();
    paths.sort();
    listed.sort();
    assert_eq!(paths, listed);
}

#[test]
fn typed_keys_refuse_what_they_cannot_set() {
    let s = preset(3);
    assert!(s.number("model.damping.kind").unwrap_err().to_string().contains("is not a number"));
    assert!(s.number("model.pole_rat").unwrap_err().to_string().contains("did you mean `model.pole_rate`"));
    let e = s.clone().set_number("model.link1.m", -1.0).unwrap_err();
    assert_eq!((e.key.as_str(), e.value), ("model.link1.m", Some(-1.0)));
    assert_eq!(e.to_string(), "model.link1.m: mass must be > 0 kg (got -1)");
    // The RK4 step is not used by DOP853, so it has no value to read.
    assert!(s.number("simulate.dt").unwrap_err().to_string().contains("not used"));
}

#[test]
fn errors_carry_origin_key_value_and_reason_as_data() {
    let e = load(&Source::Text { label: "cell", text: "[model]\ng = -2\n", name: "scenario" }, &[]).unwrap_err();
    assert_eq!(e.origin, "cell");
    let k = e.key_error().unwrap();
    assert_eq!((k.key.as_str(), k.value), ("model.g", Some(-2.0)));
    assert_eq!(e.to_string(), "cell: model.g: must be ≥ 0 m/s² (got -2)");
    let e = load(&Source::Text { label: "cell", text: "[model\n", name: "scenario" }, &[]).unwrap_err();
    assert!(matches!(e.problem, rotpend_scenario::Problem::MalformedToml { line: 1, .. }), "{e}");
    let missing = std::path::Path::new("/nonexistent/rotpend.toml");
    let e = load(&Source::File(missing), &[]).unwrap_err();
    assert!(std::error::Error::source(&e).is_some(), "the I/O error is chained");
}

/// `integrator = "auto"` keeps every preset's results within what its default DOP853 run
/// achieves, up to this factor: the final state's error against a tight reference where the
/// final state is determined at all, and the drift of the Jacobi integral everywhere.
const AUTO_SLACK: f64 = 2.0;
/// Two tight references (Vern9 and DOP853 at 1e-15) closer than this: the preset's final state
/// after 20 s is determined (6 of the 10; the others lose their digits to chaos within 20 s).
const DETERMINED: f64 = 1e-8;

#[test]
fn auto_integrator_keeps_every_preset_within_its_dop853_results() {
    use rotpend_core::ode::{Method, Solver, SolverOptions};
    use rotpend_core::simulate::{RunSpec, simulate};
    let mut determined = 0;
    for p in PRESETS {
        let s = preset(p.number);
        let model = s.params.validate().unwrap();
        let tol = s.spec.solver.rtol;
        let options = |method, tol| SolverOptions { method, rtol: tol, atol: tol, ..s.spec.solver };
        let run = |method, tol| {
            let mut solver =
                Solver::new(&model, 0.0, s.initial.to_array(), s.spec.t_end, options(method, tol)).unwrap();
            solver.advance_to(s.spec.t_end).unwrap()
        };
        let distance = |a: [f64; 4], b: [f64; 4]| a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        let reference = run(Method::Vern9, 1e-15);
        if distance(reference, run(Method::Dop853, 1e-15)) < DETERMINED {
            determined += 1;
            let auto = distance(run(Method::Auto, tol), reference);
            let dop853 = distance(run(Method::Dop853, tol), reference);
            assert!(auto <= AUTO_SLACK * dop853.max(1e-13), "preset {}: auto {auto:e}, dop853 {dop853:e}", p.number);
        }
        let drift = |method| {
            let spec = RunSpec { solver: options(method, tol), ..s.spec };
            simulate(&model, s.initial, &spec, |_| Ok::<_, ()>(())).unwrap().max_jacobi_drift
        };
        let (auto, dop853) = (drift(Method::Auto), drift(Method::Dop853));
        assert!(
            auto <= AUTO_SLACK * dop853.max(tol),
            "preset {}: Jacobi drift auto {auto:e}, dop853 {dop853:e}",
            p.number
        );
    }
    assert!(determined >= 6, "only {determined} presets have a determined final state");
}

#[test]
fn integrator_auto_reads_and_writes_back() {
    let s = load(&Source::Preset(Preset::get(3).unwrap()), &[("simulate.integrator".into(), "auto".into())]).unwrap();
    assert_eq!(s.spec.solver.method, rotpend_core::ode::Method::Auto);
    let text = toml::to_string(&s.to_file()).unwrap();
    assert!(text.contains("integrator = \"auto\""), "{text}");
}
