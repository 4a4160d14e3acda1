//! Heat maps of sweeps: a colour per grid cell (a colour bar for numbers, a legend for
//! categories such as the equilibrium a run ends on).

use std::collections::HashMap;
use std::path::Path;

use anyhow::{Result, anyhow};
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

/// Draws `cells` (index = i1 + n1·i2) over the axes `(key, from, to, n)` into a PNG.
pub fn draw(
    path: &Path,
    title: &str,
    axes: &[(String, f64, f64, usize)],
    cells: &[Cell],
    value_label: &str,
) -> Result<()> {
    register_font();
    let root = BitMapBackend::new(path, (1260, 900)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| anyhow!("{}: cannot draw: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root.titled(title, (FONT_FAMILY, 22)).map_err(|e| err(&e))?;
    let (main, side) = root.split_horizontally(900);

    // Colours.
    let numbers: Vec<f64> = cells
        .iter()
        .filter_map(|c| if let Cell::Number(Some(v)) = c { v.is_finite().then_some(*v) } else { None })
        .collect();
    let (lo, hi) = numbers.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let mut counts: HashMap<&str, usize> = HashMap::new();
    for c in cells {
        if let Cell::Category(s) = c {
            *counts.entry(s.as_str()).or_default() += 1;
        }
    }
    let mut categories: Vec<(&str, usize)> = counts.into_iter().collect();
    categories.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
    let color_of = |c: &Cell| match c {
        Cell::Number(Some(v)) if v.is_finite() => ramp(if hi > lo { (v - lo) / (hi - lo) } else { 0.5 }),
        Cell::Number(_) => MISSING,
        Cell::Category(s) if s == "moving" || s.is_empty() => MISSING,
        Cell::Category(s) => {
            let rank =
                categories.iter().filter(|(k, _)| *k != "moving").position(|(k, _)| *k == s.as_str()).unwrap_or(0);
            CYCLE[rank % CYCLE.len()]
        }
    };

    let (k1, a0, a1, n1) = axes[0].clone();
    let step = |from: f64, to: f64, n: usize| if n > 1 { (to - from) / (n - 1) as f64 } else { 1.0 };
    let d1 = step(a0, a1, n1);
    if axes.len() == 2 {
        let (k2, b0, b1, n2) = axes[1].clone();
        let d2 = step(b0, b1, n2);
        let (x0, x1) = (a0.min(a1) - 0.5 * d1.abs(), a0.max(a1) + 0.5 * d1.abs());
        let (y0, y1) = (b0.min(b1) - 0.5 * d2.abs(), b0.max(b1) + 0.5 * d2.abs());
        let mut chart = ChartBuilder::on(&main)
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(k1.as_str())
            .y_desc(k2.as_str())
            .label_style((FONT_FAMILY, 16))
            .axis_desc_style((FONT_FAMILY, 18))
            .draw()
            .map_err(|e| err(&e))?;
        chart
            .draw_series(cells.iter().enumerate().map(|(i, c)| {
                let (i1, i2) = (i % n1, i / n1);
                let (x, y) = (a0 + d1 * i1 as f64, b0 + d2 * i2 as f64);
                Rectangle::new([(x - 0.5 * d1, y - 0.5 * d2), (x + 0.5 * d1, y + 0.5 * d2)], color_of(c).filled())
            }))
            .map_err(|e| err(&e))?;
    } else {
        let ys: Vec<f64> = cells
            .iter()
            .map(|c| match c {
                Cell::Number(v) => v.unwrap_or(f64::NAN),
                Cell::Category(s) => {
                    categories.iter().position(|(k, _)| *k == s.as_str()).map_or(f64::NAN, |p| p as f64)
                }
            })
            .collect();
        let finite: Vec<f64> = ys.iter().copied().filter(|v| v.is_finite()).collect();
        let (ylo, yhi) = finite.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
        let (ylo, yhi) = if ylo.is_finite() {
            (ylo - 0.05 * (yhi - ylo).max(1e-9), yhi + 0.05 * (yhi - ylo).max(1e-9))
        } else {
            (-1.0, 1.0)
        };
        let mut chart = ChartBuilder::on(&main)
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(a0.min(a1)..a0.max(a1).max(a0.min(a1) + 1e-9), ylo..yhi)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(k1.as_str())
            .y_desc(value_label)
            .label_style((FONT_FAMILY, 16))
            .axis_desc_style((FONT_FAMILY, 18))
            .draw()
            .map_err(|e| err(&e))?;
        chart
            .draw_series(
                ys.iter()
                    .zip(cells)
                    .enumerate()
                    .filter(|(_, (y, _))| y.is_finite())
                    .map(|(i, (y, c))| Circle::new((a0 + d1 * i as f64, *y), 3, color_of(c).filled())),
            )
            .map_err(|e| err(&e))?;
    }

    // Legend or colour bar.
    if categories.is_empty() {
        let bar = side.margin(60, 60, 10, 40);
        let (w, h) = bar.dim_in_pixel();
        for py in 0..h {
            let f = 1.0 - py as f64 / h.max(1) as f64;
            bar.draw(&Rectangle::new([(0, py as i32), (24, py as i32 + 1)], ramp(f).filled())).map_err(|e| err(&e))?;
        }
        let _ = w;
        let style = (FONT_FAMILY, 15).into_font();
        bar.draw_text(&format!("{hi:.3e}"), &style.color(&BLACK), (30, 0)).map_err(|e| err(&e))?;
        bar.draw_text(&format!("{lo:.3e}"), &style.color(&BLACK), (30, h as i32 - 16)).map_err(|e| err(&e))?;
        bar.draw_text(value_label, &style.color(&BLACK), (30, h as i32 / 2)).map_err(|e| err(&e))?;
    } else {
        let style = (FONT_FAMILY, 13).into_font();
        for (k, (label, count)) in categories.iter().take(24).enumerate() {
            let y = 60 + 30 * k as i32;
            let color = color_of(&Cell::Category(label.to_string()));
            side.draw(&Rectangle::new([(6, y), (22, y + 16)], color.filled())).map_err(|e| err(&e))?;
            side.draw_text(&format!("{label} ({count})"), &style.color(&BLACK), (28, y)).map_err(|e| err(&e))?;
        }
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
