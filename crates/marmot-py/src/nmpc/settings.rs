//! The solver settings a user may change ([`SolverSettings`]), by name,
//! over the defaults the tube-nmpc kind solves with.

use control::nmpc::SolverSettings;

use crate::Error;

/// The most iterations a setting may ask for.
pub const MAX_ITERATIONS: f64 = 1e6;

/// The settings named in `given` (name, value) over the defaults.
///
/// # Errors
/// An unknown name (the known ones listed), a value not positive and
/// finite, an iteration count not a whole number in `1..=10^6`, or a
/// `penalty_growth` not above 1.
pub fn settings(given: &[(String, f64)]) -> Result<SolverSettings, Error> {
    let mut s = SolverSettings::default();
    for (name, v) in given {
        let at = |e: String| Error(format!("solver.{name}: {e}"));
        if !(v.is_finite() && *v > 0.0) {
            return Err(at(format!("{v}: need a positive finite number")));
        }
        match name.as_str() {
            "tolerance" => s.tolerance = *v,
            "initial_tolerance" => s.initial_tolerance = *v,
            "constraint_tolerance" => s.constraint_tolerance = *v,
            "initial_penalty" => s.initial_penalty = *v,
            "penalty_growth" if *v > 1.0 => s.penalty_growth = *v,
            "penalty_growth" => return Err(at(format!("{v}: the penalty must grow (> 1)"))),
            "max_inner_iterations" => s.max_inner_iterations = count(*v).map_err(at)?,
            "max_outer_iterations" => s.max_outer_iterations = count(*v).map_err(at)?,
            _ => {
                return Err(Error(format!(
                    "solver: unknown setting `{name}` (known: tolerance, initial_tolerance, constraint_tolerance, max_inner_iterations, max_outer_iterations, initial_penalty, penalty_growth)"
                )))
            }
        }
    }
    Ok(s)
}

fn count(v: f64) -> Result<usize, String> {
    if v.fract() == 0.0 && (1.0..=MAX_ITERATIONS).contains(&v) {
        Ok(v as usize)
    } else {
        Err(format!(
            "{v}: need a whole number of iterations, 1 to {MAX_ITERATIONS}"
        ))
    }
}
