//! The report's ten scenarios (§7.2), in the report's own numbering.

/// One of the report's scenarios.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preset {
    /// 1 … 10.
    pub number: u8,
    /// Ω as written in the report.
    pub pole_rate: &'static str,
    /// θ1(0), θ2(0) as written in the report; the rates start at 0.
    pub start: (&'static str, &'static str),
    /// c1 = c2 (absolute form, c12 = 0), N·m·s/rad.
    pub damping: f64,
}

const SWINGING: (&str, &str) = ("pi/3", "pi/2");
const INVERTED: (&str, &str) = ("pi", "pi");

/// All ten, in order.
pub const PRESETS: [Preset; 10] = [
    Preset { number: 1, pole_rate: "0", start: SWINGING, damping: 0.0 },
    Preset { number: 2, pole_rate: "0", start: SWINGING, damping: 2.0 },
    Preset { number: 3, pole_rate: "pi", start: SWINGING, damping: 0.0 },
    Preset { number: 4, pole_rate: "pi", start: SWINGING, damping: 2.0 },
    Preset { number: 5, pole_rate: "pi", start: INVERTED, damping: 0.0 },
    Preset { number: 6, pole_rate: "pi", start: INVERTED, damping: 2.0 },
    Preset { number: 7, pole_rate: "2*pi", start: SWINGING, damping: 0.0 },
    Preset { number: 8, pole_rate: "2*pi", start: SWINGING, damping: 2.0 },
    Preset { number: 9, pole_rate: "2*pi", start: INVERTED, damping: 0.0 },
    Preset { number: 10, pole_rate: "2*pi", start: INVERTED, damping: 2.0 },
];

impl Preset {
    /// Looks a preset up by its number, with an error that lists the valid ones.
    pub fn get(number: u8) -> Result<&'static Preset, String> {
        PRESETS
            .iter()
            .find(|p| p.number == number)
            .ok_or_else(|| format!("--preset: no preset {number}; the report's scenarios are numbered 1 to 10"))
    }

    /// `report-NN`.
    pub fn name(&self) -> String {
        format!("report-{:02}", self.number)
    }

    /// The scenario as an editable TOML file: every key written out with its unit, so that
    /// `rotpend run` on it reproduces `rotpend run --preset N` exactly.
    pub fn to_toml(&self) -> String {
        let (t1, t2) = self.start;
        let c = self.damping;
        format!(
            r#"# The report's scenario {number} (§7.2): Ω = {omega}, start ({t1}, {t2}), c1 = c2 = {c}.
name = "{name}"

[model]
g = 9.81                 # m/s²
pole_rate = "{omega}"{pad} # Ω, rad/s

[model.link1]            # a uniform rod: a = l/2, j = m l²/12, axial = 0 unless given
m = 1.0                  # kg
l = 1.0                  # m

[model.link2]
m = 1.0                  # kg
l = 1.0                  # m

[model.damping]
kind = "absolute"        # "absolute" (c1, c2, c12) | "joint" (c1, c2) | "matrix" (matrix = [[..,..],[..,..]])
c1 = {c:?}                 # N·m·s/rad
c2 = {c:?}                 # N·m·s/rad
c12 = 0.0                # N·m·s/rad

[initial]
theta1 = "{t1}"{pad1} # rad from straight down
theta2 = "{t2}"{pad2} # rad
theta1_dot = 0.0         # rad/s
theta2_dot = 0.0         # rad/s

[simulate]
t_end = 20.0             # s
dt_out = 0.01            # s
integrator = "dop853"    # "rk4" | "dopri5" | "dop853" | "vern7" | "vern9" | "auto"
rtol = 1e-10
atol = 1e-10
"#,
            number = self.number,
            name = self.name(),
            omega = self.pole_rate,
            pad = " ".repeat(12usize.saturating_sub(self.pole_rate.len())),
            pad1 = " ".repeat(15usize.saturating_sub(t1.len())),
            pad2 = " ".repeat(15usize.saturating_sub(t2.len())),
        )
    }

    /// A one-line description for `rotpend presets`.
    pub fn describe(&self) -> String {
        let (t1, t2) = self.start;
        let damping = if self.damping == 0.0 { "none".to_string() } else { format!("c1 = c2 = {}", self.damping) };
        format!(
            "{:>2}  {:<10} Ω = {:<5} start (θ1, θ2) = ({t1}, {t2}), at rest  damping: {damping}",
            self.number,
            self.name(),
            self.pole_rate
        )
    }
}
