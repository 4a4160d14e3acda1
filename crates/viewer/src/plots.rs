//! The right panel: linked live plots with a time cursor, parameter changes marked: the angles,
//! the rates, the energies, the pole (Ω, τ and L_z, shown for every drive: at a constant rate τ
//! is the motor's torque that holds it), the ghost's distance when one runs, and a phase portrait.
//! With dry friction the rates plot shades the intervals where each hinge stuck.

use std::collections::VecDeque;

use eframe::egui::{self, Color32, Stroke};
use egui_plot::{Legend, Line, LineStyle, Plot, PlotPoints, Points, Polygon, VLine};
use rotpend_core::analysis::equilibria::{Equilibrium, EquilibriumKind};
use rotpend_core::model::State;

use crate::action::Action;
use crate::simulation::{HistorySample, LiveSim};

/// Which pair the phase portrait shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Phase {
    /// θ₂ against θ̇₂.
    #[default]
    Link2,
    /// θ₁ against θ̇₁.
    Link1,
    /// θ₂ against θ₁.
    Angles,
}

/// Plot settings.
#[derive(Default)]
pub struct Plots {
    phase: Phase,
}

/// Most points drawn per curve.
const MAX_POINTS: usize = 300;

const C1: Color32 = Color32::from_rgb(31, 119, 180);
const C2: Color32 = Color32::from_rgb(255, 127, 14);
const C3: Color32 = Color32::from_rgb(44, 160, 44);
const C4: Color32 = Color32::from_rgb(214, 39, 40);

/// Shading of the intervals where hinge 1 and hinge 2 stuck (translucent, so both read where
/// they overlap), and the colour of their edges and legend marks.
const STUCK_SHADE: [Color32; 2] =
    [Color32::from_rgba_unmultiplied_const(220, 50, 32, 48), Color32::from_rgba_unmultiplied_const(110, 70, 200, 48)];
const STUCK_EDGE: [Color32; 2] = [Color32::from_rgb(220, 50, 32), Color32::from_rgb(110, 70, 200)];

/// The intervals `[from, to]` of simulated time, s, in which hinge `k` stuck: from the first
/// stuck sample of a run to the first sample after it that slips (or the last sample).
pub fn stuck_intervals(h: &VecDeque<HistorySample>, k: usize) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    let mut from: Option<f64> = None;
    for s in h {
        match (s.stuck[k], from) {
            (true, None) => from = Some(s.t),
            (false, Some(a)) => {
                out.push([a, s.t]);
                from = None;
            }
            _ => {}
        }
    }
    if let (Some(a), Some(last)) = (from, h.back()) {
        out.push([a, last.t]);
    }
    out
}

/// Shades the stuck intervals of both hinges over the rates' range `[lo, hi]`.
fn shade_stuck(p: &mut egui_plot::PlotUi, h: &VecDeque<HistorySample>, [lo, hi]: [f64; 2]) {
    for (k, name) in [(0, "hinge 1 stuck"), (1, "hinge 2 stuck")] {
        for [a, b] in stuck_intervals(h, k) {
            let corners = vec![[a, lo], [b, lo], [b, hi], [a, hi]];
            p.polygon(
                Polygon::new(name, PlotPoints::from(corners))
                    .fill_color(STUCK_SHADE[k])
                    .stroke(Stroke::new(0.5, STUCK_EDGE[k])),
            );
        }
    }
}

/// The range of the links' rates in the history, a little widened (±1 rad/s when they never move).
fn rate_range(h: &VecDeque<HistorySample>) -> [f64; 2] {
    let (lo, hi) = h
        .iter()
        .flat_map(|s| [s.state.theta1_dot, s.state.theta2_dot])
        .fold((0.0_f64, 0.0_f64), |(lo, hi), r| (lo.min(r), hi.max(r)));
    let pad = 0.05 * (hi - lo);
    if pad > 0.0 { [lo - pad, hi + pad] } else { [-1.0, 1.0] }
}

fn wrap(x: f64) -> f64 {
    rotpend_core::analysis::equilibria::wrap_angle(x)
}

