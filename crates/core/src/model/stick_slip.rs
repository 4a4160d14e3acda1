//! Event-driven stick–slip (docs/physics.md §11): the integration of a model with dry friction, one
//! smooth contact mode at a time, switching at the events where a slipping hinge's relative rate
//! reaches zero or a stuck hinge's holding torque reaches ±μ. Events are located on the dense
//! output; no smoothing anywhere. A stuck hinge's relative rate is set to exactly 0 at the switch
//! and stays exactly 0, because its mode's equations give it exactly zero acceleration.

use super::dynamics::Trig;
use super::{Contact, Hinge, Model, State, WithPole, WithPoleAndWork, WithWork};
use crate::arith::in_rounding;
use crate::ode::{OdeSystem, SolveError, Solver, SolverOptions, SolverStats};

/// Points per step at which the switching functions are sampled on the dense output.
const SUBDIVISIONS: usize = 4;
/// Time tolerance of a located switch, s.
const SWITCH_TIME_TOLERANCE: f64 = 1e-12;
/// Relative slack with which a holding torque counts as within ±μ.
const STICK_SLACK: f64 = 1e-12;
/// More switches than this within [`CHATTER_WINDOW`] is chattering: the run stops and says where.
const CHATTER_SWITCHES: u32 = 200;
/// The window of the chattering test, s.
const CHATTER_WINDOW: f64 = 1e-9;

/// A system whose equations hold a [`Model`] (so its contact mode can be switched), with the
/// links' state in its first four components.
pub trait RigSystem<const N: usize>: OdeSystem<N> {
    /// The model.
    fn model(&self) -> &Model;
    /// The model, to switch its contact mode.
    fn model_mut(&mut self) -> &mut Model;
    /// The pole's rate at `(t, y)`, rad/s.
    fn pole_rate_at(&self, t: f64, y: &[f64; N]) -> f64;
}

impl RigSystem<4> for Model {
    fn model(&self) -> &Model {
        self
    }
    fn model_mut(&mut self) -> &mut Model {
        self
    }
    fn pole_rate_at(&self, t: f64, _y: &[f64; 4]) -> f64 {
        self.prescribed_rate(t).0
    }
}

impl RigSystem<6> for WithWork {
    fn model(&self) -> &Model {
        &self.0
    }
    fn model_mut(&mut self) -> &mut Model {
        &mut self.0
    }
    fn pole_rate_at(&self, t: f64, _y: &[f64; 6]) -> f64 {
        self.0.prescribed_rate(t).0
    }
}

impl RigSystem<6> for WithPole {
    fn model(&self) -> &Model {
        &self.0
    }
    fn model_mut(&mut self) -> &mut Model {
        &mut self.0
    }
    fn pole_rate_at(&self, t: f64, y: &[f64; 6]) -> f64 {
        if self.0.has_free_pole() { y[5] } else { self.0.prescribed_rate(t).0 }
    }
}

impl RigSystem<8> for WithPoleAndWork {
    fn model(&self) -> &Model {
        &self.0
    }
    fn model_mut(&mut self) -> &mut Model {
        &mut self.0
    }
    fn pole_rate_at(&self, t: f64, y: &[f64; 8]) -> f64 {
        if self.0.has_free_pole() { y[5] } else { self.0.prescribed_rate(t).0 }
    }
}

/// One change of contact mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Switch {
    /// When, s.
    pub t: f64,
    /// The mode from `t` on.
    pub contact: Contact,
    /// The links' state there (a stuck hinge's relative rate exactly 0).
    pub state: State,
}

/// A located event: which hinge, and why the mode ends.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Event<const N: usize> {
    t: f64,
    y: [f64; N],
    hinge: usize,
    /// The hinge was stuck and its holding torque reached ±μ (else: a slipping hinge's rate
    /// reached zero).
    breaks_loose: bool,
}

/// The integration of a model with dry friction: a [`Solver`] restarted at every switch of the
/// contact mode.
pub struct StickSlip<S, const N: usize> {
    solver: Solver<S, N>,
    /// An event located beyond the last time asked for, applied when the run gets there.
    pending: Option<Event<N>>,
    switches: Vec<Switch>,
    /// Start of the current chattering window and the switches in it.
    window: (f64, u32),
    /// Times where the system's right-hand side has a corner (a ramp's ends): restart points.
    breaks: Vec<f64>,
}

