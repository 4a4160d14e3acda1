//! Heat maps of sweeps: a colour per grid cell (a colour bar for numbers, a legend for
//! categories such as the equilibrium a run ends on).

use std::collections::HashMap;
use std::path::Path;

use anyhow::{Context, Result, anyhow};
use plotters::coord::Shift;
use plotters::element::ComposedElement;
use plotters::prelude::*;

use super::plots::{CYCLE, FONT_FAMILY, register_font};

/// One grid point's value.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A number, or none (NaN, never happened).
    Number(Option<f64>),
    /// A category label.
    Category(String),
}

const MISSING: RGBColor = RGBColor(215, 215, 220);
/// Picture size, px.
const SIZE: (u32, u32) = (1260, 900);
/// Width of the plot, px; the colour bar or the legend takes the rest.
const MAIN_WIDTH: u32 = 900;

/// Viridis, by five stops.
fn ramp(x: f64) -> RGBColor {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [68.0, 1.0, 84.0]),
        (0.25, [59.0, 82.0, 139.0]),
        (0.5, [33.0, 145.0, 140.0]),
        (0.75, [94.0, 201.0, 98.0]),
        (1.0, [253.0, 231.0, 37.0]),
    ];
    let x = x.clamp(0.0, 1.0);
    for w in STOPS.windows(2) {
        let ((a, ca), (b, cb)) = (w[0], w[1]);
        if x <= b {
            let f = (x - a) / (b - a);
            let c = |k: usize| (ca[k] + f * (cb[k] - ca[k])) as u8;
            return RGBColor(c(0), c(1), c(2));
        }
    }
    RGBColor(253, 231, 37)
}

/// How cells are coloured: a ramp over the numbers' range, or a colour per category (most
/// frequent first; `moving` and empty cells grey).
struct Colours<'a> {
    lo: f64,
    hi: f64,
    categories: Vec<(&'a str, usize)>,
    /// Number cells without a value (drawn grey).
    missing: usize,
}

impl<'a> Colours<'a> {
    fn new(cells: &'a [Cell]) -> Self {
        let (lo, hi) = cells
            .iter()
            .filter_map(|c| if let Cell::Number(Some(v)) = c { v.is_finite().then_some(*v) } else { None })
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        let mut counts: HashMap<&str, usize> = HashMap::new();
        for c in cells {
            if let Cell::Category(s) = c {
                *counts.entry(s.as_str()).or_default() += 1;
            }
        }
        let mut categories: Vec<(&str, usize)> = counts.into_iter().collect();
        categories.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
        let missing = cells.iter().filter(|c| matches!(c, Cell::Number(v) if !v.is_some_and(f64::is_finite))).count();
        Self { lo, hi, categories, missing }
    }

    fn of(&self, c: &Cell) -> RGBColor {
        let (lo, hi) = (self.lo, self.hi);
        match c {
            Cell::Number(Some(v)) if v.is_finite() => ramp(if hi > lo { (v - lo) / (hi - lo) } else { 0.5 }),
            Cell::Number(_) => MISSING,
            Cell::Category(s) if s == "moving" || s.is_empty() => MISSING,
            Cell::Category(s) => {
                let rank = self
                    .categories
                    .iter()
                    .filter(|(k, _)| *k != "moving")
                    .position(|(k, _)| *k == s.as_str())
                    .unwrap_or(0);
                CYCLE[rank % CYCLE.len()]
            }
        }
    }

