//! The live simulation behind the viewer. It owns no GUI types: the window only asks it to move
//! to a time and reads states, energies, the pole and history from it.
//!
//! The integrator steps on its own schedule (never shortened for frames); the state shown at a
//! frame is read from the dense output at the frame's time, so a slow frame never makes the
//! physics coarser. It integrates through the core's [`Integration`], as the batch runs and the
//! animations do, so that the viewer shows the trajectory `rotpend run` writes. A model with dry
//! friction in its hinges is integrated stick–slip (docs/physics.md §11), and the contact mode
//! of its hinges is part of what is shown and recorded.

use std::collections::VecDeque;

use rotpend_core::analysis::end_state::{EndState, Motion, classify_end_at};
use rotpend_core::analysis::equilibria::{Equilibrium, find_all};
use rotpend_core::model::{Contact, Energies, Model, ModelParams, State, describe_contact};
use rotpend_core::ode::{SolveError, SolverOptions};
use rotpend_core::simulate::{Integration, Sample, Start};
use rotpend_scenario::{KeyError, Scenario};

use crate::error::ViewerError;

/// Interval of the plotted history, s of simulated time.
pub const HISTORY_DT: f64 = 1.0 / 120.0;
/// Length of the plotted history, s.
pub const HISTORY_SECS: f64 = 60.0;
/// Default separation of the ghost pendulum, rad.
pub const GHOST_OFFSET: f64 = 1e-9;
/// Change of Ω, rad/s, after which the equilibria of a varying drive (those of the rig frozen at
/// the current Ω) are found again: finer than the phase portrait shows, coarse enough that a
/// ramp does not search every frame.
pub const EQUILIBRIA_RATE_STEP: f64 = 0.02;

/// One plotted sample: the run's sample and, if a ghost runs, its distance from the ghost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistorySample {
    /// The instant of the run.
    pub sample: Sample,
    /// Distance of the ghost in state space, if a ghost runs.
    pub ghost_distance: Option<f64>,
}

impl std::ops::Deref for HistorySample {
    type Target = Sample;
    fn deref(&self) -> &Sample {
        &self.sample
    }
}

/// Where the current run started (what a saved scenario reproduces): the core's start of a run.
pub type Segment = Start;

/// An integration of `model` from `start` for as long as the viewer runs.
fn live(model: &Model, start: &Start, options: SolverOptions) -> Result<Integration, SolveError> {
    Integration::new(model, start, f64::INFINITY, options)
}

/// The simulation.
pub struct LiveSim {
    params: ModelParams,
    model: Model,
    options: SolverOptions,
    solver: Integration,
    ghost: Option<Integration>,
    /// The instant shown now.
    pose: Sample,
    /// The state at t = 0 of this run: where a reset returns to.
    start: State,
    ghost_pose: Option<Sample>,
    segment: Segment,
    history: VecDeque<HistorySample>,
    next_sample: u64,
    changes: Vec<f64>,
    equilibria: Vec<Equilibrium>,
    /// The constant-rate model the equilibria and the end state are of: the model itself, or for
    /// a varying drive the rig frozen at Ω = `frozen_rate`.
    frozen: Model,
    frozen_rate: f64,
    /// With dry friction: since when both hinges have stuck, s (`None` while either slips).
    rest_since: Option<f64>,
}

impl LiveSim {
    /// A simulation of `scenario`'s model and start, with its integrator.
    pub fn new(scenario: &Scenario) -> Result<Self, ViewerError> {
        let model = scenario.params.validate()?;
        let options = scenario.spec.solver;
        let start = Start::at_zero(&model, scenario.initial);
        let mut solver = live(&model, &start, options)?;
        let pose = solver.sample_at(0.0)?;
        let mut sim = Self {
            params: scenario.params.clone(),
            frozen: model.clone(),
            frozen_rate: pose.pole_rate,
            equilibria: Vec::new(),
            model,
            options,
            solver,
            ghost: None,
            pose,
            start: scenario.initial,
            ghost_pose: None,
            segment: start,
            history: VecDeque::new(),
            next_sample: 0,
            changes: Vec::new(),
            rest_since: None,
        };
        sim.refresh_equilibria(true);
        sim.note_contact();
        sim.record(&pose, None);
        sim.next_sample = 1;
        Ok(sim)
    }

    /// Current time, s.
    pub fn t(&self) -> f64 {
        self.pose.t
    }

    /// Current state.
    pub fn state(&self) -> State {
        self.pose.state
    }

