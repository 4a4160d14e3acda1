//! The report's §7.2 claims, held against the runs with numbers.

use std::f64::consts::PI;

use rotpend_core::analysis::equilibria::{EquilibriumKind, classify, refine};
use rotpend_core::model::ModelParams;

use super::RunRecord;
use rotpend_scenario::{self as scenario, Preset, Source};

/// Does a claim hold?
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// It holds.
    Holds,
    /// It does not.
    Fails,
    /// Holds in part (some scenarios or spins, not others).
    Partly,
    /// The runs needed are not in this report.
    NotChecked,
}

impl Verdict {
    /// Short label.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Fails => "does not hold",
            Verdict::Partly => "holds only in part",
            Verdict::NotChecked => "not checked (runs missing)",
        }
    }
}

/// One claim with its evidence.
#[derive(Debug, Clone)]
pub struct Claim {
    /// The report's words.
    pub quote: &'static str,
    /// Verdict.
    pub verdict: Verdict,
    /// Evidence, one line per scenario or case (plain text; escaped when rendered).
    pub evidence: Vec<String>,
    /// What is actually true.
    pub comment: String,
}

/// A run of preset `n` whose model and start are the preset's (t_end may differ).
fn preset_run(runs: &[RunRecord], n: u8) -> Option<&RunRecord> {
    let preset = Preset::get(n).ok()?;
    let reference = scenario::load(&Source::Preset(preset), &[]).ok()?;
    runs.iter().find(|r| r.scenario.params == reference.params && r.scenario.initial == reference.initial)
}

fn verdict(results: &[bool]) -> Verdict {
    match (results.is_empty(), results.iter().all(|&b| b), results.iter().any(|&b| b)) {
        (true, _, _) => Verdict::NotChecked,
        (false, true, _) => Verdict::Holds,
        (false, false, true) => Verdict::Partly,
        _ => Verdict::Fails,
    }
}

/// Energy is "constant" if it varies by less than this, J.
const CONSTANT_ENERGY: f64 = 1e-6;

/// All the claims checked.
pub fn check(runs: &[RunRecord]) -> Vec<Claim> {
    vec![
        energy_constant(runs),
        equilibria_stability(),
        damped_runs_settle(runs),
        tilted_equilibria(runs),
        unstable_starts(runs),
    ]
}

fn energy_constant(runs: &[RunRecord]) -> Claim {
    let mut results = Vec::new();
    let mut evidence = Vec::new();
    for n in [1, 3, 7] {
        if let Some(r) = preset_run(runs, n) {
            let s = &r.summary;
            let spread = s.energy_range[1] - s.energy_range[0];
            let h_spread = s.jacobi_range.map_or(f64::NAN, |[lo, hi]| hi - lo);
            results.push(spread < CONSTANT_ENERGY);
            evidence.push(format!(
                "scenario {n} (Ω = {:.4} rad/s): E varies by {spread:.3e} J over {} s, h by {h_spread:.1e} J",
                r.scenario.params.pole_rate, r.scenario.spec.t_end
            ));
        }
    }
    Claim {
        quote: "“The states, kinetic energy and potential energy will present as periodic signals, while total energy remains constant throughout time (i.e. scenario 1, 3, 7).”",
        verdict: verdict(&results),
        evidence,
        comment: "Total energy E = T + V is constant only at Ω = 0. When the pole spins, the motor that holds Ω constant does work on the links (E(t) − E(0) = W_motor − W_diss); what stays constant without friction is the Jacobi integral h = T₂ − T₀ + V, the energy in the rotating frame.".into(),
    }
}

fn equilibria_stability() -> Claim {
    let mut evidence = Vec::new();
    let mut results = Vec::new();
    for (label, omega) in [("0", 0.0), ("π", PI), ("2π", 2.0 * PI)] {
        let Ok(model) = (ModelParams { pole_rate: omega, ..ModelParams::default() }).validate() else { continue };
        let kinds: Vec<String> = [(0.0, 0.0), (0.0, PI), (PI, 0.0), (PI, PI)]
            .iter()
            .map(|&(a, b)| {
                let k = classify(&model, a, b);
                let name = |x: f64| if x == 0.0 { "0" } else { "π" };
                format!("({}, {}) {}", name(a), name(b), k.name())
            })
            .collect();
        let hanging_stable = classify(&model, 0.0, 0.0) == EquilibriumKind::Stable;
        results.push(hanging_stable);
        let mut line = format!("Ω = {label} rad/s: {}", kinds.join(", "));
        if !hanging_stable && let Some(eq) = refine(&model, 1.0, 1.2) {
            line.push_str(&format!(
                "; stable: the tilted pair ±({:.6}, {:.6}) rad ({})",
                eq.theta1,
                eq.theta2,
                eq.kind.name()
            ));
        }
        evidence.push(line);
    }
    Claim {
        quote: "“(θ₁, θ₂) = (mπ, nπ) … when either of m or n is set to an odd number, the system is at its unstable equilibrium” (so the states with m, n even are its stable ones).",
        verdict: verdict(&results),
        evidence,
        comment: "The four states (mπ, nπ) are equilibria at every spin, but the hanging state (0, 0) is stable only below Ω ≈ 2.6801 rad/s (Ω² = (3 − 6/√7) g/l). At Ω = π and 2π it is a saddle, and the only stable equilibria are a tilted pair ±(θ₁*, θ₂*) born in a pitchfork there.".into(),
    }
}

