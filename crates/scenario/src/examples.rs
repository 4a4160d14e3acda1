//! Named example rigs beyond the report's ten (docs/physics.md §10, §11): a spin-up, a motor, a free
//! pole, a hub offset and dry friction, each runnable with `--preset NAME` and printable with
//! `presets --toml NAME`.

/// One named example.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Example {
    /// The name used by `--preset` and as the run's name.
    pub name: &'static str,
    /// A one-line description for `rotpend presets`.
    pub summary: &'static str,
    /// The scenario file.
    pub toml: &'static str,
}

/// Every example, in the order `rotpend presets` lists them.
pub const EXAMPLES: [Example; 5] = [
    Example {
        name: "spin-up",
        summary: "scenario 3's rods spun up smoothly from rest to 2π rad/s over 5 s",
        toml: r#"# Scenario 3's rods on a pole spun up from rest: Ω rises smoothly from 0 to 2π rad/s in 5 s.
name = "spin-up"

[model]
g = 9.81                 # m/s²

[model.pole]
kind = "ramp"            # "constant" | "ramp" | "harmonic" | "expression" | "free"
from = 0.0               # rad/s
to = "2*pi"              # rad/s
start = 0.0              # s
end = 5.0                # s
shape = "smooth"         # "linear" | "smooth": Ω̇ starts and ends at 0

[model.link1]
m = 1.0                  # kg
l = 1.0                  # m

[model.link2]
m = 1.0                  # kg
l = 1.0                  # m

[initial]
theta1 = "pi/3"          # rad from straight down
theta2 = "pi/2"          # rad

[simulate]
t_end = 20.0             # s
dt_out = 0.01            # s
"#,
    },
    Example {
        name: "motor",
        summary: "a free pole (0.5 kg·m²) started from rest by a DC motor (4 N·m stall, 2π rad/s free speed)",
        toml: r#"# A free pole started from rest by a DC motor: τ = stall_torque·(1 − Ω/free_speed).
name = "motor"

[model]
g = 9.81                 # m/s²

[model.pole]
kind = "free"
inertia = 0.5            # kg·m², pole and hub about the axis
rate = 0.0               # rad/s at t = 0

[model.pole.torque]
kind = "dc_motor"        # "none" | "constant" | "speed_control" | "dc_motor"
stall_torque = 4.0       # N·m
free_speed = "2*pi"      # rad/s

[model.link1]
m = 1.0                  # kg
l = 1.0                  # m

[model.link2]
m = 1.0                  # kg
l = 1.0                  # m

[model.damping]
kind = "absolute"
c1 = 0.2                 # N·m·s/rad
c2 = 0.2                 # N·m·s/rad

[initial]
theta1 = "pi/3"          # rad from straight down
theta2 = "pi/2"          # rad

[simulate]
t_end = 20.0             # s
dt_out = 0.01            # s
"#,
    },
    Example {
        name: "free-pole",
        summary: "a free pole (0.5 kg·m²) spinning at 2π rad/s with no torque: E and L_z are conserved",
        toml: r#"# A free pole with no motor: the links swing out and slow the pole (the figure-skater effect);
# the energy E and the angular momentum L_z about the axis stay constant.
name = "free-pole"

[model]
g = 9.81                 # m/s²

[model.pole]
kind = "free"
inertia = 0.5            # kg·m², pole and hub about the axis
rate = "2*pi"            # rad/s at t = 0

[model.pole.torque]
kind = "none"

[model.link1]
m = 1.0                  # kg
l = 1.0                  # m

[model.link2]
m = 1.0                  # kg
l = 1.0                  # m

[initial]
theta1 = "pi/4"          # rad from straight down
theta2 = "pi/3"          # rad

[simulate]
t_end = 20.0             # s
dt_out = 0.01            # s
"#,
    },
    Example {
        name: "hub-offset",
        summary: "scenario 4 (Ω = π, c1 = c2 = 2) with hinge 1 on a 0.25 m arm off the axis",
        toml: r#"# The report's scenario 4 with hinge 1 on an arm 0.25 m from the pole axis: the θ → −θ
# symmetry is gone, and the links settle at an equilibrium leaning outwards.
name = "hub-offset"

[model]
g = 9.81                 # m/s²
pole_rate = "pi"         # Ω, rad/s
hub_offset = 0.25        # m, in the swing plane on the side of positive θ

[model.link1]
m = 1.0                  # kg
l = 1.0                  # m

[model.link2]
m = 1.0                  # kg
l = 1.0                  # m

[model.damping]
kind = "absolute"
c1 = 2.0                 # N·m·s/rad
c2 = 2.0                 # N·m·s/rad

[initial]
theta1 = "pi/3"          # rad from straight down
theta2 = "pi/2"          # rad

[simulate]
t_end = 20.0             # s
dt_out = 0.01            # s
"#,
    },
    Example {
        name: "dry-friction",
        summary: "scenario 3 (Ω = π) with dry friction in the hinges (0.6, 0.4 N·m): it sticks near a tilted equilibrium in finite time",
        toml: r#"# The report's scenario 3 with Coulomb friction in the hinges: the pendulum comes to rest in
# finite time, stuck near the tilted equilibrium (−0.686, −0.852) rad, not on it.
name = "dry-friction"

[model]
g = 9.81                 # m/s²
pole_rate = "pi"         # Ω, rad/s

[model.link1]
m = 1.0                  # kg
l = 1.0                  # m

[model.link2]
m = 1.0                  # kg
l = 1.0                  # m

[model.dry_friction]     # friction torque magnitudes, N·m (static = kinetic)
hinge1 = 0.6             # pole–link 1 hinge
hinge2 = 0.4             # link 1–link 2 hinge

[initial]
theta1 = "pi/3"          # rad from straight down
theta2 = "pi/2"          # rad

[simulate]
t_end = 20.0             # s
dt_out = 0.01            # s
"#,
    },
];

impl Example {
    /// The example called `name`.
    pub fn get(name: &str) -> Option<&'static Example> {
        EXAMPLES.iter().find(|e| e.name == name)
    }
}