/// The relative rate of hinge `k` in a state vector.
fn hinge_rate<const N: usize>(y: &[f64; N], k: usize) -> f64 {
    if k == 0 { y[2] } else { y[3] - y[2] }
}

/// `y` with the relative rates of the stuck hinges of `contact` set to exactly zero.
fn snapped<const N: usize>(mut y: [f64; N], contact: Contact) -> [f64; N] {
    if contact.is_stuck(0) {
        y[2] = 0.0;
    }
    if contact.is_stuck(1) {
        y[3] = y[2];
    }
    y
}

fn state<const N: usize>(y: &[f64; N]) -> State {
    State::from_array(&[y[0], y[1], y[2], y[3]])
}

impl<S: RigSystem<N>, const N: usize> StickSlip<S, N> {
    /// Starts at `(t0, y0)`, in the contact mode the start is consistent with: a hinge at rest
    /// relative to its neighbour sticks if its holding torque is within ±μ. `breaks` are times
    /// where the right-hand side has a corner (a ramp's start and end), where the solver restarts.
    pub fn new(
        mut system: S,
        t0: f64,
        y0: [f64; N],
        t_bound: f64,
        options: SolverOptions,
        breaks: &[f64],
    ) -> Result<Self, SolveError> {
        let rates = [hinge_rate(&y0, 0), hinge_rate(&y0, 1)];
        let forced = [None, None];
        let contact = choose_contact(&system, t0, &y0, [rates[0] == 0.0, rates[1] == 0.0], forced);
        system.model_mut().set_contact(contact);
        let y0 = snapped(y0, contact);
        let solver = Solver::new(system, t0, y0, t_bound, options)?;
        let first = Switch { t: t0, contact, state: state(&y0) };
        let mut breaks: Vec<f64> = breaks.iter().copied().filter(|&b| b > t0 && b < t_bound).collect();
        breaks.sort_by(f64::total_cmp);
        Ok(Self { solver, pending: None, switches: vec![first], window: (t0, 0), breaks })
    }

    /// The contact mode now.
    pub fn contact(&self) -> Contact {
        self.solver.system().model().contact()
    }

    /// Every switch so far, the start included.
    pub fn switches(&self) -> &[Switch] {
        &self.switches
    }

    /// Integrator work so far.
    pub fn stats(&self) -> SolverStats {
        self.solver.stats()
    }

    /// The solver in its current mode.
    pub fn solver(&self) -> &Solver<S, N> {
        &self.solver
    }

    /// The state at `t` (not before the last time asked for), switching modes at every event
    /// on the way.
    pub fn advance_to(&mut self, t: f64) -> Result<[f64; N], SolveError> {
        loop {
            if let Some(e) = self.pending {
                if e.t > t {
                    return self.solver.interpolate(t);
                }
                self.pending = None;
                self.switch(e)?;
            }
            if let Some(&b) = self.breaks.first()
                && b <= t
                && b <= self.solver.t()
            {
                // The last step reached a corner of the right-hand side: restart there.
                self.breaks.remove(0);
                let y = self.solver.interpolate(b)?;
                let bound = self.solver.t_bound();
                self.solver.restart(b, y);
                self.solver.set_t_bound(bound);
                continue;
            }
            if self.solver.t() >= t {
                return self.solver.interpolate(t);
            }
            let bound = self.solver.t_bound();
            if let Some(&b) = self.breaks.first() {
                self.solver.set_t_bound(b.min(bound));
            }
            let stepped = self.solver.step();
            self.solver.set_t_bound(bound);
            stepped.map_err(|e| self.name_the_budget(e))?;
            self.pending = self.first_event()?;
        }
    }