    /// Everything at the instant shown now: time, state, pole angle φ and rate Ω, energies.
    pub fn pose(&self) -> Sample {
        self.pose
    }

    /// φ, rad: the pole's angle now (Ω t for a constant rate never changed).
    pub fn pole_angle(&self) -> f64 {
        self.pose.pole_angle
    }

    /// Ω, rad/s: the pole's rate now.
    pub fn pole_rate(&self) -> f64 {
        self.pose.pole_rate
    }

    /// τ, N·m: the torque on the pole now (see [`Sample::motor_torque`]).
    pub fn torque(&self) -> f64 {
        self.pose.motor_torque
    }

    /// L_z, kg·m²/s: the angular momentum about the pole axis now.
    pub fn angular_momentum(&self) -> f64 {
        self.pose.angular_momentum
    }

    /// The contact mode of the hinges now; `None` without dry friction.
    pub fn contact(&self) -> Option<Contact> {
        self.model.has_dry_friction().then(|| self.solver.contact())
    }

    /// With dry friction, since when both hinges have stuck (the pendulum at rest relative to
    /// the pole), s; `None` while either slips or without dry friction. A parameter change that
    /// leaves both stuck keeps the time.
    pub fn at_rest_since(&self) -> Option<f64> {
        self.rest_since
    }

    /// The hinges in words for the status line, `None` without dry friction: "hinge 1 stuck,
    /// hinge 2 slipping", and "at rest (stuck) since t = … s" when both stick.
    pub fn contact_text(&self) -> Option<String> {
        let c = self.contact()?;
        Some(match self.rest_since {
            Some(t) if c.all_stuck() => format!("{}: at rest (stuck) since t = {t:.3} s", describe_contact(&c)),
            _ => describe_contact(&c),
        })
    }

    /// Updates [`LiveSim::at_rest_since`] from the solver's contact mode at the time just reached.
    fn note_contact(&mut self) {
        // The first switch is the start itself: the mode began at the last later one.
        let switched_at = self.solver.switches().get(1..).and_then(|s| s.last()).map(|s| s.t);
        self.rest_since = match self.contact() {
            Some(c) if c.all_stuck() => match switched_at {
                // The current (all-stuck) mode began at that switch.
                Some(t) => Some(t),
                // Stuck since the solver was built (at the segment's start): since earlier, if
                // it was at rest already before a parameter change.
                None => self.rest_since.or(Some(self.segment.t)),
            },
            _ => None,
        };
    }

    /// The state at t = 0 of this run, where [`LiveSim::restart`] returns to.
    pub fn start(&self) -> State {
        self.start
    }

    /// The ghost's state, if a ghost runs.
    pub fn ghost_state(&self) -> Option<State> {
        self.ghost_pose.map(|p| p.state)
    }

    /// How the pendulum stands now, by the core's end-state classifier (against the rig frozen
    /// at the current Ω when Ω varies; at fixed L_z for a free pole without torque).
    pub fn end_state(&self) -> EndState {
        classify_end_at(&self.model, &self.state(), self.frozen.pole_rate())
    }

    /// How the pendulum stands now, for the status line: at rest on, settling onto, or moving
    /// (the core's end-state classifier, as in `summary.json`).
    pub fn motion_text(&self) -> String {
        let e = self.end_state();
        match (e.motion, e.near) {
            (Motion::Moving, _) | (_, None) => format!("moving (largest rate {:.3} rad/s)", e.max_rate),
            (motion, Some(n)) => {
                let how = if motion == Motion::AtRest { "at rest on" } else { "settling onto" };
                let eq = n.equilibrium;
                let of = match self.equilibria_rate() {
                    Some(w) => format!(" (of Ω frozen at {w:.3} rad/s)"),
                    None => String::new(),
                };
                format!("{how} the {} equilibrium ({:.4}, {:.4}) rad{of}", eq.kind.name(), eq.theta1, eq.theta2)
            }
        }
    }

    /// The model being simulated.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The parameters.
    pub fn params(&self) -> &ModelParams {
        &self.params
    }

    /// The integrator options.
    pub fn options(&self) -> &SolverOptions {
        &self.options
    }

    /// Energies of the current state, with the pole turning at the current Ω.
    pub fn energies(&self) -> Energies {
        self.pose.energies
    }

    /// The Jacobi integral now, J; `None` when Ω varies (it means nothing then).
    pub fn jacobi(&self) -> Option<f64> {
        self.model.has_constant_rate().then(|| self.energies().jacobi)
    }

