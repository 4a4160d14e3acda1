//! `states.png/svg` and `energy.png/svg`: stacked time-series panels drawn with plotters, with a
//! bundled font (no system font library needed).

use std::path::Path;
use std::sync::Once;

use anyhow::{Context, Result, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use rotpend_core::simulate::Sample;

use super::ticks::TickFormat;

pub use rotpend_render::text::FONT;
pub(crate) const FONT_FAMILY: &str = "sans-serif";
/// Most points kept per series: plots of long runs are decimated, the CSV never is.
pub const MAX_PLOT_POINTS: u64 = 6000;
/// Picture size, px.
const SIZE: (u32, u32) = (1200, 900);

static REGISTER: Once = Once::new();

pub(crate) fn register_font() {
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
    /// Whether Ω is constant: then h is drawn; otherwise a panel shows Ω, τ and L_z.
    constant_rate: bool,
}

impl PlotData {
    /// For a run of `sample_count` samples; `constant_rate` says whether Ω is constant.
    pub fn new(sample_count: u64, constant_rate: bool) -> Self {
        let stride = sample_count.div_ceil(MAX_PLOT_POINTS).max(1);
        Self { stride, seen: 0, samples: Vec::with_capacity((sample_count / stride + 2) as usize), constant_rate }
    }

    /// Offers one sample; keeps every `stride`-th.
    pub fn push(&mut self, s: &Sample, is_last: bool) {
        if self.seen.is_multiple_of(self.stride) || is_last {
            self.samples.push(*s);
        }
        self.seen += 1;
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line.
    Line,
    /// A dashed line.
    Dashed,
    /// Dots.
    Points,
}

/// One curve or point cloud.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text (empty: not in the legend).
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// How it is drawn.
    pub style: Style,
    /// The data.
    pub points: Vec<(f64, f64)>,
}

/// One panel: curves sharing axes.
#[derive(Debug, Clone)]
pub struct Panel {
    /// x axis title.
    pub x_label: String,
    /// y axis title.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Points to mark with a ring (critical points, say).
    pub markers: Vec<(f64, f64)>,
    /// Stretches of the x axis shaded behind the curves (a hinge stuck, say).
    pub spans: Vec<Span>,
    /// Show the legend.
    pub legend: bool,
}

/// A shaded stretch `[from, to]` of a panel's x axis.
#[derive(Debug, Clone)]
pub struct Span {
    pub from: f64,
    pub to: f64,
    /// Its colour (drawn translucent).
    pub color: RGBColor,
    /// Legend text, shown once per label.
    pub label: String,
}

impl Panel {
    fn time(y_label: &str, series: Vec<Series>) -> Self {
        Self {
            x_label: "time t (s)".into(),
            y_label: y_label.into(),
            series,
            markers: Vec::new(),
            spans: Vec::new(),
            legend: true,
        }
    }
}

/// The stretches where each hinge sticks, from the samples' flags, as shaded spans.
fn stuck_spans(data: &PlotData) -> Vec<Span> {
    let mut spans = Vec::new();
    for (k, color) in [(0, BLUE), (1, ORANGE)] {
        let mut start: Option<f64> = None;
        for (i, s) in data.samples.iter().enumerate() {
            let last = i + 1 == data.samples.len();
            match (start, s.stuck[k]) {
                (None, true) => start = Some(s.t),
                (Some(from), false) => {
                    spans.push(Span { from, to: s.t, color, label: format!("hinge {} stuck", k + 1) });
                    start = None;
                }
                _ => {}
            }
            if last && let Some(from) = start {
                spans.push(Span { from, to: s.t.max(from), color, label: format!("hinge {} stuck", k + 1) });
            }
        }
    }
    spans
}

/// A qualitative colour cycle (matplotlib's "tab10").
pub const CYCLE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

const BLUE: RGBColor = RGBColor(31, 119, 180);
const ORANGE: RGBColor = RGBColor(255, 127, 14);
const GREEN: RGBColor = RGBColor(44, 160, 44);
const RED: RGBColor = RGBColor(214, 39, 40);
const PURPLE: RGBColor = RGBColor(148, 103, 189);
const BROWN: RGBColor = RGBColor(140, 86, 75);

fn series(data: &PlotData, label: &str, color: RGBColor, dashed: bool, f: impl Fn(&Sample) -> f64) -> Series {
    let style = if dashed { Style::Dashed } else { Style::Line };
    Series { label: label.into(), color, style, points: data.samples.iter().map(|s| (s.t, f(s))).collect() }
}

/// The pole's panel when Ω varies: Ω(t), the drive's torque τ(t) and L_z(t).
fn pole_panel(data: &PlotData) -> Option<Panel> {
    (!data.constant_rate).then(|| {
        Panel::time(
            "pole: Ω (rad/s), τ (N·m), L_z (kg·m²/s)",
            vec![
                series(data, "Ω  pole rate", GREEN, false, |s| s.pole_rate),
                series(data, "τ  drive torque", PURPLE, false, |s| s.motor_torque),
                series(data, "L_z  angular momentum", BROWN, true, |s| s.angular_momentum),
            ],
        )
    })
}

/// Writes `states.png` and `states.svg`.
pub fn states(dir: &Path, title: &str, data: &PlotData) -> Result<()> {
    let mut panels = vec![
        Panel::time(
            "angle (rad)",
            vec![
                series(data, "θ₁", BLUE, false, |s| s.state.theta1),
                series(data, "θ₂", ORANGE, false, |s| s.state.theta2),
            ],
        ),
        Panel::time(
            "angular rate (rad/s)",
            vec![
                series(data, "dθ₁/dt", BLUE, false, |s| s.state.theta1_dot),
                series(data, "dθ₂/dt", ORANGE, false, |s| s.state.theta2_dot),
            ],
        ),
    ];
    panels.extend(pole_panel(data));
    let spans = stuck_spans(data);
    for p in &mut panels {
        p.spans.clone_from(&spans);
    }
    draw_both(dir, "states", title, &panels)
}

/// Writes `energy.png` and `energy.svg`.
pub fn energy(dir: &Path, title: &str, data: &PlotData) -> Result<()> {
    let mut energies = vec![
        series(data, "T  kinetic", BLUE, false, |s| s.energies.kinetic),
        series(data, "V  potential", ORANGE, false, |s| s.energies.potential),
        series(data, "E = T + V", GREEN, false, |s| s.energies.energy),
    ];
    if data.constant_rate {
        energies.push(series(data, "h  Jacobi integral", RED, false, |s| s.energies.jacobi));
    }
    let mut panels = vec![
        Panel::time("energy (J)", energies),
        Panel::time(
            "work since t = 0 (J)",
            vec![
                series(data, "W_motor", PURPLE, false, |s| s.motor_work),
                series(data, "W_diss", BROWN, false, |s| s.dissipated_work),
                series(data, "E − E(0)", GREEN, true, |s| s.energies.energy - data.samples[0].energies.energy),
            ],
        ),
    ];
    panels.extend(pole_panel(data));
    let spans = stuck_spans(data);
    for p in &mut panels {
        p.spans.clone_from(&spans);
    }
    draw_both(dir, "energy", title, &panels)
}

/// Writes `stem.svg` and `stem.png` in `dir`: the panels stacked under one title, drawn once as
/// SVG and rasterized, antialiased, by resvg with the bundled font.
pub fn draw_both(dir: &Path, stem: &str, title: &str, panels: &[Panel]) -> Result<()> {
    register_font();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        draw(&root, title, panels).map_err(|e| anyhow!("{stem}.svg: cannot draw: {e}"))?;
        root.present().map_err(|e| anyhow!("{stem}.svg: cannot draw: {e}"))?;
    }
    std::fs::write(dir.join(format!("{stem}.svg")), &svg).with_context(|| format!("{stem}.svg: cannot write"))?;
    let png = rasterize(&svg).with_context(|| format!("{stem}.png: cannot draw"))?;
    std::fs::write(dir.join(format!("{stem}.png")), png).with_context(|| format!("{stem}.png: cannot write"))
}

