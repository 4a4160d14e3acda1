//! The pole's drive and the hub offset in scenario files, `--set` and typed keys (docs/physics.md §10).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::{PI, TAU};

use rotpend_core::model::{PoleDrive, RampShape, RateProfile, TorqueLaw};
use rotpend_scenario::{EXAMPLES, Preset, Scenario, Source, load};

fn text(toml: &str) -> Result<Scenario, String> {
    load(&Source::Text { label: "test", text: toml, name: "test" }, &[]).map_err(|e| e.to_string())
}

fn with_pole(pole: &str) -> Result<Scenario, String> {
    text(&format!("[model.pole]\n{pole}\n"))
}

#[test]
fn every_kind_resolves_to_its_drive() {
    let ramp = with_pole("kind = \"ramp\"\nto = \"2*pi\"\nend = 5\nshape = \"smooth\"").unwrap();
    assert_eq!(
        ramp.params.drive,
        PoleDrive::Profile(RateProfile::Ramp { from: 0.0, to: TAU, start: 0.0, end: 5.0, shape: RampShape::Smooth })
    );
    let linear = with_pole("kind = \"ramp\"\nfrom = 1\nto = 2\nstart = 1\nend = 3").unwrap();
    assert!(matches!(linear.params.drive, PoleDrive::Profile(RateProfile::Ramp { shape: RampShape::Linear, .. })));
    assert_eq!(linear.params.pole_rate, 1.0, "pole_rate holds Ω(0)");
    let harmonic = with_pole("kind = \"harmonic\"\nmean = \"pi\"\namplitude = 0.5\nfrequency = 2").unwrap();
    assert_eq!(
        harmonic.params.drive,
        PoleDrive::Profile(RateProfile::Harmonic { mean: PI, amplitude: 0.5, frequency: 2.0, phase: 0.0 })
    );
    let constant = with_pole("kind = \"constant\"\nrate = \"2*pi\"").unwrap();
    assert_eq!((constant.params.drive.clone(), constant.params.pole_rate), (PoleDrive::Constant, TAU));
    let free = with_pole("kind = \"free\"\ninertia = 0.5\nrate = 3\n[model.pole.torque]\nkind = \"speed_control\"\ngain = 2\ntarget = \"2pi\"").unwrap();
    assert_eq!(
        free.params.drive,
        PoleDrive::Free { inertia: 0.5, torque: TorqueLaw::SpeedControl { gain: 2.0, target: TAU } }
    );
    assert_eq!(free.params.pole_rate, 3.0);
    let motor = with_pole(
        "kind = \"free\"\ninertia = 1\n[model.pole.torque]\nkind = \"dc_motor\"\nstall_torque = 4\nfree_speed = 10",
    )
    .unwrap();
    assert_eq!(
        motor.params.drive,
        PoleDrive::Free { inertia: 1.0, torque: TorqueLaw::DcMotor { stall_torque: 4.0, free_speed: 10.0 } }
    );
    let offset = text("[model]\npole_rate = \"pi\"\nhub_offset = 0.25\n").unwrap();
    assert_eq!((offset.params.hub_offset, offset.params.drive), (0.25, PoleDrive::Constant));
}

#[test]
fn an_expression_in_t_has_an_exact_rate_of_change() {
    let s = with_pole("kind = \"expression\"\nrate = \"pi*min(t/5, 1)\"").unwrap();
    let PoleDrive::Profile(profile) = &s.params.drive else { panic!("{:?}", s.params.drive) };
    assert_eq!(profile.rate(2.5), (PI / 2.0, PI / 5.0));
    assert_eq!(profile.rate(7.0), (PI, 0.0));
    // A constant expression is allowed too.
    assert!(with_pole("kind = \"expression\"\nrate = \"2*pi\"").is_ok());
}

