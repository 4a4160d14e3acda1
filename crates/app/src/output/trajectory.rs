//! `trajectory.csv`: one row per output time, streamed to disk.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use anyhow::{Context, Result};
use rotpend_core::simulate::Sample;

/// The header, in SI units: see the README's column table.
pub const HEADER: &str = "t,theta1,theta2,theta1_dot,theta2_dot,theta1_ddot,theta2_ddot,kinetic,potential,energy,jacobi,motor_torque,motor_power,motor_work,dissipated_work";

/// The columns, in order: the header's names.
pub const COLUMNS: [&str; 15] = [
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
];

/// One sample's row, in the order of [`COLUMNS`].
pub fn row(s: &Sample) -> [f64; 15] {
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
        e.jacobi,
        s.motor_torque,
        s.motor_power,
        s.motor_work,
        s.dissipated_work,
    ]
}

/// Writes rows as they come; numbers in full (round-trip) precision.
pub struct TrajectoryWriter {
    out: BufWriter<File>,
}

impl TrajectoryWriter {
    /// Creates the file and writes the header.
    pub fn create(path: &Path) -> Result<Self> {
        let file = File::create(path).with_context(|| format!("{}: cannot create", path.display()))?;
        let mut out = BufWriter::with_capacity(1 << 16, file);
        writeln!(out, "{HEADER}")?;
        Ok(Self { out })
    }

    /// Appends one sample.
    pub fn write(&mut self, s: &Sample) -> std::io::Result<()> {
        for (i, v) in row(s).iter().enumerate() {
            if i > 0 {
                self.out.write_all(b",")?;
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
    }
}