/// The SVG text as PNG bytes, at its own size, on white.
fn rasterize(svg: &str) -> Result<Vec<u8>> {
    use resvg::{tiny_skia, usvg};
    static OPTIONS: std::sync::OnceLock<usvg::Options<'static>> = std::sync::OnceLock::new();
    let options = OPTIONS.get_or_init(|| {
        let mut fonts = usvg::fontdb::Database::new();
        fonts.load_font_data(FONT.to_vec());
        let family = fonts.faces().next().and_then(|face| face.families.first()).map(|(name, _)| name.clone());
        let mut options = usvg::Options::default();
        if let Some(family) = family {
            fonts.set_sans_serif_family(family.clone());
            options.font_family = family;
        }
        options.fontdb = std::sync::Arc::new(fonts);
        options
    });
    let tree = usvg::Tree::from_str(svg, options)?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).ok_or_else(|| anyhow!("empty picture"))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    Ok(pixmap.encode_png()?)
}

/// Range of one coordinate of a panel's data with a 5 % margin (and a minimum width, so a flat
/// line shows as flat).
fn range(panel: &Panel, pick: impl Fn(&(f64, f64)) -> f64) -> (f64, f64) {
    let (lo, hi) = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .chain(&panel.markers)
        .map(&pick)
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = (hi - lo).max(1e-6 * lo.abs().max(hi.abs())).max(1e-9);
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// The largest share of a panel's height the y range gives up to its legend.
const MAX_LEGEND_RAISE: f64 = 0.4;

/// Where a panel's legend goes: the corner of the plot whose box (`box_w`, `box_h`: fractions of
/// the plot's width and height) covers the fewest data points; if every corner covers some, the
/// upper right with the y range raised so that the box sits above all the data (by at most
/// [`MAX_LEGEND_RAISE`] of the panel). Returns the
/// corner and the new top of the y range.
fn legend_place(
    panel: &Panel,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    (box_w, box_h): (f64, f64),
) -> (SeriesLabelPosition, f64) {
    let (box_w, box_h) = (box_w.clamp(0.0, 0.9), box_h.clamp(0.0, 0.9));
    // (right, upper) of each corner, the upper right first (the preferred one on a tie).
    let corners = [(true, true), (false, true), (true, false), (false, false)];
    let covered = |(right, upper): (bool, bool)| {
        let points = panel.series.iter().flat_map(|s| s.points.iter()).chain(&panel.markers);
        points
            .filter(|(x, y)| {
                let (u, v) = ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
                let in_x = if right { u >= 1.0 - box_w } else { u <= box_w };
                let in_y = if upper { v >= 1.0 - box_h } else { v <= box_h };
                in_x && in_y
            })
            .count()
    };
    let (best, count) = corners.iter().map(|&c| (c, covered(c))).min_by_key(|&(_, n)| n).unwrap_or(((true, true), 0));
    let position = |(right, upper): (bool, bool)| match (right, upper) {
        (true, true) => SeriesLabelPosition::UpperRight,
        (false, true) => SeriesLabelPosition::UpperLeft,
        (true, false) => SeriesLabelPosition::LowerRight,
        (false, false) => SeriesLabelPosition::LowerLeft,
    };
    // Raised by at most MAX_LEGEND_RAISE of the panel: beyond that, a tall legend overlaps the
    // data rather than squash it.
    let raise = box_h.min(MAX_LEGEND_RAISE);
    if count == 0 { (position(best), y1) } else { (SeriesLabelPosition::UpperRight, y0 + (y1 - y0) / (1.0 - raise)) }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[Panel],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let root = root.titled(title, (FONT_FAMILY, 24))?;
    for (area, panel) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
        let (y0, y1) = range(panel, |p| p.1);
        let (x0, x1) = if panel.x_label.starts_with("time") {
            (0.0, panel.series.iter().filter_map(|s| s.points.last()).map(|p| p.0).fold(1e-9, f64::max))
        } else {
            range(panel, |p| p.0)
        };
        // The legend's box, as fractions of the plot (its rows of 16 px text, the swatch, the
        // margins; the plot is the area less the label areas and margins below).
        let mut distinct: Vec<&str> = Vec::new();
        for label in panel.series.iter().map(|s| s.label.as_str()).chain(panel.spans.iter().map(|s| s.label.as_str())) {
            if !label.is_empty() && !distinct.contains(&label) {
                distinct.push(label);
            }
        }
        let (w, h) = area.dim_in_pixel();
        let widest = distinct.iter().map(|l| l.chars().count()).max().unwrap_or(0) as f64;
        let box_px = (widest * 9.0 + 60.0, distinct.len() as f64 * 22.0 + 16.0);
        let plot_px = ((w as f64 - 96.0 - 48.0).max(1.0), (h as f64 - 45.0 - 24.0).max(1.0));
        let (legend_at, y1) = if panel.legend && !distinct.is_empty() {
            legend_place(panel, (x0, x1), (y0, y1), (box_px.0 / plot_px.0, box_px.1 / plot_px.1))
        } else {
            (SeriesLabelPosition::UpperRight, y1)
        };
        let (x_ticks, y_ticks) = (TickFormat::for_range(x0, x1), TickFormat::for_range(y0, y1));
        let (x_desc, y_desc) = (
            format!("{}{}", panel.x_label, x_ticks.title_suffix()),
            format!("{}{}", panel.y_label, y_ticks.title_suffix()),
        );
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            // Room for the last x tick label, centred on the right edge.
            .margin_right(36)
            .x_label_area_size(45)
            .y_label_area_size(96)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc(y_desc)
            .x_label_formatter(&|v| x_ticks.label(*v))
            .y_label_formatter(&|v| y_ticks.label(*v))
            .label_style((FONT_FAMILY, 16))
            .axis_desc_style((FONT_FAMILY, 18))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        let mut labelled: Vec<&str> = Vec::new();
        for span in &panel.spans {
            let fill = ShapeStyle::from(&span.color.mix(0.16)).filled();
            let anno = chart.draw_series(std::iter::once(Rectangle::new([(span.from, y0), (span.to, y1)], fill)))?;
            if !span.label.is_empty() && !labelled.contains(&span.label.as_str()) {
                labelled.push(&span.label);
                let c = span.color;
                anno.label(span.label.as_str()).legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 24, y + 6)], ShapeStyle::from(&c.mix(0.3)).filled())
                });
            }
        }
        for s in &panel.series {
            let style = ShapeStyle::from(&s.color).stroke_width(2);
            let anno = match s.style {
                Style::Dashed => chart.draw_series(DashedLineSeries::new(s.points.iter().copied(), 8, 6, style))?,
                Style::Line => chart.draw_series(LineSeries::new(s.points.iter().copied(), style))?,
                Style::Points => {
                    let fill = ShapeStyle::from(&s.color).filled();
                    chart.draw_series(s.points.iter().map(|&p| Circle::new(p, 2, fill)))?
                }
            };
            if !s.label.is_empty() {
                let line = ShapeStyle::from(&s.color).stroke_width(3);
                let anno = anno.label(s.label.as_str());
                // The swatch drawn as the series is: dashed for a dashed line.
                match s.style {
                    Style::Dashed => anno.legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (8, 0)], line)
                            + PathElement::new(vec![(14, 0), (22, 0)], line)
                    }),
                    Style::Line | Style::Points => {
                        anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], line))
                    }
                };
            }
        }
        if !panel.markers.is_empty() {
            let ring = ShapeStyle::from(&BLACK).stroke_width(2);
            chart.draw_series(panel.markers.iter().map(|&p| Circle::new(p, 7, ring)))?;
        }
        if panel.legend && (panel.series.iter().any(|s| !s.label.is_empty()) || !panel.spans.is_empty()) {
            chart
                .configure_series_labels()
                .position(legend_at)
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(180, 180, 180))
                .label_font((FONT_FAMILY, 16))
                .draw()?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel(points: Vec<(f64, f64)>) -> Panel {
        let series = vec![Series { label: "x".into(), color: BLACK, style: Style::Line, points }];
        Panel { x_label: "t".into(), y_label: "y".into(), series, markers: vec![], spans: vec![], legend: true }
    }

    /// The legend takes a free corner, and where none is free the range is raised until the
    /// upper right one is.
    #[test]
    fn the_legend_goes_where_it_covers_no_data() {
        let box_size = (0.3, 0.3);
        // A line rising to the upper right: the upper left is free.
        let rising = panel((0..=100).map(|i| (i as f64, i as f64)).collect());
        let (at, top) = legend_place(&rising, (0.0, 100.0), (0.0, 100.0), box_size);
        assert!(matches!(at, SeriesLabelPosition::UpperLeft) && top == 100.0);
        // An oscillation filling the whole width and height: no corner is free.
        let busy = panel((0..=1000).map(|i| (i as f64 / 10.0, 50.0 + 50.0 * (i as f64 / 3.0).sin())).collect());
        let (at, top) = legend_place(&busy, (0.0, 100.0), (0.0, 100.0), box_size);
        assert!(matches!(at, SeriesLabelPosition::UpperRight));
        // The box's share of the raised range lies above every point.
        let box_bottom = top - box_size.1 * top;
        assert!(busy.series[0].points.iter().all(|p| p.1 <= box_bottom + 1e-9), "top {top}, box from {box_bottom}");
        // A tall legend raises the range by at most MAX_LEGEND_RAISE of the panel.
        let (_, top) = legend_place(&busy, (0.0, 100.0), (0.0, 100.0), (0.3, 0.8));
        assert!((top - 100.0 / (1.0 - MAX_LEGEND_RAISE)).abs() < 1e-9, "top {top}");
    }
}
