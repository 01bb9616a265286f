//! The trait the integrator solves: `ẋ = f(t, x)`.

/// An ordinary differential equation `ẋ = f(t, x)` on `R^dim`.
///
/// `rhs` may return non-finite values (for example a controller evaluated
/// outside its domain during a trial stage); the integrator then rejects the
/// step and retries with a smaller one. `admissible` is checked on every
/// accepted step and stops the integration with the system's error.
pub trait System {
    /// Why a state is not admissible.
    type Error;

    /// The dimension of the state.
    fn dim(&self) -> usize;

    /// Writes `f(t, x)` into `dx` (both of length [`System::dim`]).
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]);

    /// Checks an accepted state; the default accepts every state.
    fn admissible(&self, _t: f64, _x: &[f64]) -> Result<(), Self::Error> {
        Ok(())
    }
}