    /// The category's position in the legend, as a number for a 1-D plot.
    fn rank(&self, s: &str) -> f64 {
        self.categories.iter().position(|(k, _)| *k == s).map_or(f64::NAN, |p| p as f64)
    }
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
type DrawResult = Result<(), String>;

fn text_err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// One axis of the grid: its label (the key and its unit), first and last value, count.
type GridAxis = (String, f64, f64, usize);

fn grid_step(&(_, from, to, n): &GridAxis) -> f64 {
    if n > 1 { (to - from) / (n - 1) as f64 } else { 1.0 }
}

/// A 2-D grid: one filled rectangle per cell.
fn draw_grid(area: &Area, axes: &[GridAxis], cells: &[Cell], colours: &Colours) -> DrawResult {
    let ((k1, a0, _, n1), (k2, b0, _, _)) = (&axes[0], &axes[1]);
    let (d1, d2) = (grid_step(&axes[0]), grid_step(&axes[1]));
    let mut chart = ChartBuilder::on(area)
        .margin(14)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(axis_range(&axes[0]), axis_range(&axes[1]))
        .map_err(text_err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(k1.as_str())
        .y_desc(k2.as_str())
        .label_style((FONT_FAMILY, 16))
        .axis_desc_style((FONT_FAMILY, 18))
        .draw()
        .map_err(text_err)?;
    chart
        .draw_series(cells.iter().enumerate().map(|(i, c)| {
            let (i1, i2) = (i % n1, i / n1);
            let (x, y) = (a0 + d1 * i1 as f64, b0 + d2 * i2 as f64);
            Rectangle::new([(x - 0.5 * d1, y - 0.5 * d2), (x + 0.5 * d1, y + 0.5 * d2)], colours.of(c).filled())
        }))
        .map_err(text_err)?;
    Ok(())
}

/// A 1-D grid: the value (or the category's rank) against the axis, as dots.
fn draw_line(area: &Area, axis: &GridAxis, cells: &[Cell], colours: &Colours, value_label: &str) -> DrawResult {
    let (k1, a0, _, _) = axis;
    let d1 = grid_step(axis);
    let ys: Vec<f64> = cells
        .iter()
        .map(|c| match c {
            Cell::Number(v) => v.unwrap_or(f64::NAN),
            Cell::Category(s) => colours.rank(s),
        })
        .collect();
    let (ylo, yhi) = ys
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let (ylo, yhi) = if ylo.is_finite() {
        (ylo - 0.05 * (yhi - ylo).max(1e-9), yhi + 0.05 * (yhi - ylo).max(1e-9))
    } else {
        (-1.0, 1.0)
    };
    let mut chart = ChartBuilder::on(area)
        .margin(14)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(axis_range(axis), ylo..yhi)
        .map_err(text_err)?;
    chart
        .configure_mesh()
        .x_desc(k1.as_str())
        .y_desc(value_label)
        .label_style((FONT_FAMILY, 16))
        .axis_desc_style((FONT_FAMILY, 18))
        .draw()
        .map_err(text_err)?;
    let x_of = |i: usize| a0 + d1 * i as f64;
    let dots = ys
        .iter()
        .zip(cells)
        .enumerate()
        .filter(|(_, (y, _))| y.is_finite())
        .map(|(i, (y, c))| Circle::new((x_of(i), *y), 3, colours.of(c).filled()));
    chart.draw_series(dots).map_err(text_err)?;
    // A point without a value gets a grey square low in the margin below the lowest value,
    // where no dot is drawn, so that a gap in the dots reads as "none here" rather than as a
    // point left out.
    let y_none = ylo + 0.02 * (yhi - ylo);
    let none = ys.iter().enumerate().filter(|(_, y)| !y.is_finite()).map(|(i, _)| x_of(i));
    chart.draw_series(none.map(|x| missing_mark((x, y_none)))).map_err(text_err)?;
    Ok(())
}

/// The range an axis is drawn over: its values and half a step beyond each end, so that a 2-D
/// map's end cells and a 1-D plot's first and last dots and marks are drawn whole.
fn axis_range(axis: &GridAxis) -> std::ops::Range<f64> {
    let (_, a0, a1, _) = axis;
    let half = 0.5 * grid_step(axis).abs();
    let (lo, hi) = (a0.min(*a1) - half, a0.max(*a1) + half);
    lo..hi.max(lo + 1e-9)
}

/// The mark of a 1-D point without a value, centred on `at`: a grey square outlined in a
/// darker grey (the grey alone is faint on white).
fn missing_mark<C, DB: DrawingBackend>(at: C) -> MissingMark<C, DB> {
    EmptyElement::at(at)
        + Rectangle::new([(-MARK, -MARK), (MARK, MARK)], MISSING.filled())
        + Rectangle::new([(-MARK, -MARK), (MARK, MARK)], MISSING_EDGE)
}

/// A filled square and its outline, in pixels about a point of the chart.
type MissingMark<C, DB> = ComposedElement<C, DB, Rectangle<(i32, i32)>, Rectangle<(i32, i32)>>;

/// Half the side of [`missing_mark`], px.
const MARK: i32 = 5;
/// The outline of [`missing_mark`]: a darker grey than [`MISSING`].
const MISSING_EDGE: RGBColor = RGBColor(120, 120, 130);

/// What the picture calls the metric's values: `value` beside the colour bar (with its unit),
/// `missing` beside the grey swatch of the cells without a value.
pub struct ValueLabels<'a> {
    pub value: &'a str,
    pub missing: &'a str,
}

/// A value as a tick label: four significant digits in plain notation from 1e-3 to 1e5 (an
/// integer part of five digits kept whole), scientific beyond.
fn tick_label(v: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    if (1e-3..1e5).contains(&v.abs()) {
        let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
        let text = format!("{v:.digits$}");
        if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.').to_string() } else { text }
    } else {
        format!("{v:.3e}")
    }
}

/// The colour bar (numbers), with a grey swatch and the count of the cells without a value
/// (a square like their marks in a 1-D plot), or the legend (categories, with their counts).
fn draw_key(side: &Area, colours: &Colours, labels: &ValueLabels, grid: bool) -> DrawResult {
    if colours.categories.is_empty() {
        let bar = side.margin(60, 110, 10, 40);
        let (_, h) = bar.dim_in_pixel();
        for py in 0..h {
            let f = 1.0 - py as f64 / h.max(1) as f64;
            bar.draw(&Rectangle::new([(0, py as i32), (24, py as i32 + 1)], ramp(f).filled())).map_err(text_err)?;
        }
        let style = (FONT_FAMILY, 15).into_font().color(&BLACK);
        if colours.lo <= colours.hi {
            // One value: its cells are drawn in the ramp's middle, and so is its one tick.
            let fractions: &[f64] = if colours.lo == colours.hi { &[0.5] } else { &[0.0, 0.25, 0.5, 0.75, 1.0] };
            let span = colours.hi - colours.lo;
            for &f in fractions {
                let v = colours.lo + f * span;
                // A tick between the ends that is zero but for round-off reads 0.
                let v = if v.abs() < 1e-12 * span { 0.0 } else { v };
                let y = ((1.0 - f) * (h as f64 - 1.0)) as i32;
                bar.draw(&PathElement::new(vec![(24, y), (30, y)], BLACK)).map_err(text_err)?;
                bar.draw_text(&tick_label(v), &style, (34, (y - 8).clamp(0, h as i32 - 16))).map_err(text_err)?;
            }
        }
        let (_, side_h) = side.dim_in_pixel();
        side.draw_text(labels.value, &style, (0, 30)).map_err(text_err)?;
        if colours.missing > 0 {
            let y = side_h as i32 - 90;
            if grid {
                side.draw(&Rectangle::new([(0, y), (24, y + 16)], MISSING.filled())).map_err(text_err)?;
            } else {
                side.draw(&missing_mark((12, y + 8))).map_err(text_err)?;
            }
            side.draw_text(&format!("{} ({})", labels.missing, colours.missing), &style, (30, y)).map_err(text_err)?;
        }
    } else {
        let style = (FONT_FAMILY, 13).into_font().color(&BLACK);
        for (k, (label, count)) in colours.categories.iter().take(24).enumerate() {
            let y = 60 + 30 * k as i32;
            let color = colours.of(&Cell::Category(label.to_string()));
            side.draw(&Rectangle::new([(6, y), (22, y + 16)], color.filled())).map_err(text_err)?;
            side.draw_text(&format!("{label} ({count})"), &style, (28, y)).map_err(text_err)?;
        }
    }
    Ok(())
}

/// Draws `cells` (index = i1 + n1·i2) over the axes `(label, from, to, n)` into a PNG. Cells are
/// axis-aligned rectangles, so the bitmap backend draws them exactly (no antialiasing needed).
pub fn draw(path: &Path, title: &str, axes: &[GridAxis], cells: &[Cell], labels: &ValueLabels) -> Result<()> {
    let name = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
    let rgb = render(title, axes, cells, labels).map_err(|e| anyhow!("{name}: cannot draw: {e}"))?;
    let png = encode_png(&rgb, SIZE).with_context(|| format!("{name}: cannot encode"))?;
    std::fs::write(path, png).with_context(|| format!("{name}: cannot write"))
}

/// The picture of [`draw`] as RGB pixels, [`SIZE`] of them.
fn render(title: &str, axes: &[GridAxis], cells: &[Cell], labels: &ValueLabels) -> Result<Vec<u8>, String> {
    register_font();
    let mut rgb = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(text_err)?;
        let root = root.titled(title, (FONT_FAMILY, 22)).map_err(text_err)?;
        let (main, side) = root.split_horizontally(MAIN_WIDTH);
        let colours = Colours::new(cells);
        if axes.len() == 2 {
            draw_grid(&main, axes, cells, &colours)?;
        } else {
            draw_line(&main, &axes[0], cells, &colours, labels.value)?;
        }
        draw_key(&side, &colours, labels, axes.len() == 2)?;
        root.present().map_err(text_err)?;
    }
    Ok(rgb)
}