    /// The plotted history, oldest first.
    pub fn history(&self) -> &VecDeque<HistorySample> {
        &self.history
    }

    /// Times of parameter changes, s.
    pub fn changes(&self) -> &[f64] {
        &self.changes
    }

    /// Relative equilibria: of the current parameters at a constant rate, of the rig frozen at
    /// [`LiveSim::equilibria_rate`] when Ω varies.
    pub fn equilibria(&self) -> &[Equilibrium] {
        &self.equilibria
    }

    /// The Ω, rad/s, the equilibria are those of when the drive is not constant (they are found
    /// again once Ω has moved by [`EQUILIBRIA_RATE_STEP`]); `None` for a constant rate.
    pub fn equilibria_rate(&self) -> Option<f64> {
        (!self.model.has_constant_rate()).then_some(self.frozen_rate)
    }

    /// The current segment.
    pub fn segment(&self) -> Segment {
        self.segment
    }

    /// Finds the equilibria again: for a constant rate when `force`d (new parameters), for a
    /// varying drive also when Ω has moved by [`EQUILIBRIA_RATE_STEP`] since.
    fn refresh_equilibria(&mut self, force: bool) {
        let omega = self.pose.pole_rate;
        if self.model.has_constant_rate() {
            if force {
                self.frozen = self.model.clone();
                self.frozen_rate = omega;
                self.equilibria = find_all(&self.frozen);
            }
        } else if force || (omega - self.frozen_rate).abs() >= EQUILIBRIA_RATE_STEP {
            self.frozen = self.model.frozen_at(omega);
            self.frozen_rate = omega;
            self.equilibria = find_all(&self.frozen);
        }
    }

    /// Moves the shown time forward by `dt` (s of simulated time). The integrator steps on its
    /// own schedule; the history's samples and the shown pose are read from its dense output.
    pub fn advance_by(&mut self, dt: f64) -> Result<(), SolveError> {
        if !(dt > 0.0) {
            return Ok(());
        }
        let target = self.pose.t + dt;
        loop {
            // The sample index counts on (k · (1/120) is inexact: never re-derived from t).
            let ts = self.next_sample as f64 * HISTORY_DT;
            if ts > target {
                break;
            }
            self.next_sample += 1;
            if ts < self.pose.t {
                // A sample time already passed (a solver restarted after it): skip it.
                continue;
            }
            let pose = self.solver.sample_at(ts)?;
            let ghost = match self.ghost.as_mut() {
                Some(g) => Some(g.sample_at(ts)?),
                None => None,
            };
            self.note_contact();
            self.record(&pose, ghost.as_ref());
        }
        self.pose = self.solver.sample_at(target)?;
        if let Some(g) = self.ghost.as_mut() {
            self.ghost_pose = Some(g.sample_at(target)?);
        }
        self.note_contact();
        self.refresh_equilibria(false);
        Ok(())
    }

    /// Records the sample at `p`, with the ghost at `ghost` (the same time) if one runs.
    fn record(&mut self, p: &Sample, ghost: Option<&Sample>) {
        let ghost_distance = ghost.map(|g| {
            let (gs, a) = (g.state.to_array(), p.state.to_array());
            (0..4).map(|k| (gs[k] - a[k]).powi(2)).sum::<f64>().sqrt()
        });
        self.history.push_back(HistorySample { sample: *p, ghost_distance });
        while self.history.len() > (HISTORY_SECS / HISTORY_DT) as usize {
            self.history.pop_front();
        }
    }

    /// Changes the parameters at once, keeping the state and the pole's angle (and a free pole's
    /// rate; a prescribed drive's rate is its own Ω(t)); a new segment starts here. With dry
    /// friction the run goes on in the contact mode the state is consistent with under the new
    /// parameters.
    pub fn set_params(&mut self, params: ModelParams) -> Result<(), ViewerError> {
        let model = params.validate()?;
        let mut solver = live(&model, &Start::of(&self.pose), self.options)?;
        let t = self.pose.t;
        let pose = solver.sample_at(t)?;
        let ghost = match self.ghost_pose {
            Some(g) => Some(live(&model, &Start::of(&g), self.options)?),
            None => None,
        };
        self.params = params;
        self.model = model;
        self.solver = solver;
        self.pose = pose;
        self.ghost = ghost;
        self.refresh_equilibria(true);
        self.segment = Start::of(&pose);
        self.changes.push(t);
        self.note_contact();
        Ok(())
    }