fn damped_runs_settle(runs: &[RunRecord]) -> Claim {
    let mut results = Vec::new();
    let mut evidence = Vec::new();
    for n in [2, 4, 6, 8, 10] {
        if let Some(r) = preset_run(runs, n) {
            match &r.summary.final_equilibrium {
                Some(eq) => {
                    results.push(eq.kind == EquilibriumKind::Stable);
                    let how = if eq.at_rest() {
                        "at rest".to_string()
                    } else {
                        format!("settling ({:.0e} rad away, rates {:.0e} rad/s)", eq.distance, eq.max_rate)
                    };
                    evidence.push(format!(
                        "scenario {n}: {how} at t = {} s on the {} equilibrium ({:.6}, {:.6}) rad",
                        r.scenario.spec.t_end,
                        eq.kind.name(),
                        eq.theta1,
                        eq.theta2
                    ));
                }
                None => {
                    results.push(false);
                    let f = &r.summary.r#final;
                    evidence.push(format!(
                        "scenario {n}: still moving at t = {} s (θ̇ = ({:.2e}, {:.2e}) rad/s)",
                        r.scenario.spec.t_end, f.theta1_dot, f.theta2_dot
                    ));
                }
            }
        }
    }
    Claim {
        quote: "“In the system where friction plays a decent role … an asymptotic stability will be reached whether or not the initial conditions are at equilibrium.”",
        verdict: verdict(&results),
        evidence,
        comment: "With friction the Jacobi integral decreases (dh/dt = −θ̇ᵀDθ̇) until the pendulum rests on a minimum of the effective potential U: the hanging state at Ω = 0, one of the tilted pair at Ω = π and 2π (which mirror image is set by the start; from the inverted start, by round-off).".into(),
    }
}

fn tilted_equilibria(runs: &[RunRecord]) -> Claim {
    let mut results = Vec::new();
    let mut evidence = Vec::new();
    for n in [4, 6, 8, 10] {
        if let Some(r) = preset_run(runs, n) {
            if let Some(eq) = &r.summary.final_equilibrium {
                let tilted = eq.theta1.abs() > 1e-3 && eq.theta2.abs() > 1e-3;
                results.push(tilted);
                evidence.push(format!(
                    "scenario {n}: ends at ({:.6}, {:.6}) rad, {}",
                    eq.theta1,
                    eq.theta2,
                    eq.kind.name()
                ));
            } else {
                results.push(false);
                evidence.push(format!("scenario {n}: still moving at t = {} s", r.scenario.spec.t_end));
            }
        }
    }
    Claim {
        quote: "“Note that the equilibrium position of the pendulum may possess constant non-zero θ₁, θ₂ (i.e. scenario 4, 6, 8, 10).”",
        verdict: verdict(&results),
        evidence,
        comment: "True, and these tilted states are the only stable equilibria at those spins (see above).".into(),
    }
}

fn unstable_starts(runs: &[RunRecord]) -> Claim {
    let mut results = Vec::new();
    let mut evidence = Vec::new();
    for n in [5, 6, 9, 10] {
        if let Some(r) = preset_run(runs, n) {
            let s = &r.summary;
            let e0 = s.initial.energy;
            let rise = s.energy_range[1] - e0;
            results.push(rise > 0.0);
            let tau = s
                .equilibrium_start
                .as_ref()
                .and_then(|e| e.e_folding_time)
                .map_or("—".to_string(), |t| format!("{t:.4} s"));
            evidence.push(format!(
                "scenario {n}: starts on an unstable equilibrium (e-folding time {tau}); E rises by up to {rise:.3} J above E(0) = {e0:.4} J; h {}",
                if r.scenario.params.damping.matrix().iter().flatten().all(|v| *v == 0.0) {
                    format!(
                        "stays within {:.1e} J of {:.4} J",
                        s.max_jacobi_drift.unwrap_or(f64::NAN),
                        s.initial.jacobi.unwrap_or(f64::NAN)
                    )
                } else {
                    format!(
                        "falls from {:.4} J to {:.4} J",
                        s.initial.jacobi.unwrap_or(f64::NAN),
                        s.r#final.jacobi.unwrap_or(f64::NAN)
                    )
                }
            ));
        }
    }
    Claim {
        quote: "“The accumulated errors can cause the pendulum to go unstable over time. Thus an additional influx of energy caused by a non-zero Ω would increase the total energy of the system (i.e. scenario 5, 9)” and, with friction, “a sudden increase of total energy before an equilibrium is reached” (6, 10).",
        verdict: verdict(&results),
        evidence,
        comment: "The inverted start (π, π) is an exact equilibrium, a maximum of U; the pendulum leaves it only because sin(π) ≈ 1.2e-16 in floating point, so when and which way it leaves differs between correct programs. Once it swings out, the motor feeds it energy (E rises), while h stays at U(π, π) = 2mgl = 19.62 J without friction.".into(),
    }
}