impl Plots {
    /// Draws the plots; they change nothing else, so no action comes back.
    pub fn ui(&mut self, ui: &mut egui::Ui, sim: &LiveSim) -> Vec<Action> {
        let rows = if sim.has_ghost() { 6.0 } else { 5.0 };
        let height = ((ui.available_height() - 40.0) / rows).max(80.0);
        time_plots(ui, sim, height);
        ui.horizontal(|ui| {
            ui.label("phase portrait");
            ui.radio_value(&mut self.phase, Phase::Link2, "θ₂, dθ₂/dt");
            ui.radio_value(&mut self.phase, Phase::Link1, "θ₁, dθ₁/dt");
            ui.radio_value(&mut self.phase, Phase::Angles, "θ₁, θ₂");
        });
        phase_plot(ui, sim, self.phase, height);
        Vec::new()
    }
}

/// Every `stride`-th history sample and the last: at most about MAX_POINTS per curve, so the
/// plots stay cheap however long the history.
fn stride(sim: &LiveSim) -> usize {
    (sim.history().len() / MAX_POINTS).max(1)
}

/// Angles, rates, energies and the ghost's distance against time, on one linked time axis.
fn time_plots(ui: &mut egui::Ui, sim: &LiveSim, height: f32) {
    let h = sim.history();
    let t = sim.t();
    let changes = sim.changes();
    let link = egui::Id::unique("time-axis");
    let stride = stride(sim);
    let series = |f: &dyn Fn(&HistorySample) -> f64| -> PlotPoints<'static> {
        h.iter().step_by(stride).chain(h.back()).map(|s| [s.t, f(s)]).collect::<Vec<_>>().into()
    };
    let marks = |plot_ui: &mut egui_plot::PlotUi| {
        plot_ui.vline(VLine::new("now", t).color(Color32::from_gray(90)));
        for c in changes {
            plot_ui.vline(
                VLine::new("parameter change", *c)
                    .color(Color32::from_rgb(142, 68, 173))
                    .style(LineStyle::dashed_loose()),
            );
        }
    };
    let time_plot = |id: &str| {
        Plot::new(id.to_string())
            .height(height)
            .legend(Legend::default())
            .link_axis(link, [true, false])
            .link_cursor(link, [true, false])
    };
    time_plot("angles").y_axis_label("angle (rad)").show(ui, |p| {
        p.line(Line::new("θ₁", series(&|s| s.state.theta1)).color(C1));
        p.line(Line::new("θ₂", series(&|s| s.state.theta2)).color(C2));
        marks(p);
    });
    time_plot("rates").y_axis_label("rate (rad/s)").show(ui, |p| {
        if sim.contact().is_some() {
            shade_stuck(p, h, rate_range(h));
        }
        p.line(Line::new("dθ₁/dt", series(&|s| s.state.theta1_dot)).color(C1));
        p.line(Line::new("dθ₂/dt", series(&|s| s.state.theta2_dot)).color(C2));
        marks(p);
    });
    time_plot("energies").y_axis_label("energy (J)").show(ui, |p| {
        p.line(Line::new("T", series(&|s| s.energies.kinetic)).color(C1));
        p.line(Line::new("V", series(&|s| s.energies.potential)).color(C2));
        p.line(Line::new("E", series(&|s| s.energies.energy)).color(C3));
        // h is conserved only at a constant Ω; when Ω varies it means nothing.
        if sim.model().has_constant_rate() {
            p.line(Line::new("h", series(&|s| s.energies.jacobi)).color(C4).width(2.0));
        }
        marks(p);
    });
    time_plot("pole").y_axis_label("pole").show(ui, |p| {
        p.line(Line::new("Ω (rad/s)", series(&|s| s.pole_rate)).color(C1));
        p.line(Line::new("τ (N·m)", series(&|s| s.motor_torque)).color(C2));
        p.line(Line::new("L_z (kg·m²/s)", series(&|s| s.angular_momentum)).color(C3));
        marks(p);
    });
    if sim.has_ghost() {
        time_plot("ghost").y_axis_label("log₁₀ distance to ghost").show(ui, |p| {
            let pts: Vec<[f64; 2]> = h
                .iter()
                .step_by(stride)
                .filter_map(|s| s.ghost_distance.filter(|d| *d > 0.0).map(|d| [s.t, d.log10()]))
                .collect();
            p.line(Line::new("ghost distance", PlotPoints::from(pts)).color(Color32::DARK_GRAY));
            marks(p);
        });
    }
}