    /// Starts again from this run's start at t = 0 (history cleared).
    pub fn restart(&mut self) {
        self.reset(self.start);
    }

    /// Starts again from `start` at t = 0 (history cleared); `start` becomes this run's start.
    pub fn reset(&mut self, start: State) {
        let segment = Start::at_zero(&self.model, start);
        // The model was valid when the simulation started with it, so only a non-finite start
        // can fail; keep the old run then.
        let Ok(mut solver) = live(&self.model, &segment, self.options) else { return };
        let Ok(pose) = solver.sample_at(0.0) else { return };
        self.solver = solver;
        self.pose = pose;
        self.start = start;
        self.history.clear();
        self.changes.clear();
        self.segment = segment;
        if self.ghost.is_some() {
            self.enable_ghost(GHOST_OFFSET);
        }
        self.refresh_equilibria(true);
        self.rest_since = None;
        self.note_contact();
        let ghost = self.ghost_pose;
        self.record(&pose, ghost.as_ref());
        self.next_sample = 1;
    }

    /// Starts a ghost pendulum `offset` rad away (in θ₁) from the current state.
    pub fn enable_ghost(&mut self, offset: f64) {
        let mut g = Start::of(&self.pose);
        g.state.theta1 += offset;
        self.ghost = live(&self.model, &g, self.options).ok();
        self.ghost_pose = self.ghost.as_mut().and_then(|run| run.sample_at(g.t).ok());
        if self.ghost_pose.is_none() {
            self.ghost = None;
        }
    }

    /// Stops the ghost.
    pub fn disable_ghost(&mut self) {
        self.ghost = None;
        self.ghost_pose = None;
    }

    /// Whether a ghost runs.
    pub fn has_ghost(&self) -> bool {
        self.ghost.is_some()
    }

