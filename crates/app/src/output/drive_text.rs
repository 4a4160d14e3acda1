//! The pole's drive in words, for titles, the one-line run summary and the report page.

use rotpend_core::model::{ModelParams, PoleDrive, RateProfile, TorqueLaw};

/// `Ω = 3.1416 rad/s`, `Ω: linear ramp 0 → 6.2832 rad/s over [0, 5] s`, `free pole (Ip = 0.5
/// kg·m², Ω(0) = 0 rad/s), DC motor 4 N·m stall, 6.2832 rad/s free`, with the hub offset when
/// it is not zero.
pub fn drive_text(p: &ModelParams) -> String {
    let drive = match &p.drive {
        PoleDrive::Constant => format!("Ω = {:.4} rad/s", p.pole_rate),
        PoleDrive::Profile(RateProfile::Ramp { from, to, start, end, shape }) => {
            format!("Ω: {} ramp {from:.4} → {to:.4} rad/s over [{start}, {end}] s", shape.name())
        }
        PoleDrive::Profile(RateProfile::Harmonic { mean, amplitude, frequency, phase }) => {
            format!("Ω = {mean:.4} + {amplitude:.4}·sin(2π·{frequency} Hz·t + {phase:.4}) rad/s")
        }
        PoleDrive::Profile(RateProfile::Function(f)) => format!("Ω(t) = {} rad/s", f.0.describe()),
        PoleDrive::Free { inertia, torque } => {
            let law = match *torque {
                TorqueLaw::None => "no torque".to_string(),
                TorqueLaw::Constant { torque } => format!("constant torque {torque} N·m"),
                TorqueLaw::SpeedControl { gain, target } => {
                    format!("speed control {gain} N·m·s towards {target:.4} rad/s")
                }
                TorqueLaw::DcMotor { stall_torque, free_speed } => {
                    format!("DC motor {stall_torque} N·m stall, {free_speed:.4} rad/s free")
                }
            };
            format!("free pole (Ip = {inertia} kg·m², Ω(0) = {:.4} rad/s), {law}", p.pole_rate)
        }
    };
    if p.hub_offset == 0.0 { drive } else { format!("{drive}, hub offset {} m", p.hub_offset) }
}

/// A short form for plot titles: `Ω = 3.1416 rad/s`, `Ω: ramp 0 → 6.2832 rad/s`, `free pole, DC
/// motor`, with the hub offset when it is not zero.
pub fn drive_short(p: &ModelParams) -> String {
    let drive = match &p.drive {
        PoleDrive::Constant => format!("Ω = {:.4} rad/s", p.pole_rate),
        PoleDrive::Profile(RateProfile::Ramp { from, to, .. }) => format!("Ω: ramp {from:.4} → {to:.4} rad/s"),
        PoleDrive::Profile(RateProfile::Harmonic { mean, amplitude, frequency, .. }) => {
            format!("Ω = {mean:.3} ± {amplitude:.3} rad/s at {frequency} Hz")
        }
        PoleDrive::Profile(RateProfile::Function(f)) => {
            format!("Ω(t) = {}", rotpend_scenario::expr::quote(f.0.describe()))
        }
        PoleDrive::Free { torque, .. } => {
            let law = match torque {
                TorqueLaw::None => "no torque",
                TorqueLaw::Constant { .. } => "constant torque",
                TorqueLaw::SpeedControl { .. } => "speed control",
                TorqueLaw::DcMotor { .. } => "DC motor",
            };
            format!("free pole, {law}")
        }
    };
    if p.hub_offset == 0.0 { drive } else { format!("{drive}, offset {} m", p.hub_offset) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotpend_core::model::RampShape;

    #[test]
    fn the_report_rig_reads_as_before_and_a_drive_is_named() {
        let report = ModelParams { pole_rate: std::f64::consts::PI, ..ModelParams::default() };
        assert_eq!(drive_text(&report), "Ω = 3.1416 rad/s");
        assert_eq!(drive_short(&report), "Ω = 3.1416 rad/s");
        let ramp = ModelParams {
            drive: PoleDrive::Profile(RateProfile::Ramp {
                from: 0.0,
                to: 2.0,
                start: 0.0,
                end: 5.0,
                shape: RampShape::Smooth,
            }),
            hub_offset: 0.25,
            ..ModelParams::default()
        };
        assert_eq!(drive_text(&ramp), "Ω: smooth ramp 0.0000 → 2.0000 rad/s over [0, 5] s, hub offset 0.25 m");
        assert_eq!(drive_short(&ramp), "Ω: ramp 0.0000 → 2.0000 rad/s, offset 0.25 m");
    }
}
