//! The live simulation behind the viewer. It owns no GUI types: the window only asks it to move
//! to a time and reads states, energies and history from it.
//!
//! The integrator steps on its own schedule (never shortened for frames); the state shown at a
//! frame is read from the dense output at the frame's time, so a slow frame never makes the
//! physics coarser.

use std::collections::VecDeque;

use rotpend_core::analysis::end_state::{EndState, Motion, classify_end};
use rotpend_core::analysis::equilibria::{Equilibrium, find_all};
use rotpend_core::model::{Energies, Model, ModelParams, ParamError, State};
use rotpend_core::ode::{SolveError, Solver, SolverOptions};
use rotpend_scenario::Scenario;

use crate::error::ViewerError;

/// Interval of the plotted history, s of simulated time.
pub const HISTORY_DT: f64 = 1.0 / 120.0;
/// Length of the plotted history, s.
pub const HISTORY_SECS: f64 = 60.0;
/// Default separation of the ghost pendulum, rad.
pub const GHOST_OFFSET: f64 = 1e-9;

/// One plotted sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistorySample {
    /// s.
    pub t: f64,
    /// The state.
    pub state: State,
    /// J.
    pub energies: Energies,
    /// Distance of the ghost in state space, if a ghost runs.
    pub ghost_distance: Option<f64>,
}

/// Where the current run started: what a saved scenario reproduces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Time the segment began, s.
    pub t0: f64,
    /// State at `t0`.
    pub start: State,
}

/// The simulation.
pub struct LiveSim {
    params: ModelParams,
    model: Model,
    options: SolverOptions,
    solver: Solver<Model, 4>,
    ghost: Option<Solver<Model, 4>>,
    t: f64,
    state: State,
    /// The state at t = 0 of this run: where a reset returns to.
    start: State,
    ghost_state: Option<State>,
    segment: Segment,
    history: VecDeque<HistorySample>,
    next_sample: u64,
    changes: Vec<f64>,
    equilibria: Vec<Equilibrium>,
}

impl LiveSim {
    /// A simulation of `scenario`'s model and start, with its integrator.
    pub fn new(scenario: &Scenario) -> Result<Self, ViewerError> {
        let model = scenario.params.validate()?;
        let options = scenario.spec.solver;
        let solver = Solver::new(model, 0.0, scenario.initial.to_array(), f64::INFINITY, options)?;
        let mut sim = Self {
            params: scenario.params,
            model,
            options,
            solver,
            ghost: None,
            t: 0.0,
            state: scenario.initial,
            start: scenario.initial,
            ghost_state: None,
            segment: Segment { t0: 0.0, start: scenario.initial },
            history: VecDeque::new(),
            next_sample: 0,
            changes: Vec::new(),
            equilibria: find_all(&model),
        };
        sim.record(0.0, scenario.initial);
        sim.next_sample = 1;
        Ok(sim)
    }

    /// Current time, s.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The state at t = 0 of this run, where [`LiveSim::restart`] returns to.
    pub fn start(&self) -> State {
        self.start
    }

    /// The ghost's state, if a ghost runs.
    pub fn ghost_state(&self) -> Option<State> {
        self.ghost_state
    }