    /// The current setup as a scenario: the parameters, the segment's start, the integrator, and
    /// `t_end` = the time run since the segment began. Run from t = 0, it reproduces the segment:
    /// a prescribed drive is shifted in time by the segment's start, a free pole starts at the
    /// segment's Ω.
    pub fn to_scenario(&self, name: &str, base: &Scenario) -> Result<Scenario, KeyError> {
        let mut s = base.clone();
        s.name = name.to_string();
        s.params = self.params.clone();
        s.initial = self.segment.state;
        s.spec.solver = self.options;
        let run = self.pose.t - self.segment.t;
        s.spec.t_end = if run > 0.0 { run } else { base.spec.t_end };
        s.spec.dt_out = s.spec.dt_out.min(s.spec.t_end);
        crate::drive::from_segment_start(&s, self.segment.t, self.segment.pole_rate)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use rotpend_core::model::{Damping, PoleDrive, StickSlip, WithPole};
    use rotpend_core::ode::Solver;
    use rotpend_scenario::{Preset, Source, load};

    /// Agreement of the live run with the batch run (`rotpend run`'s integration): the same
    /// steps are taken but the last, which the batch clips to its end, so only the dense
    /// output's rounding and that last step's error differ.
    const SAME_RUN: f64 = 1e-10;
    /// Agreement of a saved segment run again from its file with the live run: the file's
    /// numbers round-trip exactly, but the restarted solver chooses its own first step.
    const RERUN: f64 = 1e-8;

    fn preset(n: u8) -> Scenario {
        load(&Source::Preset(Preset::get(n).unwrap()), &[]).unwrap()
    }

    fn named(name: &str) -> Scenario {
        load(&Source::preset(name).unwrap(), &[]).unwrap()
    }

    /// Advances `live` to `t_end` by uneven frame times, as a real window produces.
    fn run_frames(live: &mut LiveSim, t_end: f64) {
        let mut k = 0usize;
        while live.t() < t_end {
            let dt: f64 = [1.0 / 60.0, 1.0 / 57.0, 1.0 / 90.0, 1.0 / 30.0][k % 4];
            live.advance_by(dt.min(t_end - live.t())).unwrap();
            k += 1;
        }
    }

    /// The last sample of `rotpend run`'s integration of `s` to `t_end`.
    fn batch_end(s: &Scenario, model: &Model, t_end: f64) -> Sample {
        let spec = rotpend_core::simulate::RunSpec { t_end, dt_out: t_end, solver: s.spec.solver };
        rotpend_core::simulate::simulate(model, s.initial, &spec, |_| Ok::<(), ()>(())).unwrap().last
    }

    #[test]
    fn stepping_a_varying_drive_by_wall_time_equals_the_batch_run_with_the_pole() {
        // A free pole under a DC motor, and a smooth ramp of Ω.
        for name in ["motor", "spin-up"] {
            let s = named(name);
            let mut live = LiveSim::new(&s).unwrap();
            run_frames(&mut live, 6.0);
            let end = batch_end(&s, live.model(), live.t());
            let p = live.pose();
            let got =
                [p.state.theta1, p.state.theta2, p.state.theta1_dot, p.state.theta2_dot, p.pole_angle, p.pole_rate];
            let want = [
                end.state.theta1,
                end.state.theta2,
                end.state.theta1_dot,
                end.state.theta2_dot,
                end.pole_angle,
                end.pole_rate,
            ];
            for i in 0..6 {
                assert!((got[i] - want[i]).abs() < SAME_RUN, "{name}, component {i}: {} vs {}", got[i], want[i]);
            }
            // The pole really moved: the motor spins it up from rest, the ramp from 0.
            assert!(p.pole_rate > 1.0 && p.pole_angle > 1.0, "{name}: Ω = {}, φ = {}", p.pole_rate, p.pole_angle);
            let h = live.history().back().unwrap();
            assert_eq!(
                (h.pole_rate, h.motor_torque),
                (p.pole_rate, live.model().drive_torque(h.t, &h.state, h.pole_rate))
            );
            assert_eq!(live.jacobi(), None, "{name}: h means nothing when Ω varies");
        }
    }

    #[test]
    fn a_free_pole_without_torque_keeps_its_angular_momentum() {
        // docs/physics.md §10: dL_z/dt = τ = 0, with no friction in the free-pole example.
        /// Relative drift of L_z allowed over 5 s at the example's tolerances.
        const LZ_DRIFT: f64 = 1e-6;
        let mut live = LiveSim::new(&named("free-pole")).unwrap();
        let l0 = live.angular_momentum();
        run_frames(&mut live, 5.0);
        let rates: Vec<f64> = live.history().iter().map(|h| h.pole_rate).collect();
        let spread = rates.iter().cloned().fold(f64::MIN, f64::max) - rates.iter().cloned().fold(f64::MAX, f64::min);
        assert!(spread > 0.1, "the swinging links change Ω (figure-skater effect): spread {spread}");
        for h in live.history() {
            assert!(
                (h.angular_momentum - l0).abs() < LZ_DRIFT * l0.abs(),
                "L_z at {}: {} vs {l0}",
                h.t,
                h.angular_momentum
            );
        }
    }

    #[test]
    fn a_saved_varying_drive_reloads_to_the_same_drive_and_reproduces_the_segment() {
        for name in ["motor", "spin-up"] {
            let base = named(name);
            let mut live = LiveSim::new(&base).unwrap();
            run_frames(&mut live, 1.3);
            // A change mid-run starts the segment the file must reproduce from its t = 0.
            let mut p = live.params().clone();
            p.hub_offset = 0.2;
            live.set_params(p).unwrap();
            let segment = live.segment();
            run_frames(&mut live, 3.0);
            let saved = live.to_scenario("saved", &base).unwrap();
            let dir = std::env::temp_dir().join(format!("rotpend-viewer-drive-{name}-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let path = dir.join("saved.toml");
            let status = crate::files::save(&live, &base, &path);
            assert!(status.starts_with("saved"), "{status}");
            let text = std::fs::read_to_string(&path).unwrap();
            let loaded = load(&Source::File(&path), &[]).unwrap();
            std::fs::remove_dir_all(&dir).unwrap();
            assert!(text.contains("[model.pole]"), "{text}");
            assert_eq!(loaded.params, saved.params, "{name}");
            assert_eq!(loaded.params.hub_offset, 0.2);
            match (&loaded.params.drive, &live.params().drive) {
                (PoleDrive::Free { inertia: a, torque: ta }, PoleDrive::Free { inertia: b, torque: tb }) => {
                    assert_eq!((a, ta), (b, tb));
                    assert_eq!(loaded.params.pole_rate, segment.pole_rate, "a free pole restarts at the segment's Ω");
                }
                (PoleDrive::Profile(_), PoleDrive::Profile(_)) => {}
                other => panic!("{name}: the drive changed kind: {other:?}"),
            }
            let model = loaded.params.validate().unwrap();
            let system = WithPole(model);
            let y0 = system.initial(&loaded.initial);
            let y = Solver::new(system, 0.0, y0, f64::INFINITY, loaded.spec.solver)
                .unwrap()
                .advance_to(loaded.spec.t_end)
                .unwrap();
            let p = live.pose();
            let got = [p.state.theta1, p.state.theta2, p.state.theta1_dot, p.state.theta2_dot];
            for i in 0..4 {
                assert!((got[i] - y[i]).abs() < RERUN, "{name}, component {i}: {} vs {}", got[i], y[i]);
            }
            assert!((p.pole_rate - y[5]).abs() < RERUN, "{name}: Ω {} vs {}", p.pole_rate, y[5]);
            assert!((p.pole_angle - segment.pole_angle - y[4]).abs() < RERUN, "{name}: φ");
        }
    }

    #[test]
    fn stepping_by_wall_time_equals_the_batch_run() {
        let s = preset(3);
        let mut live = LiveSim::new(&s).unwrap();
        // Uneven frame times, as a real window produces.
        let mut k = 0u32;
        while live.t() < 5.0 {
            let dt: f64 = [1.0 / 60.0, 1.0 / 57.0, 1.0 / 90.0, 1.0 / 30.0][k as usize % 4];
            live.advance_by(dt.min(5.0 - live.t())).unwrap();
            k += 1;
        }
        let (a, y) = (live.state().to_array(), batch_end(&s, live.model(), live.t()).state.to_array());
        for i in 0..4 {
            assert!((a[i] - y[i]).abs() < SAME_RUN, "component {i}: {} vs {}", a[i], y[i]);
        }
        assert!(live.history().len() > 500);
    }

    #[test]
    fn a_parameter_change_keeps_the_state_and_changes_the_accelerations() {
        let mut live = LiveSim::new(&preset(3)).unwrap();
        live.advance_by(1.3).unwrap();
        let before = live.state();
        let acc_before = live.model().accelerations(&before);
        let mut p = live.params().clone();
        p.pole_rate = 2.0 * std::f64::consts::PI;
        p.damping = Damping::Joint { c1: 0.5, c2: 0.5 };
        live.set_params(p.clone()).unwrap();
        assert_eq!(live.state(), before);
        let acc_after = live.model().accelerations(&live.state());
        assert!((acc_after[0] - acc_before[0]).abs() > 1e-3);
        assert_eq!(live.changes(), &[1.3]);
        // And it keeps running from there.
        live.advance_by(0.5).unwrap();
        assert!((live.t() - 1.8).abs() < 1e-12);
        assert!(live.set_params(ModelParams { g: -1.0, ..p }).is_err());
        assert!((live.t() - 1.8).abs() < 1e-12, "a refused change leaves the run alone");
    }

    #[test]
    fn the_status_says_how_the_pendulum_stands() {
        let mut live = LiveSim::new(&preset(4)).unwrap();
        assert!(live.motion_text().starts_with("moving"), "{}", live.motion_text());
        // Damped preset 4 settles on the tilted stable equilibrium well within 40 s.
        live.advance_by(40.0).unwrap();
        let text = live.motion_text();
        assert!(text.contains("stable equilibrium (0.6862, 0.8516)"), "{text}");
        assert_eq!(live.end_state().motion, Motion::AtRest, "{text}");
    }

    #[test]
    fn history_sampling_terminates_on_inexact_grid_times() {
        // Regression: k · (1/120) is not exactly representable, and re-deriving the next sample
        // index from the time once sampled the same point forever.
        let mut live = LiveSim::new(&preset(3)).unwrap();
        live.advance_by(10.0).unwrap();
        assert_eq!(live.history().len(), 1201);
        let ts: Vec<f64> = live.history().iter().map(|h| h.t).collect();
        assert!(ts.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn the_saved_scenario_reproduces_the_run() {
        let base = preset(4);
        let mut live = LiveSim::new(&base).unwrap();
        live.advance_by(0.7).unwrap();
        let mut p = live.params().clone();
        p.pole_rate = 5.0;
        live.set_params(p).unwrap();
        for _ in 0..150 {
            live.advance_by(1.0 / 60.0).unwrap();
        }
        let saved = live.to_scenario("saved", &base).unwrap();
        let dir = std::env::temp_dir().join(format!("rotpend-viewer-save-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("saved.toml");
        std::fs::write(&path, saved.to_toml().unwrap()).unwrap();
        let loaded = load(&Source::File(&path), &[]).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(loaded.params.pole_rate, 5.0);
        let model = loaded.params.validate().unwrap();
        let report =
            rotpend_core::simulate::simulate(&model, loaded.initial, &loaded.spec, |_| Ok::<_, ()>(())).unwrap();
        let (a, b) = (report.last.state.to_array(), live.state().to_array());
        for i in 0..4 {
            assert!((a[i] - b[i]).abs() < 1e-8, "component {i}: {} vs {}", a[i], b[i]);
        }
    }

    #[test]
    fn a_restart_returns_to_the_last_start() {
        let mut live = LiveSim::new(&preset(3)).unwrap();
        let first = live.start();
        live.advance_by(0.5).unwrap();
        live.restart();
        assert_eq!((live.t(), live.state()), (0.0, first));
        let other = State { theta1: 0.2, ..first };
        live.reset(other);
        live.advance_by(0.5).unwrap();
        live.restart();
        assert_eq!((live.t(), live.state(), live.start()), (0.0, other, other));
    }

    /// `s` with dry friction `mu` (N·m) in the hinges, set through the scenario keys, starting
    /// from `start`.
    fn with_dry_friction(mut s: Scenario, mu: [f64; 2], start: State) -> Scenario {
        s.set_number("model.dry_friction.hinge1", mu[0]).unwrap();
        s.set_number("model.dry_friction.hinge2", mu[1]).unwrap();
        s.initial = start;
        s
    }

    /// At rest off equilibrium: θ = (1.2, 0.4) rad.
    const OFF_EQUILIBRIUM: State = State { theta1: 1.2, theta2: 0.4, theta1_dot: 0.0, theta2_dot: 0.0 };

    #[test]
    fn at_rest_off_equilibrium_with_large_dry_friction_it_stays_exactly_still() {
        // A constant rate (the links alone) and a ramp of Ω with its corners (links and pole):
        // friction of 200 N·m holds the links against gravity and the pole's spin in both.
        for name in ["report-03", "spin-up"] {
            let s = with_dry_friction(named(name), [200.0, 200.0], OFF_EQUILIBRIUM);
            let mut live = LiveSim::new(&s).unwrap();
            assert!(live.model().has_dry_friction());
            assert!(live.contact().unwrap().all_stuck(), "{name}: {:?}", live.contact());
            // A ghost beside it is held too: its distance stays the offset it started with.
            live.enable_ghost(GHOST_OFFSET);
            run_frames(&mut live, 12.0);
            let ghost = State { theta1: OFF_EQUILIBRIUM.theta1 + GHOST_OFFSET, ..OFF_EQUILIBRIUM };
            assert_eq!(live.ghost_state(), Some(ghost), "{name}");
            let d = live.history().back().unwrap().ghost_distance.unwrap();
            assert!((d - GHOST_OFFSET).abs() < 1e-15, "{name}: ghost distance {d}");
            assert!(live.history().len() > 1000);
            for h in live.history() {
                assert_eq!(h.state, OFF_EQUILIBRIUM, "{name}, t = {}: it moved", h.t);
                assert_eq!(h.stuck, [true, true], "{name}, t = {}", h.t);
            }
            assert_eq!(live.state(), OFF_EQUILIBRIUM, "{name}: bit-identical, rates exactly 0");
            assert_eq!(live.at_rest_since(), Some(0.0), "{name}");
            let text = live.contact_text().unwrap();
            assert_eq!(text, "hinge 1 stuck, hinge 2 stuck: at rest (stuck) since t = 0.000 s", "{name}");
            if name == "spin-up" {
                // The pole still turns under the held links.
                assert!(live.pole_rate() > 1.0 && live.pole_angle() > 1.0, "{name}: Ω = {}", live.pole_rate());
            }
        }
    }

    #[test]
    fn a_swing_with_dry_friction_comes_to_rest_and_stays() {
        let s = with_dry_friction(preset(3), [1.5, 0.8], OFF_EQUILIBRIUM);
        let mut live = LiveSim::new(&s).unwrap();
        assert_eq!(live.contact_text().unwrap(), "hinge 1 slipping, hinge 2 slipping", "released off equilibrium");
        let mut rest = None;
        let mut frames = 0usize;
        while live.t() < 60.0 {
            live.advance_by([1.0 / 60.0, 1.0 / 57.0, 1.0 / 90.0, 1.0 / 30.0][frames % 4]).unwrap();
            frames += 1;
            if let Some(t) = live.at_rest_since() {
                rest = Some((t, live.t()));
                break;
            }
        }
        let (since, seen) = rest.expect("the swing stops within 60 s");
        assert!(since > 0.5 && since <= seen, "at rest since {since} s, seen at {seen} s");
        assert!(live.history().iter().any(|h| h.state.theta1_dot != 0.0 && h.stuck != [true, true]), "it swung");
        let held = live.state();
        assert_eq!((held.theta1_dot, held.theta2_dot), (0.0, 0.0));
        // And it stays: exactly, for many more uneven frames.
        for k in 0..600 {
            live.advance_by([1.0 / 60.0, 1.0 / 57.0, 1.0 / 90.0, 1.0 / 30.0][k % 4]).unwrap();
            assert_eq!(live.state(), held, "t = {}", live.t());
            assert_eq!(live.at_rest_since(), Some(since));
        }
        let after: Vec<&HistorySample> = live.history().iter().filter(|h| h.t >= since).collect();
        assert!(after.len() > 100);
        assert!(after.iter().all(|h| h.stuck == [true, true] && h.state == held));
        assert!(live.contact_text().unwrap().ends_with(&format!("since t = {since:.3} s")));
    }

    #[test]
    fn stepping_dry_friction_by_wall_time_equals_a_direct_stick_slip_run() {
        /// The same steps and switches are taken; only the dense output's rounding differs.
        const SAME_STICK_SLIP: f64 = 1e-9;
        // The links alone at a constant rate, and the links with the pole on a ramp (corners).
        for name in ["report-03", "spin-up"] {
            let s = with_dry_friction(named(name), [0.6, 0.3], OFF_EQUILIBRIUM);
            let mut live = LiveSim::new(&s).unwrap();
            run_frames(&mut live, 8.0);
            let model = live.model().clone();
            let (y, contact, switches) = if model.has_constant_rate() {
                let mut run =
                    StickSlip::new(model, 0.0, s.initial.to_array(), f64::INFINITY, s.spec.solver, &[]).unwrap();
                let y = run.advance_to(live.t()).unwrap();
                (y.to_vec(), run.contact(), run.switches().len())
            } else {
                let corners = match model.drive() {
                    PoleDrive::Profile(p) => p.corners(),
                    _ => Vec::new(),
                };
                assert!(!corners.is_empty(), "{name}: a ramp has corners");
                let system = WithPole(model);
                let y0 = system.initial(&s.initial);
                let mut run = StickSlip::new(system, 0.0, y0, f64::INFINITY, s.spec.solver, &corners).unwrap();
                let y = run.advance_to(live.t()).unwrap();
                (y.to_vec(), run.contact(), run.switches().len())
            };
            assert!(switches > 2, "{name}: the run sticks and slips ({switches} modes)");
            assert_eq!(live.contact(), Some(contact), "{name}");
            let p = live.pose();
            let mut got = p.state.to_array().to_vec();
            if y.len() == 6 {
                got.push(p.pole_angle);
            }
            for i in 0..got.len() {
                assert!((got[i] - y[i]).abs() < SAME_STICK_SLIP, "{name}, component {i}: {} vs {}", got[i], y[i]);
            }
        }
    }

    #[test]
    fn a_dry_friction_change_keeps_the_state_and_picks_the_contact_there() {
        let s = with_dry_friction(preset(3), [1.5, 0.8], OFF_EQUILIBRIUM);
        let mut live = LiveSim::new(&s).unwrap();
        run_frames(&mut live, 0.4);
        let before = live.state();
        assert!(before.theta1_dot != 0.0);
        // Raising μ while it moves keeps the state; a slipping hinge keeps slipping.
        let mut p = live.params().clone();
        p.dry_friction.hinge1 = 3.0;
        live.set_params(p).unwrap();
        assert_eq!(live.state(), before);
        assert!(!live.contact().unwrap().is_stuck(0));
        // Without friction the plain solver takes over, from the same state.
        let mut p = live.params().clone();
        p.dry_friction = Default::default();
        live.set_params(p).unwrap();
        assert_eq!((live.state(), live.contact()), (before, None));
        assert_eq!(live.contact_text(), None);
        run_frames(&mut live, 1.0);
        assert!(live.history().iter().all(|h| h.stuck == [false, false]));
    }

    #[test]
    fn the_ghost_starts_close_and_drifts() {
        let mut live = LiveSim::new(&preset(9)).unwrap();
        live.advance_by(0.3).unwrap();
        live.enable_ghost(GHOST_OFFSET);
        live.advance_by(10.0).unwrap();
        let d = live.history().back().unwrap().ghost_distance.unwrap();
        assert!(d > 1e-8, "chaos separates them: {d}");
    }
}
