//! A torque-free free pole conserves L_z, so its relative equilibria are classified at fixed L_z
//! (Hess U_L = K + Ω²/(Ip + Izz) ∇Izz ∇Izzᵀ), not at fixed Ω. Checked against the eigenvalues
//! of the exact linearization of the whole six-state system.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use nalgebra::SMatrix;
use rotpend_core::analysis::equilibria::{EquilibriumKind, classify_at_fixed_momentum, find_all};
use rotpend_core::model::{ModelParams, PoleDrive, TorqueLaw, WithPole};
use rotpend_core::ode::Jacobian;

/// Largest real part of the six-state Jacobian's eigenvalues at the relative equilibrium.
fn growth(params: &ModelParams, theta: (f64, f64)) -> f64 {
    let model = params.validate().unwrap();
    let system = WithPole(model);
    let j = system.jacobian(0.0, &[theta.0, theta.1, 0.0, 0.0, 0.0, params.pole_rate]);
    let m = SMatrix::<f64, 6, 6>::from_fn(|r, c| j[r][c]);
    m.complex_eigenvalues().iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn fixed_momentum_kinds_match_the_linearized_free_pole() {
    let (mut checked, mut differ) = (0, 0);
    for &(omega, offset, inertia) in
        &[(3.5, 0.25, 0.05), (5.0, 0.4, 0.2), (7.0, 0.25, 0.1), (4.2, -0.3, 0.02), (3.0, 0.0, 0.05)]
    {
        let free = ModelParams {
            pole_rate: omega,
            hub_offset: offset,
            drive: PoleDrive::Free { inertia, torque: TorqueLaw::None },
            ..ModelParams::default()
        };
        let frozen = ModelParams { drive: PoleDrive::Constant, ..free.clone() }.validate().unwrap();
        for eq in find_all(&frozen) {
            let kind = classify_at_fixed_momentum(&frozen, eq.theta1, eq.theta2, inertia);
            if kind == EquilibriumKind::Degenerate {
                continue;
            }
            let g = growth(&free, (eq.theta1, eq.theta2));
            // A stable equilibrium of a conservative system has purely imaginary eigenvalues.
            let stable = g < 1e-6;
            assert_eq!(
                kind == EquilibriumKind::Stable,
                stable,
                "Ω {omega}, r {offset}, Ip {inertia}, {eq:?}: growth {g}"
            );
            checked += 1;
            differ += usize::from(kind != eq.kind);
        }
    }
    eprintln!("{checked} equilibria checked, {differ} classified differently at fixed L_z than at fixed Ω");
    assert!(checked > 20, "{checked}");
    assert!(differ > 0, "the fixed-L_z kinds must differ somewhere from the fixed-Ω ones, or this test shows nothing");
}