    /// The earliest switching event inside the last step, if any.
    fn first_event(&mut self) -> Result<Option<Event<N>>, SolveError> {
        let contact = self.contact();
        let mu = self.solver.system().model().params().dry_friction.magnitudes();
        let active: Vec<usize> = (0..2).filter(|&k| mu[k] > 0.0).collect();
        if active.is_empty() {
            return Ok(None);
        }
        let seg = self.solver.dense_segment().clone();
        let system = self.solver.system();
        // Each switching function is ≥ 0 while the mode holds: σ·rate for a slipping hinge,
        // μ − |holding torque| for a stuck one.
        let g = |k: usize, t: f64, y: &[f64; N]| -> f64 {
            match contact.hinges[k] {
                Hinge::Slipping(sigma) => f64::from(sigma) * hinge_rate(y, k),
                Hinge::Stuck => mu[k] - holding(system, t, y, contact)[k].abs(),
            }
        };
        let (t0, t1) = (seg.t0, seg.t1());
        let (mut ta, mut ya) = (t0, seg.eval(t0));
        for p in 1..=SUBDIVISIONS {
            let tb = if p == SUBDIVISIONS { t1 } else { t0 + (t1 - t0) * p as f64 / SUBDIVISIONS as f64 };
            let yb = seg.eval(tb);
            let mut earliest: Option<Event<N>> = None;
            for &k in &active {
                let (ga, gb) = (g(k, ta, &ya), g(k, tb, &yb));
                if gb < 0.0 || (gb == 0.0 && ga > 0.0) {
                    let (t, y) = if ga <= 0.0 {
                        (ta, ya)
                    } else {
                        locate(|t| g(k, t, &seg.eval(t)), (ta, ga), (tb, gb), SWITCH_TIME_TOLERANCE)
                            .map_or((tb, yb), |t| (t, seg.eval(t)))
                    };
                    if earliest.is_none_or(|e| t < e.t) {
                        earliest = Some(Event { t, y, hinge: k, breaks_loose: contact.is_stuck(k) });
                    }
                }
            }
            if earliest.is_some() {
                return Ok(earliest);
            }
            (ta, ya) = (tb, yb);
        }
        Ok(None)
    }

    /// Applies a located event: chooses the new mode there and restarts in it.
    fn switch(&mut self, e: Event<N>) -> Result<(), SolveError> {
        let before = self.contact();
        let system = self.solver.system();
        let mut y = e.y;
        let mut candidates = [before.is_stuck(0), before.is_stuck(1)];
        let mut forced = [None, None];
        if e.breaks_loose {
            let tau = holding(system, e.t, &y, before)[e.hinge];
            // Friction held the hinge with τ; past ±μ it slips the way the other forces push.
            forced[e.hinge] = Some(if tau > 0.0 { -1 } else { 1 });
            candidates[e.hinge] = false;
        } else {
            // A slipping hinge came to relative rest: it may stick, or slip on either way.
            if e.hinge == 0 {
                y[2] = 0.0;
            } else {
                y[3] = y[2];
            }
            candidates[e.hinge] = true;
        }
        let contact = choose_contact(system, e.t, &y, candidates, forced);
        let y = snapped(y, contact);
        self.count_switch(e)?;
        self.switches.push(Switch { t: e.t, contact, state: state(&y) });
        let bound = self.solver.t_bound();
        self.solver.modify_system(|s| s.model_mut().set_contact(contact));
        self.solver.restart(e.t, y);
        self.solver.set_t_bound(bound);
        Ok(())
    }

    /// Stops a run whose mode switches faster than any physics (chattering), naming the hinge.
    fn count_switch(&mut self, e: Event<N>) -> Result<(), SolveError> {
        if e.t - self.window.0 > CHATTER_WINDOW {
            self.window = (e.t, 0);
        }
        self.window.1 += 1;
        if self.window.1 > CHATTER_SWITCHES {
            return Err(SolveError::Chattering {
                t: e.t,
                what: format!(
                    "hinge {} ({})",
                    e.hinge + 1,
                    if e.breaks_loose { "breaking loose" } else { "coming to relative rest" }
                ),
                switches: u64::from(self.window.1),
                window: CHATTER_WINDOW,
            });
        }
        Ok(())
    }

    /// A step budget exhausted after stick–slip switches says which switch came last.
    fn name_the_budget(&self, e: SolveError) -> SolveError {
        match (e, self.switches.last()) {
            (SolveError::StepBudgetExhausted { t, max_steps }, Some(last)) if self.switches.len() > 1 => {
                SolveError::StepBudgetAtSwitch {
                    t,
                    max_steps,
                    switches: self.switches.len() as u64 - 1,
                    last: format!("{} at t = {} s", describe(&last.contact), last.t),
                }
            }
            (e, _) => e,
        }
    }
}

/// "hinge 1 stuck, hinge 2 slipping".
pub fn describe(contact: &Contact) -> String {
    let word = |h: Hinge| if h == Hinge::Stuck { "stuck" } else { "slipping" };
    format!("hinge 1 {}, hinge 2 {}", word(contact.hinges[0]), word(contact.hinges[1]))
}

