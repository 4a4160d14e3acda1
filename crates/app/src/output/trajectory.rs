//! `trajectory.csv`: one row per output time, streamed to disk.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use anyhow::{Context, Result};
use rotpend_core::simulate::Sample;

/// The header, in SI units: docs/outputs.md explains each column.
pub const HEADER: &str = "t,theta1,theta2,theta1_dot,theta2_dot,theta1_ddot,theta2_ddot,kinetic,potential,energy,jacobi,motor_torque,motor_power,motor_work,dissipated_work,pole_angle,pole_rate,angular_momentum,hinge1_stuck,hinge2_stuck";

/// The columns, in order: the header's names.
pub const COLUMNS: [&str; 20] = [
    "t",
    "theta1",
    "theta2",
    "theta1_dot",
    "theta2_dot",
    "theta1_ddot",
    "theta2_ddot",
    "kinetic",
    "potential",
    "energy",
    "jacobi",
    "motor_torque",
    "motor_power",
    "motor_work",
    "dissipated_work",
    "pole_angle",
    "pole_rate",
    "angular_momentum",
    "hinge1_stuck",
    "hinge2_stuck",
];

/// The index of the `jacobi` column.
const JACOBI: usize = 10;

/// One sample's row, in the order of [`COLUMNS`]; `jacobi` is NaN when Ω varies
/// (`constant_rate` false), where h is not defined; the stuck flags are 0 or 1.
pub fn row(s: &Sample, constant_rate: bool) -> [f64; 20] {
    let st = &s.state;
    let e = &s.energies;
    [
        s.t,
        st.theta1,
        st.theta2,
        st.theta1_dot,
        st.theta2_dot,
        s.accelerations[0],
        s.accelerations[1],
        e.kinetic,
        e.potential,
        e.energy,
        if constant_rate { e.jacobi } else { f64::NAN },
        s.motor_torque,
        s.motor_power,
        s.motor_work,
        s.dissipated_work,
        s.pole_angle,
        s.pole_rate,
        s.angular_momentum,
        f64::from(u8::from(s.stuck[0])),
        f64::from(u8::from(s.stuck[1])),
    ]
}

/// Writes rows as they come; numbers in full (round-trip) precision, `jacobi` empty when Ω
/// varies.
pub struct TrajectoryWriter {
    out: BufWriter<File>,
    constant_rate: bool,
}

impl TrajectoryWriter {
    /// Creates the file and writes the header; `constant_rate` says whether h is defined.
    pub fn create(path: &Path, constant_rate: bool) -> Result<Self> {
        let file = File::create(path).with_context(|| format!("{}: cannot create", path.display()))?;
        let mut out = BufWriter::with_capacity(1 << 16, file);
        writeln!(out, "{HEADER}")?;
        Ok(Self { out, constant_rate })
    }

    /// Appends one sample.
    pub fn write(&mut self, s: &Sample) -> std::io::Result<()> {
        for (i, v) in row(s, self.constant_rate).iter().enumerate() {
            if i > 0 {
                self.out.write_all(b",")?;
            }
            if i == JACOBI && !self.constant_rate {
                continue;
            }
            // `{}` on f64 prints the shortest string that parses back to the same value.
            write!(self.out, "{v}")?;
        }
        self.out.write_all(b"\n")
    }

    /// Flushes and closes the file.
    pub fn finish(mut self) -> Result<()> {
        self.out.flush().context("cannot write trajectory.csv")?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_header_names_the_columns() {
        assert_eq!(super::HEADER, super::COLUMNS.join(","));
        assert_eq!(super::COLUMNS[super::JACOBI], "jacobi");
    }
}
