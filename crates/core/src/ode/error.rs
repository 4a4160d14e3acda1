//! Why an integration stopped.

use thiserror::Error;

/// ` (got v)` after an error's reason, or nothing when no single number is at fault.
pub(crate) fn got(value: &Option<f64>) -> String {
    value.map_or(String::new(), |v| format!(" (got {v})"))
}

/// An integration that cannot proceed. Every variant says where (time `t`, s) and why.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolveError {
    /// The step size fell below what floating point can resolve at `t`.
    #[error("step size underflow at t = {t} s (h = {h:e} s): the problem is too stiff or singular for this tolerance")]
    StepSizeUnderflow {
        /// Time reached, s.
        t: f64,
        /// Step size that could not be resolved, s.
        h: f64,
    },
    /// The state became NaN or infinite.
    #[error("the state became non-finite (NaN or infinite) at t = {t} s (h = {h:e} s)")]
    NonFinite {
        /// Time reached, s.
        t: f64,
        /// Step size of the failed step, s.
        h: f64,
    },
    /// More steps than `max_steps` were needed.
    #[error("step budget of {max_steps} steps exhausted at t = {t} s; raise the budget or loosen the tolerances")]
    StepBudgetExhausted {
        /// Time reached, s.
        t: f64,
        /// The budget, accepted plus rejected steps.
        max_steps: u64,
    },
    /// A requested time lies outside what the solver can reach or still interpolate.
    #[error("time {t} s is outside the reachable interval [{t_min} s, {t_max} s]")]
    OutOfRange {
        /// Requested time, s.
        t: f64,
        /// Earliest time still available (start of the last step), s.
        t_min: f64,
        /// Integration bound, s.
        t_max: f64,
    },
    /// The caller asked the run to stop (Ctrl-C, say).
    #[error("stopped at t = {t} s")]
    Stopped {
        /// Time reached, s.
        t: f64,
    },
    /// Events switched the system's equations faster than any physics: `switches` times within
    /// `window` seconds around `t`, last by `what`.
    #[error(
        "chattering at t = {t} s: {what} switched the equations {switches} times within {window:e} s; the event cannot be resolved at this tolerance (loosen rtol/atol, or change the friction so the holding torque does not sit at its limit)"
    )]
    Chattering {
        /// Time reached, s.
        t: f64,
        /// What switched (which event).
        what: String,
        /// Switches within the window.
        switches: u64,
        /// The window, s.
        window: f64,
    },
    /// The step budget ran out in a run that switches its equations at events.
    #[error(
        "step budget of {max_steps} steps exhausted at t = {t} s after {switches} stick–slip switches, the last to {last}; raise simulate.max_steps or loosen the tolerances"
    )]
    StepBudgetAtSwitch {
        /// Time reached, s.
        t: f64,
        /// The budget, accepted plus rejected steps.
        max_steps: u64,
        /// Switches so far.
        switches: u64,
        /// The last switch, in words.
        last: String,
    },
    /// The solver options are unusable.
    #[error("{field}: {reason}{}", got(.value))]
    InvalidOptions {
        /// The option at fault.
        field: &'static str,
        /// The offending value, when one number is at fault.
        value: Option<f64>,
        /// Why (the domain it must lie in).
        reason: String,
    },
}