    /// How the pendulum stands now, by the core's end-state classifier.
    pub fn end_state(&self) -> EndState {
        classify_end(self.model(), &self.state())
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
                format!("{how} the {} equilibrium ({:.4}, {:.4}) rad", eq.kind.name(), eq.theta1, eq.theta2)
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

    /// Energies of the current state.
    pub fn energies(&self) -> Energies {
        self.model.energies(&self.state)
    }

    /// The plotted history, oldest first.
    pub fn history(&self) -> &VecDeque<HistorySample> {
        &self.history
    }

    /// Times of parameter changes, s.
    pub fn changes(&self) -> &[f64] {
        &self.changes
    }

    /// Relative equilibria of the current parameters.
    pub fn equilibria(&self) -> &[Equilibrium] {
        &self.equilibria
    }

    /// The current segment.
    pub fn segment(&self) -> Segment {
        self.segment
    }

    /// Moves the shown time forward by `dt` (s of simulated time).
    pub fn advance_by(&mut self, dt: f64) -> Result<(), SolveError> {
        if !(dt > 0.0) {
            return Ok(());
        }
        let target = self.t + dt;
        while self.solver.t() < target {
            // Samples left in the current step, before it is replaced by the next.
            self.sample_through(self.solver.t())?;
            self.solver.step()?;
        }
        self.sample_through(target)?;
        self.state = State::from_array(&self.solver.interpolate(target)?);
        if let Some(g) = self.ghost.as_mut() {
            self.ghost_state = Some(State::from_array(&g.advance_to(target)?));
        }
        self.t = target;
        Ok(())
    }

    /// Records history samples on the grid up to `t_end` (inside the solver's last step).
    fn sample_through(&mut self, t_end: f64) -> Result<(), SolveError> {
        loop {
            let ts = self.next_sample as f64 * HISTORY_DT;
            if ts > t_end || ts < self.solver.t_prev() {
                if ts < self.solver.t_prev() {
                    // Past samples of an earlier step (after a restart): skip ahead.
                    self.next_sample += 1;
                    continue;
                }
                return Ok(());
            }
            let s = State::from_array(&self.solver.interpolate(ts)?);
            self.record(ts, s);
            self.next_sample += 1;
        }
    }

    fn record(&mut self, t: f64, s: State) {
        let ghost_distance = self.ghost.as_ref().map(|g| {
            let gs = g.y();
            let a = s.to_array();
            (0..4).map(|k| (gs[k] - a[k]).powi(2)).sum::<f64>().sqrt()
        });
        self.history.push_back(HistorySample { t, state: s, energies: self.model.energies(&s), ghost_distance });
        while self.history.len() > (HISTORY_SECS / HISTORY_DT) as usize {
            self.history.pop_front();
        }
    }

    /// Changes the parameters at once, keeping the state; a new segment starts here.
    pub fn set_params(&mut self, params: ModelParams) -> Result<(), ParamError> {
        let model = params.validate()?;
        self.params = params;
        self.model = model;
        self.equilibria = find_all(&model);
        self.solver.modify_system(|m| *m = model);
        // modify_system restarts at the solver's time; restart at the shown time instead.
        self.solver.restart(self.t, self.state.to_array());
        if let (Some(g), Some(gs)) = (self.ghost.as_mut(), self.ghost_state) {
            g.modify_system(|m| *m = model);
            g.restart(self.t, gs.to_array());
        }
        self.segment = Segment { t0: self.t, start: self.state };
        self.changes.push(self.t);
        Ok(())
    }

    /// Starts again from this run's start at t = 0 (history cleared).
    pub fn restart(&mut self) {
        self.reset(self.start);
    }

    /// Starts again from `start` at t = 0 (history cleared); `start` becomes this run's start.
    pub fn reset(&mut self, start: State) {
        self.t = 0.0;
        self.state = start;
        self.start = start;
        self.solver.restart(0.0, start.to_array());
        self.history.clear();
        self.changes.clear();
        self.segment = Segment { t0: 0.0, start };
        if self.ghost.is_some() {
            self.enable_ghost(GHOST_OFFSET);
        }
        self.record(0.0, start);
        self.next_sample = 1;
    }

    /// Starts a ghost pendulum `offset` rad away (in θ₁) from the current state.
    pub fn enable_ghost(&mut self, offset: f64) {
        let mut g = self.state;
        g.theta1 += offset;
        self.ghost = Solver::new(self.model, self.t, g.to_array(), f64::INFINITY, self.options).ok();
        self.ghost_state = Some(g);
    }

    /// Stops the ghost.
    pub fn disable_ghost(&mut self) {
        self.ghost = None;
        self.ghost_state = None;
    }

    /// Whether a ghost runs.
    pub fn has_ghost(&self) -> bool {
        self.ghost.is_some()
    }

    /// The current setup as a scenario: the parameters, the segment's start, the integrator, and
    /// `t_end` = the time run since the segment began.
    pub fn to_scenario(&self, name: &str, base: &Scenario) -> Scenario {
        let mut s = base.clone();
        s.name = name.to_string();
        s.params = self.params;
        s.initial = self.segment.start;
        s.spec.solver = self.options;
        let run = self.t - self.segment.t0;
        s.spec.t_end = if run > 0.0 { run } else { base.spec.t_end };
        s.spec.dt_out = s.spec.dt_out.min(s.spec.t_end);
        s
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use rotpend_core::model::Damping;
    use rotpend_scenario::{Preset, Source, load};

    fn preset(n: u8) -> Scenario {
        load(&Source::Preset(Preset::get(n).unwrap()), &[]).unwrap()
    }

    #[test]
    fn stepping_by_wall_time_equals_a_direct_run() {
        let s = preset(3);
        let mut live = LiveSim::new(&s).unwrap();
        // Uneven frame times, as a real window produces.
        let mut k = 0u32;
        while live.t() < 5.0 {
            let dt: f64 = [1.0 / 60.0, 1.0 / 57.0, 1.0 / 90.0, 1.0 / 30.0][k as usize % 4];
            live.advance_by(dt.min(5.0 - live.t())).unwrap();
            k += 1;
        }
        let mut direct = Solver::new(*live.model(), 0.0, s.initial.to_array(), f64::INFINITY, s.spec.solver).unwrap();
        let y = direct.advance_to(live.t()).unwrap();
        let a = live.state().to_array();
        for i in 0..4 {
            assert!((a[i] - y[i]).abs() < 1e-12, "component {i}: {} vs {}", a[i], y[i]);
        }
        assert!(live.history().len() > 500);
    }

    #[test]
    fn a_parameter_change_keeps_the_state_and_changes_the_accelerations() {
        let mut live = LiveSim::new(&preset(3)).unwrap();
        live.advance_by(1.3).unwrap();
        let before = live.state();
        let acc_before = live.model().accelerations(&before);
        let mut p = *live.params();
        p.pole_rate = 2.0 * std::f64::consts::PI;
        p.damping = Damping::Joint { c1: 0.5, c2: 0.5 };
        live.set_params(p).unwrap();
        assert_eq!(live.state(), before);
        let acc_after = live.model().accelerations(&live.state());
        assert!((acc_after[0] - acc_before[0]).abs() > 1e-3);
        assert_eq!(live.changes(), &[1.3]);
        // And it keeps running from there.
        live.advance_by(0.5).unwrap();
        assert!((live.t() - 1.8).abs() < 1e-12);
        assert!(live.set_params(ModelParams { g: -1.0, ..p }).is_err());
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
        let mut p = *live.params();
        p.pole_rate = 5.0;
        live.set_params(p).unwrap();
        for _ in 0..150 {
            live.advance_by(1.0 / 60.0).unwrap();
        }
        let saved = live.to_scenario("saved", &base);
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
