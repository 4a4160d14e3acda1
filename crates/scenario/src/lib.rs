//! # rotpend-scenario
//!
//! Scenarios: a model, a start and how to simulate it, read from a TOML file or a preset,
//! with `--set` overrides, validated into core types with errors that name the key.
//!
//! A scenario is read once ([`load`]) into a [`Scenario`]; numbers are then read and changed by
//! key without any text ([`Scenario::number`], [`Scenario::with_numbers`]), which is how a sweep
//! sets each grid point.
//!
//! ```
//! use rotpend_scenario::{Preset, Source, load, keys};
//! let base = load(&Source::Preset(Preset::get(3).unwrap()), &[]).unwrap();
//! let key = keys::find_number("model.pole_rate").unwrap();
//! let faster = base.with_numbers(&[(key, 2.0 * std::f64::consts::PI)]).unwrap();
//! assert_eq!(faster.params.pole_rate, std::f64::consts::TAU);
//! assert_eq!(faster.number("model.pole_rate").unwrap(), std::f64::consts::TAU);
//! ```

mod error;
pub mod examples;
pub mod expr;
pub mod file;
pub mod key_table;
pub mod keys;
mod load;
mod names;
pub mod presets;
pub mod rate_expr;
mod resolve;

use rotpend_core::model::{ModelParams, State};
use rotpend_core::simulate::RunSpec;

pub use error::{KeyError, Problem, ScenarioError};
pub use examples::{EXAMPLES, Example};
use file::{Num, ScenarioFile};
pub use load::{Source, apply_override, load};
pub use presets::{PRESETS, Preset};
pub use resolve::{DEFAULT_RK4_STEP, resolve};

/// A fully resolved scenario: every default filled in, every value validated.
///
/// Two scenarios are equal when they simulate the same thing (name, parameters, start,
/// sampling and integrator), whatever their files left to defaults.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name of the run (a plain file name: no path separators).
    pub name: String,
    /// The model's parameters.
    pub params: ModelParams,
    /// The start.
    pub initial: State,
    /// Sampling and integrator.
    pub spec: RunSpec,
    /// The file as given (with overrides), defaults still open: a changed mass still sets the
    /// default inertia `m l²/12` when the file gave none.
    source: ScenarioFile,
}

impl PartialEq for Scenario {
    fn eq(&self, other: &Self) -> bool {
        (&self.name, &self.params, &self.initial, &self.spec)
            == (&other.name, &other.params, &other.initial, &other.spec)
    }
}

impl Scenario {
    /// The resolved value of a numeric key (defaults filled in).
    pub fn number(&self, path: &str) -> Result<f64, KeyError> {
        let key = keys::find_number(path)?;
        let mut file = self.to_file();
        key.slot(&mut file)
            .and_then(|slot| slot.map(|n| n.0))
            .ok_or_else(|| KeyError::new(path, "is not used by this scenario"))
    }

    /// This scenario with numeric keys set (in order) and resolved again, as if the file had
    /// said so; no text is parsed. Errors name the key, as for a file.
    pub fn with_numbers(&self, values: &[(&keys::Key, f64)]) -> Result<Scenario, KeyError> {
        let mut file = self.source.clone();
        for (key, v) in values {
            keys::displace_shorthand(&mut file, key.path);
            let slot = key.slot(&mut file).ok_or_else(|| KeyError::new(key.path, "is not a number"))?;
            *slot = Some(Num(*v));
        }
        resolve(file, &self.name)
    }

    /// Sets one numeric key by path; see [`Scenario::with_numbers`].
    pub fn set_number(&mut self, path: &str, value: f64) -> Result<(), KeyError> {
        *self = self.with_numbers(&[(keys::find_number(path)?, value)])?;
        Ok(())
    }
}