/// The orbit in the chosen phase plane, the current point and the equilibria.
fn phase_plot(ui: &mut egui::Ui, sim: &LiveSim, phase: Phase, height: f32) {
    let pick = |s: &State| match phase {
        Phase::Link2 => [wrap(s.theta2), s.theta2_dot],
        Phase::Link1 => [wrap(s.theta1), s.theta1_dot],
        Phase::Angles => [wrap(s.theta1), wrap(s.theta2)],
    };
    let at = |e: &Equilibrium| match phase {
        Phase::Link2 => [e.theta2, 0.0],
        Phase::Link1 => [e.theta1, 0.0],
        Phase::Angles => [e.theta1, e.theta2],
    };
    let stride = stride(sim);
    Plot::new("phase").height(height).legend(Legend::default()).show(ui, |p| {
        // Break the curve where the wrapped angle jumps.
        let mut piece: Vec<[f64; 2]> = Vec::new();
        for s in sim.history().iter().step_by(stride) {
            let q = pick(&s.state);
            if let Some(last) = piece.last()
                && ((q[0] - last[0]).abs() > 3.0 || (phase == Phase::Angles && (q[1] - last[1]).abs() > 3.0))
            {
                p.line(Line::new("orbit", PlotPoints::from(std::mem::take(&mut piece))).color(C1));
            }
            piece.push(q);
        }
        p.line(Line::new("orbit", PlotPoints::from(piece)).color(C1));
        p.points(Points::new("now", vec![pick(&sim.state())]).radius(4.0).color(C4));
        let (stable, unstable): (Vec<&Equilibrium>, Vec<&Equilibrium>) =
            sim.equilibria().iter().partition(|e| e.kind == EquilibriumKind::Stable);
        let stable: Vec<[f64; 2]> = stable.into_iter().map(at).collect();
        let unstable: Vec<[f64; 2]> = unstable.into_iter().map(at).collect();
        // With a varying drive the markers are those of the pole held at the current Ω.
        // (A fixed name, so that hiding them in the legend lasts while Ω moves.)
        let of = if sim.equilibria_rate().is_some() { " at the current Ω" } else { "" };
        p.points(Points::new(format!("stable equilibria{of}"), stable).radius(5.0).filled(true).color(C3));
        p.points(Points::new(format!("unstable equilibria{of}"), unstable).radius(5.0).filled(false).color(C4));
    });
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::simulation::LiveSim;
    use rotpend_scenario::{Preset, Source, load};

    #[test]
    fn the_stuck_intervals_are_the_runs_of_stuck_samples() {
        let mut s = load(&Source::Preset(Preset::get(3).unwrap()), &[]).unwrap();
        s.set_number("model.dry_friction.hinge1", 1.5).unwrap();
        s.set_number("model.dry_friction.hinge2", 0.8).unwrap();
        s.initial = State { theta1: 1.2, theta2: 0.4, theta1_dot: 0.0, theta2_dot: 0.0 };
        let mut live = LiveSim::new(&s).unwrap();
        live.advance_by(30.0).unwrap();
        let h = live.history();
        for k in 0..2 {
            let intervals = stuck_intervals(h, k);
            assert!(!intervals.is_empty(), "hinge {} sticks at some time", k + 1);
            assert!(intervals.windows(2).all(|w| w[0][1] <= w[1][0]), "in order, apart");
            // Every sample inside an interval (short of its closing sample) sticks, every other
            // one slips.
            for s in h {
                let inside = intervals.iter().any(|[a, b]| s.t >= *a && (s.t < *b || *b == h.back().unwrap().t));
                assert_eq!(s.stuck[k], inside, "hinge {} at t = {}", k + 1, s.t);
            }
        }
        // At rest at the end: the last interval of each hinge runs to the last sample.
        let last = h.back().unwrap().t;
        assert!(live.at_rest_since().is_some());
        assert_eq!(stuck_intervals(h, 0).last().unwrap()[1], last);
    }
}
