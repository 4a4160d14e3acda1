//! `states.png/svg` and `energy.png/svg`: stacked time-series panels drawn with plotters, with a
//! bundled font (no system font library needed).

use std::path::Path;
use std::sync::Once;

use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use rotpend_core::simulate::Sample;

/// DejaVu Sans (see `assets/fonts/DejaVu-LICENSE.txt`).
pub const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
const FONT_FAMILY: &str = "sans-serif";
/// Most points kept per series: plots of long runs are decimated, the CSV never is.
pub const MAX_PLOT_POINTS: u64 = 6000;
/// Picture size, px.
const SIZE: (u32, u32) = (1200, 900);

static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The bundled font is valid; if registration failed, text would be missing, not wrong.
        let _ = plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT);
    });
}

/// The samples a run's plots need, decimated to at most [`MAX_PLOT_POINTS`].
#[derive(Debug, Default)]
pub struct PlotData {
    stride: u64,
    seen: u64,
    samples: Vec<Sample>,
}

impl PlotData {
    /// For a run of `sample_count` samples.
    pub fn new(sample_count: u64) -> Self {
        let stride = sample_count.div_ceil(MAX_PLOT_POINTS).max(1);
        Self { stride, seen: 0, samples: Vec::with_capacity((sample_count / stride + 2) as usize) }
    }

    /// Offers one sample; keeps every `stride`-th.
    pub fn push(&mut self, s: &Sample, is_last: bool) {
        if self.seen.is_multiple_of(self.stride) || is_last {
            self.samples.push(*s);
        }
        self.seen += 1;
    }
}

/// One curve.
struct Series {
    label: &'static str,
    color: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

/// One panel: curves sharing a y axis.
struct Panel {
    y_label: &'static str,
    series: Vec<Series>,
}

const BLUE: RGBColor = RGBColor(31, 119, 180);
const ORANGE: RGBColor = RGBColor(255, 127, 14);
const GREEN: RGBColor = RGBColor(44, 160, 44);
const RED: RGBColor = RGBColor(214, 39, 40);
const PURPLE: RGBColor = RGBColor(148, 103, 189);
const BROWN: RGBColor = RGBColor(140, 86, 75);

fn series(data: &PlotData, label: &'static str, color: RGBColor, dashed: bool, f: impl Fn(&Sample) -> f64) -> Series {
    Series { label, color, dashed, points: data.samples.iter().map(|s| (s.t, f(s))).collect() }
}

/// Writes `states.png` and `states.svg`.
pub fn states(dir: &Path, title: &str, data: &PlotData) -> Result<()> {
    let panels = [
        Panel {
            y_label: "angle (rad)",
            series: vec![
                series(data, "θ₁", BLUE, false, |s| s.state.theta1),
                series(data, "θ₂", ORANGE, false, |s| s.state.theta2),
            ],
        },
        Panel {
            y_label: "angular rate (rad/s)",
            series: vec![
                series(data, "dθ₁/dt", BLUE, false, |s| s.state.theta1_dot),
                series(data, "dθ₂/dt", ORANGE, false, |s| s.state.theta2_dot),
            ],
        },
    ];
    draw_both(dir, "states", title, &panels)
}

/// Writes `energy.png` and `energy.svg`.
pub fn energy(dir: &Path, title: &str, data: &PlotData) -> Result<()> {
    let panels = [
        Panel {
            y_label: "energy (J)",
            series: vec![
                series(data, "T  kinetic", BLUE, false, |s| s.energies.kinetic),
                series(data, "V  potential", ORANGE, false, |s| s.energies.potential),
                series(data, "E = T + V", GREEN, false, |s| s.energies.energy),
                series(data, "h  Jacobi integral", RED, false, |s| s.energies.jacobi),
            ],
        },
        Panel {
            y_label: "work since t = 0 (J)",
            series: vec![
                series(data, "W_motor", PURPLE, false, |s| s.motor_work),
                series(data, "W_diss", BROWN, false, |s| s.dissipated_work),
                series(data, "E − E(0)", GREEN, true, |s| s.energies.energy - data.samples[0].energies.energy),
            ],
        },
    ];
    draw_both(dir, "energy", title, &panels)
}

fn draw_both(dir: &Path, stem: &str, title: &str, panels: &[Panel]) -> Result<()> {
    register_font();
    let png = dir.join(format!("{stem}.png"));
    {
        let root = BitMapBackend::new(&png, SIZE).into_drawing_area();
        draw(&root, title, panels).map_err(|e| anyhow!("{}: cannot draw: {e}", png.display()))?;
        root.present().map_err(|e| anyhow!("{}: cannot write: {e}", png.display()))?;
    }
    let svg = dir.join(format!("{stem}.svg"));
    {
        let root = SVGBackend::new(&svg, SIZE).into_drawing_area();
        draw(&root, title, panels).map_err(|e| anyhow!("{}: cannot draw: {e}", svg.display()))?;
        root.present().map_err(|e| anyhow!("{}: cannot write: {e}", svg.display()))?;
    }
    Ok(())
}

/// y range of a panel with a 5 % margin (and a minimum height, so a flat line shows as flat).
fn y_range(panel: &Panel) -> (f64, f64) {
    let (lo, hi) = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = (hi - lo).max(1e-6 * lo.abs().max(hi.abs())).max(1e-9);
    (lo - 0.05 * span, hi + 0.05 * span)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[Panel],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let root = root.titled(title, (FONT_FAMILY, 24))?;
    let t_end = panels[0].series[0].points.last().map_or(1.0, |p| p.0).max(1e-9);
    for (area, panel) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
        let (y0, y1) = y_range(panel);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc("time t (s)")
            .y_desc(panel.y_label)
            .label_style((FONT_FAMILY, 16))
            .axis_desc_style((FONT_FAMILY, 18))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for s in &panel.series {
            let style = ShapeStyle::from(&s.color).stroke_width(2);
            let anno = if s.dashed {
                chart.draw_series(DashedLineSeries::new(s.points.iter().copied(), 8, 6, style))?
            } else {
                chart.draw_series(LineSeries::new(s.points.iter().copied(), style))?
            };
            let c = s.color;
            anno.label(s.label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], ShapeStyle::from(&c).stroke_width(3))
            });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FONT_FAMILY, 16))
            .draw()?;
    }
    Ok(())
}