/// The holding torques of `contact` at `(t, y)`.
fn holding<S: RigSystem<N>, const N: usize>(system: &S, t: f64, y: &[f64; N], contact: Contact) -> [f64; 2] {
    let s = state(y);
    let omega = system.pole_rate_at(t, y);
    let trig = Trig::of(s.theta1, s.theta2);
    in_rounding!(R => system.model().contact_solution::<R>(&trig, &s, omega * omega, contact).holding)
}

/// The contact mode consistent with `(t, y)`. A hinge that is not a candidate keeps slipping
/// with the sign of its rate (or the `forced` sign); a candidate (at relative rest) sticks if it
/// can, with as many hinges stuck as possible, else slips the way its acceleration goes.
fn choose_contact<S: RigSystem<N>, const N: usize>(
    system: &S,
    t: f64,
    y: &[f64; N],
    candidates: [bool; 2],
    forced: [Option<i8>; 2],
) -> Contact {
    let mu = system.model().params().dry_friction.magnitudes();
    let s = state(y);
    let omega = system.pole_rate_at(t, y);
    let trig = Trig::of(s.theta1, s.theta2);
    let rates = Model::hinge_rates(&s);
    let sign = |x: f64| if x < 0.0 { -1 } else { 1 };
    let options = |k: usize| -> Vec<Hinge> {
        match forced[k] {
            Some(sigma) => vec![Hinge::Slipping(sigma)],
            // Without friction a hinge never sticks.
            None if candidates[k] && mu[k] > 0.0 => vec![Hinge::Stuck, Hinge::Slipping(1), Hinge::Slipping(-1)],
            None => vec![Hinge::Slipping(sign(rates[k]))],
        }
    };
    let mut modes: Vec<Contact> = Vec::with_capacity(9);
    for h1 in options(0) {
        for h2 in options(1) {
            modes.push(Contact { hinges: [h1, h2] });
        }
    }
    // Most hinges stuck first: sticking is what a consistent mode prefers (static friction).
    modes.sort_by_key(|c| std::cmp::Reverse(u8::from(c.is_stuck(0)) + u8::from(c.is_stuck(1))));
    let consistent = |c: &Contact| {
        let sol = in_rounding!(R => system.model().contact_solution::<R>(&trig, &s, omega * omega, *c));
        let relative = [sol.accelerations[0], sol.accelerations[1] - sol.accelerations[0]];
        (0..2).all(|k| match c.hinges[k] {
            Hinge::Stuck => sol.holding[k].abs() <= mu[k] * (1.0 + STICK_SLACK),
            // A hinge leaving relative rest must accelerate the way it slips.
            Hinge::Slipping(sigma) if candidates[k] || forced[k].is_some() => f64::from(sigma) * relative[k] >= 0.0,
            Hinge::Slipping(_) => true,
        })
    };
    modes.iter().copied().find(consistent).unwrap_or_else(|| {
        // No mode is consistent (a degenerate instant): slip where the all-stuck holding torque
        // points against, the physical direction of breaking loose.
        let stuck = Contact { hinges: [Hinge::Stuck, Hinge::Stuck] };
        let tau = in_rounding!(R => system.model().contact_solution::<R>(&trig, &s, omega * omega, stuck)).holding;
        let pick = |k: usize| match forced[k] {
            Some(sigma) => Hinge::Slipping(sigma),
            None if candidates[k] => Hinge::Slipping(if tau[k] > 0.0 { -1 } else { 1 }),
            None => Hinge::Slipping(sign(rates[k])),
        };
        Contact { hinges: [pick(0), pick(1)] }
    })
}

/// The root of `g` in `[ta, tb]` (`g(ta) > 0 ≥ g(tb)`) by the Illinois method, to `tolerance`.
fn locate(
    g: impl Fn(f64) -> f64,
    (mut ta, mut ga): (f64, f64),
    (mut tb, mut gb): (f64, f64),
    tolerance: f64,
) -> Option<f64> {
    let mut side = 0i8;
    for _ in 0..200 {
        if (tb - ta).abs() <= tolerance {
            break;
        }
        let mut t = (ta * gb - tb * ga) / (gb - ga);
        if !(t > ta.min(tb) && t < ta.max(tb)) {
            t = 0.5 * (ta + tb);
        }
        let gt = g(t);
        if !gt.is_finite() {
            return None;
        }
        if gt > 0.0 {
            (ta, ga) = (t, gt);
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        } else {
            (tb, gb) = (t, gt);
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        }
    }
    // The side where the mode no longer holds, so the switch happens no later than the event.
    Some(tb)
}
