//! The grid of a sweep: its axes over numeric scenario keys, the points and the shards.

use std::fmt::Write;

use anyhow::{Result, anyhow, bail};
use rotpend_scenario::expr::quote;
use rotpend_scenario::keys::{self, Key};
use serde::{Deserialize, Serialize};

use crate::commands::common::number;

/// Most grid points one sweep may have.
pub const MAX_POINTS: u64 = 100_000_000;

/// One grid axis: `n` values from `from` to `to`, ends included.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// The scenario key, by dotted path.
    pub key: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values, ≥ 1.
    pub n: usize,
}

impl Axis {
    /// The `i`-th value.
    pub fn value(&self, i: usize) -> f64 {
        if self.n == 1 { self.from } else { self.from + (self.to - self.from) * i as f64 / (self.n - 1) as f64 }
    }

    /// `KEY=FROM:TO:N`, the key checked against the scenario's numeric keys.
    pub fn parse(text: &str) -> Result<Axis> {
        let (key, range) = text
            .split_once('=')
            .ok_or_else(|| anyhow!("--grid {}: expected KEY=FROM:TO:N, e.g. initial.theta1=-pi:pi:256", quote(text)))?;
        let key = key.trim();
        let found = keys::find(key).map_err(|e| anyhow!("--grid {}: {e}", quote(text)))?;
        if !found.is_number() {
            bail!("--grid {}: {key} is not a number and cannot be swept", quote(text));
        }
        let parts: Vec<&str> = range.split(':').collect();
        let [from, to, n] = parts[..] else { bail!("--grid {}: expected KEY=FROM:TO:N", quote(text)) };
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| anyhow!("--grid {}: N must be a whole number ≥ 1 (got \"{}\")", quote(text), quote(n)))?;
        if n == 0 {
            bail!("--grid {}: N must be at least 1", quote(text));
        }
        let flag = format!("--grid {key}");
        Ok(Axis { key: key.to_string(), from: number(&flag, from)?, to: number(&flag, to)?, n })
    }
}

/// Axes of at most this many values have their values' text formatted once, in [`Grid::new`]
/// (at most a few MB); longer ones format each point's value as it comes. Shortest round-trip
/// formatting of the two values is a large part of a short run's cost in a sweep (see
/// docs/performance.md, Measurement notes).
const LABELLED_VALUES: usize = 1 << 16;

/// The axes of a sweep with their keys looked up once.
pub struct Grid {
    /// The axes, first varying fastest.
    pub axes: Vec<Axis>,
    keys: Vec<&'static Key>,
    /// Each axis's values as the CSV writes them (`{:?}`: the shortest text that reads back as
    /// the value), or nothing for an axis of more than [`LABELLED_VALUES`] values.
    labels: Vec<Vec<String>>,
}

impl Grid {
    /// One or two distinct axes, at most [`MAX_POINTS`] points.
    pub fn new(axes: Vec<Axis>) -> Result<Grid> {
        if axes.is_empty() || axes.len() > 2 {
            bail!("--grid: give one or two axes (got {})", axes.len());
        }
        if axes.len() == 2 && axes[0].key == axes[1].key {
            bail!("--grid: the two axes must be different keys (both {})", axes[0].key);
        }
        if let Some(a) = axes.iter().find(|a| a.n == 0 || !(a.from.is_finite() && a.to.is_finite())) {
            bail!("--grid {}: N must be at least 1 and the ends finite (got {}:{}:{})", a.key, a.from, a.to, a.n);
        }
        let total = axes.iter().try_fold(1u64, |t, a| t.checked_mul(a.n as u64)).filter(|t| *t <= MAX_POINTS);
        if total.is_none() {
            bail!("--grid: more than {MAX_POINTS} points");
        }
        let keys = axes.iter().map(|a| keys::find_number(&a.key)).collect::<Result<_, _>>()?;
        let labels = axes
            .iter()
            .map(|a| {
                if a.n <= LABELLED_VALUES {
                    (0..a.n).map(|i| format!("{:?}", a.value(i))).collect()
                } else {
                    Vec::new()
                }
            })
            .collect();
        Ok(Grid { axes, keys, labels })
    }

    /// Number of points.
    pub fn total(&self) -> u64 {
        self.axes.iter().map(|a| a.n as u64).product()
    }

    /// The keys and values of point `index` (the first axis varies fastest).
    pub fn point(&self, index: u64) -> Vec<(&'static Key, f64)> {
        self.axes.iter().zip(&self.keys).zip(self.value_indices(index)).map(|((a, k), i)| (*k, a.value(i))).collect()
    }

