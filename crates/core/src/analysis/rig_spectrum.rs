//! The Lyapunov spectrum of the rig: the generic estimate of [`super::lyapunov`] run on the
//! links (four exponents) or, for a free pole, on the links with the pole's angle and rate
//! (six), with the time average that the sum of the exponents must equal.

use std::ops::ControlFlow;

use super::lyapunov::{LyapunovOptions, spectrum};
use crate::model::{Model, PoleDrive, State, WithPole};
use crate::ode::SolveError;

/// The rig's spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct RigSpectrum {
    /// Exponents, 1/s, largest first: four, six for a free pole.
    pub exponents: Vec<f64>,
    /// Running estimates at each re-orthonormalization: `(t, exponents in QR order)`.
    pub history: Vec<(f64, Vec<f64>)>,
    /// The time average of `−tr(M⁻¹D)` (and, for a free pole, of the torque law's slope over
    /// `Ip + Izz`) along the run, 1/s: what the sum of the exponents tends to.
    pub mean_minus_trace: f64,
}

/// The spectrum of `model` from `start` at t = 0; `on_interval` is called after each
/// re-orthonormalization and stops the run ([`SolveError::Stopped`]) with `Break`.
pub fn rig_spectrum(
    model: &Model,
    start: State,
    options: &LyapunovOptions,
    on_interval: &mut dyn FnMut() -> ControlFlow<()>,
) -> Result<RigSpectrum, SolveError> {
    let (mut trace_sum, mut samples) = (0.0, 0usize);
    let (exponents, history) = if let PoleDrive::Free { inertia, torque } = model.drive() {
        let system = WithPole(model.clone());
        let y0 = system.initial(&start);
        let observe = |_: f64, y: &[f64; 6]| {
            let s = WithPole::state(y);
            trace_sum +=
                -model.damping_rate(s.theta1, s.theta2) + torque.slope() / (inertia + model.izz(s.theta1, s.theta2));
            samples += 1;
        };
        let r = spectrum::<_, 6, 42>(system, y0, options, |_| on_interval(), observe)?;
        (r.exponents.to_vec(), r.history.into_iter().map(|(t, e)| (t, e.to_vec())).collect())
    } else {
        let observe = |_: f64, y: &[f64; 4]| {
            let s = State::from_array(y);
            trace_sum -= model.damping_rate(s.theta1, s.theta2);
            samples += 1;
        };
        let r = spectrum::<_, 4, 20>(model, start.to_array(), options, |_| on_interval(), observe)?;
        (r.exponents.to_vec(), r.history.into_iter().map(|(t, e)| (t, e.to_vec())).collect())
    };
    Ok(RigSpectrum { exponents, history, mean_minus_trace: trace_sum / samples.max(1) as f64 })
}
