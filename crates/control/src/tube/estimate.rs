//! Given-or-computed constants: a constant the caller gives is checked and
//! used as is; otherwise it is the [`Sampling`] estimate of a supremum (or
//! infimum) over the product of the design's sets, made conservative by the
//! safety factor, and its method string says it is a sampled estimate.

use dynamics::{Jacobians, Model};

use crate::tube::constants::{Constant, ConstantId};
use crate::tube::error::{SetName, TubeError};
use crate::tube::sampling::Sampling;
use crate::tube::sets::Region;

/// The product of sets a constant is estimated over, with the names of its
/// factors for messages (`x`, `u`, `v`).
pub(crate) struct Domain<'a> {
    /// The factors.
    pub regions: Vec<&'a Region>,
    /// Their names.
    pub names: Vec<&'static str>,
}

impl Domain<'_> {
    /// Splits a point of the product into named parts.
    pub fn split(&self, z: &[f64]) -> Vec<(&'static str, Vec<f64>)> {
        let mut start = 0;
        self.regions
            .iter()
            .zip(&self.names)
            .map(|(r, n)| {
                let part = z[start..start + r.dim()].to_vec();
                start += r.dim();
                (*n, part)
            })
            .collect()
    }
}

/// The model's exact Jacobians at points `z = [x; u; …]` of a [`Domain`]
/// whose first factors make up the state (`t = 0`).
pub(crate) struct Probe<'m, M> {
    model: &'m M,
    buffers: Jacobians,
}

impl<'m, M: Model> Probe<'m, M> {
    /// Buffers for `model`.
    pub fn new(model: &'m M) -> Self {
        Probe {
            model,
            buffers: Jacobians::new(model),
        }
    }

    /// `∂f/∂x` (`a`) and `∂f/∂u` (`b`) at `z`.
    pub fn at(&mut self, z: &[f64]) -> &Jacobians {
        let n = self.model.state_dim();
        self.buffers.evaluate(self.model, 0.0, &z[..n], &z[n..]);
        &self.buffers
    }
}

/// An upper bound (`L`, `L_e`, `L_v`): `given` (finite, ≥ 0) or the sampled
/// supremum of `objective` times the safety factor.
pub(crate) fn upper_bound(
    id: ConstantId,
    given: Option<f64>,
    sampling: &Sampling,
    domain: &Domain<'_>,
    what: &str,
    objective: impl FnMut(&[f64]) -> f64,
) -> Result<Constant, TubeError> {
    if let Some(value) = given {
        return checked_given(id, value, value >= 0.0, "finite and >= 0");
    }
    check_safety(sampling)?;
    let e = sampling
        .maximise(&domain.regions, objective)
        .map_err(|e| non_finite(domain, &e.at))?;
    Ok(Constant::computed(
        id,
        e.value * sampling.safety_factor,
        sampling.describe(what),
    ))
}

/// A positive lower bound (`J̲`, `G̲`): `given` (finite, > 0) or the sampled
/// infimum of `objective` divided by the safety factor; an infimum `≤ 0`
/// means the assumption fails where it was found.
#[allow(clippy::too_many_arguments)]
pub(crate) fn positive_lower_bound(
    id: ConstantId,
    given: Option<f64>,
    sampling: &Sampling,
    domain: &Domain<'_>,
    what: &str,
    assumption: &'static str,
    mut objective: impl FnMut(&[f64]) -> f64,
) -> Result<Constant, TubeError> {
    if let Some(value) = given {
        return checked_given(id, value, value > 0.0, "finite and > 0");
    }
    check_safety(sampling)?;
    let e = sampling
        .maximise(&domain.regions, |z| -objective(z))
        .map_err(|e| non_finite(domain, &e.at))?;
    let infimum = -e.value;
    if infimum <= 0.0 {
        return Err(TubeError::AssumptionFails {
            assumption,
            quantity: what_quantity(id),
            value: infimum,
            at: domain.split(&e.at),
        });
    }
    Ok(Constant::computed(
        id,
        infimum / sampling.safety_factor,
        sampling.describe(what),
    ))
}

/// The safety factor must not make an estimate less conservative.
fn check_safety(sampling: &Sampling) -> Result<(), TubeError> {
    let s = sampling.safety_factor;
    if s.is_finite() && s >= 1.0 {
        Ok(())
    } else {
        Err(TubeError::SafetyFactor(s))
    }
}

/// A given constant, checked.
pub(crate) fn checked_given(
    id: ConstantId,
    value: f64,
    in_range: bool,
    requirement: &'static str,
) -> Result<Constant, TubeError> {
    if value.is_finite() && in_range {
        Ok(Constant::given(id, value))
    } else {
        Err(TubeError::InvalidConstant {
            id,
            value,
            requirement,
        })
    }
}

fn what_quantity(id: ConstantId) -> &'static str {
    match id {
        ConstantId::GLower => "min lambda_min((G + G^T)/2)",
        _ => "min lambda_min((J + J^T)/2)",
    }
}

fn non_finite(domain: &Domain<'_>, at: &[f64]) -> TubeError {
    TubeError::NonFinite {
        set: SetName::State,
        at: domain.split(at),
    }
}