    /// Which value of each axis point `index` takes (the first axis varies fastest).
    fn value_indices(&self, index: u64) -> impl Iterator<Item = usize> + '_ {
        let mut rest = index as usize;
        self.axes.iter().map(move |a| {
            let i = rest % a.n;
            rest /= a.n;
            i
        })
    }

    /// Appends `,value` for each axis of point `index` to `line` (the CSV row's values, in the
    /// axes' order: `{:?}`, which reads back as exactly the grid value).
    pub fn write_values(&self, index: u64, line: &mut String) {
        for ((a, labels), i) in self.axes.iter().zip(&self.labels).zip(self.value_indices(index)) {
            line.push(',');
            match labels.get(i) {
                Some(text) => line.push_str(text),
                None => {
                    let _ = write!(line, "{:?}", a.value(i));
                }
            }
        }
    }

    /// The corners of the grid (every axis at its first or last value), for checking up front.
    pub fn corners(&self) -> Vec<Vec<(&'static Key, f64)>> {
        let mut out = vec![Vec::new()];
        for (a, k) in self.axes.iter().zip(&self.keys) {
            out = out
                .into_iter()
                .flat_map(|c| {
                    [a.value(0), a.value(a.n - 1)].map(|v| {
                        let mut c = c.clone();
                        c.push((*k, v));
                        c
                    })
                })
                .collect();
        }
        out
    }
}

/// `K/N`: part K (1-based) of N.
pub fn parse_shard(text: &str) -> Result<(usize, usize)> {
    let (k, n) =
        text.split_once('/').ok_or_else(|| anyhow!("--shard: expected K/N such as 3/16 (got \"{}\")", quote(text)))?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| anyhow!("--shard: K must be a whole number (got \"{}\")", quote(k)))?,
        n.trim().parse().map_err(|_| anyhow!("--shard: N must be a whole number (got \"{}\")", quote(n)))?,
    );
    if n == 0 || k == 0 || k > n {
        bail!("--shard: need 1 ≤ K ≤ N (got {k}/{n})");
    }
    Ok((k, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_run_the_first_axis_fastest_and_corners_cover_the_ends() {
        let grid = Grid::new(vec![
            Axis::parse("initial.theta1=0:1:3").unwrap_or_else(|e| panic!("{e}")),
            Axis::parse("model.pole_rate=2:4:2").unwrap_or_else(|e| panic!("{e}")),
        ])
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(grid.total(), 6);
        let values = |i| grid.point(i).iter().map(|(_, v)| *v).collect::<Vec<_>>();
        assert_eq!(values(0), [0.0, 2.0]);
        assert_eq!(values(1), [0.5, 2.0]);
        assert_eq!(values(5), [1.0, 4.0]);
        let corners: Vec<Vec<f64>> = grid.corners().iter().map(|c| c.iter().map(|(_, v)| *v).collect()).collect();
        assert_eq!(corners, [[0.0, 2.0], [0.0, 4.0], [1.0, 2.0], [1.0, 4.0]]);
    }

    #[test]
    fn a_rows_values_are_the_points_values_read_back_exactly_formatted_once_or_as_they_come() {
        // The second axis is longer than LABELLED_VALUES: its values are formatted per point.
        let axis = |key: &str, n| Axis { key: key.into(), from: -std::f64::consts::PI, to: 0.1, n };
        let grid = Grid::new(vec![axis("initial.theta1", 7), axis("initial.theta2", LABELLED_VALUES + 1)])
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(!grid.labels[0].is_empty() && grid.labels[1].is_empty());
        for index in [0, 1, 6, 7, 12_345, grid.total() - 1] {
            let mut line = String::new();
            grid.write_values(index, &mut line);
            let values: Vec<f64> = grid.point(index).iter().map(|(_, v)| *v).collect();
            assert_eq!(line, format!(",{:?},{:?}", values[0], values[1]));
            let read: Vec<f64> = line[1..].split(',').map(|t| t.parse().unwrap_or(f64::NAN)).collect();
            assert_eq!(read, values, "point {index}");
        }
    }

    #[test]
    fn bad_axes_and_shards_say_why() {
        let err = |r: Result<Axis>| r.err().map(|e| e.to_string()).unwrap_or_default();
        assert!(err(Axis::parse("model.damping.kind=0:1:3")).contains("not a number"));
        assert!(err(Axis::parse("model.pole_rat=0:1:3")).contains("did you mean"));
        assert!(err(Axis::parse("model.pole_rate=0:1")).contains("KEY=FROM:TO:N"));
        // A bad end names the key and the text read.
        let bad_end = err(Axis::parse("initial.theta1=nan:1:3"));
        assert!(bad_end.starts_with("--grid initial.theta1: cannot read \"nan\": "), "{bad_end}");
        assert!(err(Axis::parse("model.link1=0:1:3")).contains("is a table, not a value"));
        assert!(parse_shard("3/2").is_err() && parse_shard("0/2").is_err() && parse_shard("x").is_err());
        assert_eq!(parse_shard("2/5").ok(), Some((2, 5)));
        // Regression (review): 2³² × 2³² points wrapped to 0 and passed the size check.
        let huge = |k: &str| Axis { key: k.into(), from: 0.0, to: 1.0, n: 1 << 32 };
        assert!(Grid::new(vec![huge("initial.theta1"), huge("initial.theta2")]).is_err());
    }
}