#[test]
fn bad_drives_get_one_line_that_names_the_key() {
    let cases: &[(&str, &str)] = &[
        ("kind = \"ramp\"\nto = 1\nstart = 5\nend = 5", "model.pole.end: the ramp must end after it starts"),
        ("kind = \"ramp\"\nto = 1", "model.pole.end: required when kind = \"ramp\""),
        ("kind = \"free\"", "model.pole.inertia: required when kind = \"free\""),
        ("kind = \"free\"\ninertia = -1", "model.pole.inertia: a free pole needs an inertia"),
        ("kind = \"free\"\ninertia = 0", "model.pole.inertia: a free pole needs an inertia"),
        (
            "kind = \"ramp\"\nto = 1\nend = 2\n[model.pole.torque]\nkind = \"constant\"\ntorque = 1",
            "model.pole.torque: a torque law drives a free pole",
        ),
        (
            "kind = \"constant\"\nrate = 1\n[model.pole.torque]\nkind = \"none\"",
            "model.pole.torque: a torque law drives a free pole",
        ),
        ("kind = \"spinning\"", "model.pole.kind"),
        ("kind = \"expression\"\nrate = \"pi*min(x/5, 1)\"", "model.pole.rate: unknown name `x`"),
        ("kind = \"expression\"\nrate = \"1/(t - 1)\"", "model.pole.rate: \"1/(t - 1)\" is not finite at t = 1 s"),
        ("kind = \"expression\"", "model.pole.rate: required when kind = \"expression\""),
        ("kind = \"constant\"\nrate = \"pi*t\"", "model.pole.rate: cannot evaluate \"pi*t\""),
        ("kind = \"harmonic\"\nmean = 1\nfrequency = -2", "model.pole.frequency: must be ≥ 0 Hz"),
        ("kind = \"harmonic\"\nmean = 1\nfrequency = 2\nto = 3", "model.pole.to: not used by kind = \"harmonic\""),
        (
            "kind = \"free\"\ninertia = 1\n[model.pole.torque]\nkind = \"dc_motor\"\nstall_torque = 1\nfree_speed = 0",
            "model.pole.torque.free_speed: must not be 0",
        ),
        (
            "kind = \"free\"\ninertia = 1\n[model.pole.torque]\nkind = \"constant\"",
            "model.pole.torque.torque: required when torque kind = \"constant\"",
        ),
        (
            "kind = \"free\"\ninertia = 1\n[model.pole.torque]\nkind = \"none\"\ngain = 1",
            "model.pole.torque.gain: not used by torque kind = \"none\"",
        ),
    ];
    for (pole, expected) in cases {
        let e = with_pole(pole).unwrap_err();
        assert!(e.contains(expected), "{pole:?}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
    let both = text("[model]\npole_rate = 1\n[model.pole]\nkind = \"constant\"\nrate = 2\n").unwrap_err();
    assert!(both.contains("model.pole_rate: give either model.pole_rate or [model.pole], not both"), "{both}");
    let offset = text("[model]\nhub_offset = \"nan\"\n").unwrap_err();
    assert!(offset.contains("model.hub_offset"), "{offset}");
}

#[test]
fn set_reaches_every_new_key_and_the_later_setting_wins() {
    let preset3 = Source::Preset(Preset::get(3).unwrap());
    let set = |pairs: &[(&str, &str)]| {
        let overrides: Vec<(String, String)> = pairs.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        load(&preset3, &overrides)
    };
    // Preset 3 says pole_rate = pi; a [model.pole] key replaces that shorthand.
    let ramp = set(&[("model.pole.kind", "ramp"), ("model.pole.to", "2*pi"), ("model.pole.end", "5")]).unwrap();
    assert_eq!(
        ramp.params.drive,
        PoleDrive::Profile(RateProfile::Ramp { from: 0.0, to: TAU, start: 0.0, end: 5.0, shape: RampShape::Linear })
    );
    // And the shorthand given later replaces the table.
    let back =
        set(&[("model.pole.kind", "ramp"), ("model.pole.to", "1"), ("model.pole.end", "5"), ("model.pole_rate", "2")])
            .unwrap();
    assert_eq!((back.params.drive, back.params.pole_rate), (PoleDrive::Constant, 2.0));
    let expression = set(&[("model.pole.kind", "expression"), ("model.pole.rate", "pi*min(t/5, 1)")]).unwrap();
    assert!(matches!(expression.params.drive, PoleDrive::Profile(RateProfile::Function(_))));
    let offset = set(&[("model.hub_offset", "0.3")]).unwrap();
    assert_eq!(offset.params.hub_offset, 0.3);
    let e = set(&[("model.pole.kind", "free")]).unwrap_err().to_string();
    assert!(e.contains("model.pole.inertia: required"), "{e}");
}

#[test]
fn typed_keys_set_the_drive_for_sweeps() {
    let spin_up = load(&Source::preset("spin-up").unwrap(), &[]).unwrap();
    assert_eq!(spin_up.number("model.pole.to").unwrap(), TAU);
    let faster =
        spin_up.with_numbers(&[(rotpend_scenario::keys::find_number("model.pole.to").unwrap(), 10.0)]).unwrap();
    assert!(matches!(faster.params.drive, PoleDrive::Profile(RateProfile::Ramp { to, .. }) if to == 10.0));
    let mut shifted = spin_up.clone();
    shifted.set_number("model.hub_offset", 0.1).unwrap();
    assert_eq!(shifted.params.hub_offset, 0.1);
    // On a file with the shorthand, a sweep over a [model.pole] key replaces it.
    let preset3 = load(&Source::Preset(Preset::get(3).unwrap()), &[]).unwrap();
    let e = preset3.with_numbers(&[(rotpend_scenario::keys::find_number("model.pole.to").unwrap(), 1.0)]).unwrap_err();
    assert!(e.to_string().contains("model.pole.kind") || e.to_string().contains("not used"), "{e}");
}

#[test]
fn every_example_loads_and_writes_back_to_itself() {
    for e in &EXAMPLES {
        let s = load(&Source::preset(e.name).unwrap(), &[]).unwrap_or_else(|err| panic!("{}: {err}", e.name));
        assert_eq!(s.name, e.name);
        let again = text(&s.to_toml().unwrap()).unwrap();
        assert_eq!(again.params, s.params, "{}", e.name);
        assert_eq!((again.initial, again.spec), (s.initial, s.spec), "{}", e.name);
    }
    let expression = with_pole("kind = \"expression\"\nrate = \"pi*min(t/5, 1)\"").unwrap();
    let again = text(&expression.to_toml().unwrap()).unwrap();
    assert_eq!(again.params.drive, expression.params.drive);
    assert!(Source::preset("spin-down").unwrap_err().contains("spin-up, motor, free-pole, hub-offset"));
    assert!(matches!(Source::preset("report-07"), Ok(Source::Preset(p)) if p.number == 7));
}

#[test]
fn dry_friction_keys_resolve_and_bad_ones_name_the_hinge() {
    let s = text("[model.dry_friction]\nhinge1 = 0.5\nhinge2 = \"1/4\"\n").unwrap();
    assert_eq!(s.params.dry_friction, rotpend_core::model::DryFriction { hinge1: 0.5, hinge2: 0.25 });
    let e = text("[model.dry_friction]\nhinge2 = -1\n").unwrap_err();
    assert!(e.contains("model.dry_friction.hinge2: a friction torque magnitude must be ≥ 0 N·m (got -1)"), "{e}");
    let e = text("[model.dry_friction]\nhinge3 = 1\n").unwrap_err();
    assert!(e.contains("model.dry_friction.hinge3") && e.contains("did you mean"), "{e}");
    // Written back only when present, and read back the same.
    let again = text(&s.to_toml().unwrap()).unwrap();
    assert_eq!(again.params.dry_friction, s.params.dry_friction);
    assert!(!load(&Source::Preset(Preset::get(3).unwrap()), &[]).unwrap().to_toml().unwrap().contains("dry_friction"));
}

#[test]
fn setting_the_kind_drops_the_keys_the_new_kind_does_not_use() {
    let overrides = [("model.pole.kind", "free"), ("model.pole.inertia", "1")];
    let overrides: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    let free = load(&Source::preset("spin-up").unwrap(), &overrides).unwrap();
    assert_eq!(free.params.drive, PoleDrive::Free { inertia: 1.0, torque: TorqueLaw::None });
    // In a file, a key the kind does not use is still an error.
    let e = with_pole("kind = \"free\"\ninertia = 1\nto = 2").unwrap_err();
    assert!(e.contains("model.pole.to: not used by kind = \"free\""), "{e}");
}

#[test]
fn a_choice_of_the_wrong_type_is_named_with_the_choices() {
    let cases: &[(&str, &str)] = &[
        (
            "[simulate]\nintegrator = 3",
            "simulate.integrator: invalid type: integer `3`, expected one of \"rk4\", \"dopri5\", \"dop853\", \
             \"vern7\", \"vern9\", \"auto\" (in quotes)",
        ),
        ("[simulate]\nintegrator = true", "simulate.integrator: invalid type: boolean `true`, expected one of \"rk4\""),
        ("[simulate]\nintegrator = \"euler\"", "simulate.integrator: unknown variant `euler`, expected one of `rk4`"),
        ("[model.damping]\nkind = [1]", "model.damping.kind: invalid type: sequence, expected one of \"absolute\""),
        (
            "[model.pole]\nkind = 1",
            "model.pole.kind: invalid type: integer `1`, expected one of \"constant\", \"ramp\"",
        ),
        (
            "[model.pole]\nkind = \"ramp\"\nto = 1\nend = 2\nshape = 0.5",
            "model.pole.shape: invalid type: floating point `0.5`, expected one of \"linear\", \"smooth\" (in quotes)",
        ),
        (
            "[model.pole]\nkind = \"free\"\ninertia = 1\n[model.pole.torque]\nkind = { a = 1 }",
            "model.pole.torque.kind: invalid type: map, expected one of \"none\", \"constant\", \"speed_control\", \
             \"dc_motor\"",
        ),
    ];
    for (toml, expected) in cases {
        let e = text(toml).unwrap_err();
        assert!(e.contains(expected), "{toml:?}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
    // Every name reads back as what the files write.
    for shape in ["linear", "smooth"] {
        let s = with_pole(&format!("kind = \"ramp\"\nto = 1\nend = 2\nshape = \"{shape}\"")).unwrap();
        let written = s.to_toml().unwrap();
        assert!(written.contains(&format!("shape = \"{shape}\"")), "{written}");
    }
}
