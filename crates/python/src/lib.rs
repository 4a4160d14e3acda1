//! The native half of the `rotpend` Python package (`rotpend._rotpend`): scenarios, simulation,
//! analysis and sweeps on the Rust engine, numpy arrays at the boundary. Long calls run with the
//! interpreter released; `simulate`, `sweep` and `lyapunov` answer Ctrl-C within about 100 ms
//! (`interrupt.rs`), the others (`save`, `animate`, `equilibria`, `bifurcation`) when they end.
//!
//! The Python layer (`python/rotpend/__init__.py`) wraps these in the documented API.

mod analysis;
mod errors;
mod interrupt;
mod scenario;
mod simulate;
mod sweep;

use pyo3::prelude::*;

#[pymodule]
fn _rotpend(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    m.add("IntegrationError", py.get_type::<errors::IntegrationError>())?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<sweep::SweepPart>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::save, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::animate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::time_simulate_in_rust, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::equilibria, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::bifurcation, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::lyapunov, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::merge, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::_part_from_state, m)?)?;
    m.add("COLUMNS", rotpend_app::output::trajectory::COLUMNS.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