/// RGB pixels as PNG bytes.
fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>> {
    use resvg::tiny_skia::{IntSize, Pixmap};
    let rgba: Vec<u8> = rgb.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect();
    let size = IntSize::from_wh(w, h).ok_or_else(|| anyhow!("empty picture"))?;
    let pixmap = Pixmap::from_vec(rgba, size).ok_or_else(|| anyhow!("picture size mismatch"))?;
    Ok(pixmap.encode_png()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short_and_keep_four_digits() {
        assert_eq!(tick_label(9.806_123), "9.806");
        assert_eq!(tick_label(0.097_291), "0.09729");
        assert_eq!(tick_label(12.5), "12.5");
        assert_eq!(tick_label(-0.5), "-0.5");
        assert_eq!(tick_label(0.0), "0");
        assert_eq!(tick_label(-0.0), "0");
        assert_eq!(tick_label(12_345.6), "12346");
        assert_eq!(tick_label(1234.56), "1235");
        assert_eq!(tick_label(4.736e-9), "4.736e-9");
        assert_eq!(tick_label(2.5e5), "2.500e5");
    }

    /// Pixels of the grey of cells without a value in the plot's panel and in the key's, on a
    /// 2 × 2 grid or, with `one_axis`, a line of four points.
    fn grey_pixels(cells: &[Cell], one_axis: bool) -> (usize, usize) {
        let mut axes = vec![("x (rad)".to_string(), 0.0, 1.0, 2), ("y (rad)".to_string(), 0.0, 1.0, 2)];
        if one_axis {
            axes = vec![("x (rad)".to_string(), 0.0, 3.0, 4)];
        }
        let labels = ValueLabels { value: "flip_time (s)", missing: "no flip within t_end" };
        let rgb = render("t", &axes, cells, &labels).unwrap_or_default();
        let RGBColor(r, g, b) = MISSING;
        let grey = rgb.chunks_exact(3).enumerate().filter(|(_, p)| *p == [r, g, b]).map(|(i, _)| i as u32 % SIZE.0);
        grey.fold((0, 0), |(plot, key), x| if x < MAIN_WIDTH { (plot + 1, key) } else { (plot, key + 1) })
    }

    /// Fewer grey pixels than a mark's inside (9 × 9 = 81) or a swatch's mean none is drawn.
    const MIN_GREY: usize = 50;

    #[test]
    fn cells_without_a_value_are_grey_and_counted_in_the_key() {
        let some = |v: f64| Cell::Number(Some(v));
        let with_a_gap = [some(1.0), Cell::Number(None), some(2.0), some(3.0)];
        let full = [some(1.0), some(4.0), some(2.0), some(3.0)];
        for one_axis in [false, true] {
            let (plot, key) = grey_pixels(&with_a_gap, one_axis);
            assert!(
                plot > MIN_GREY && key > MIN_GREY,
                "one axis: {one_axis}: {plot} grey pixels in the plot, {key} in the key"
            );
            assert_eq!(grey_pixels(&full, one_axis), (0, 0), "one axis: {one_axis}");
        }
        // The 1-D mark is one square per point without a value: two gaps, twice the grey; and
        // a mark at the first or last point is drawn whole, as one between them is.
        let two_gaps = [some(1.0), Cell::Number(None), Cell::Number(Some(f64::NAN)), some(3.0)];
        assert_eq!(grey_pixels(&two_gaps, true).0, 2 * grey_pixels(&with_a_gap, true).0);
        let first = [Cell::Number(None), some(1.0), some(2.0), some(3.0)];
        let last = [some(1.0), some(2.0), some(3.0), Cell::Number(None)];
        assert_eq!(grey_pixels(&first, true).0, grey_pixels(&with_a_gap, true).0);
        assert_eq!(grey_pixels(&last, true).0, grey_pixels(&with_a_gap, true).0);
    }
}
