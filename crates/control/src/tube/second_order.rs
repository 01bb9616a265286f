//! The tube design of Lemma D.1 for `ẋ = v, v̇ = f(x, v) + G u + δ` (D.1),
//! with the model's state stacked as `[x; v]` (`2n` states, `n` inputs).
//!
//! * `L_e`, `L_v`: Lipschitz constants of `f` in `x` and in `v` over
//!   `X × V` (sup of the spectral norms of `∂f/∂x`, `∂f/∂v`), `L = max` of them.
//! * `G̲` (D.3): `λ_min((G + Gᵀ)/2) ≥ G̲ > 0`, `G = ∂v̇/∂u`.
//! * `ρ > L/2`, `k > (1 + (1 + 2ρ) L)/G̲` (D.9); `α₁ = 1 − L/(2ρ)`,
//!   `α₂ = k G̲ − 1 − (1 + 2ρ) L` (D.11); radii `δ̃/min{α₁, α₂}` of `Ω₁` and
//!   `2δ̃/min{α₁, α₂}` of `Ω₂` (D.10); `κ = −k (e − ē) − k (v − v̄)` (D.8).
//! * `X̄ = X ⊖ Ω₁`, `V̄ = V ⊖ Ω₂`, `Ū = U ⊖ K(Ω₁ ⊕ Ω₂)` (D.15), where
//!   `K(Ω₁ ⊕ Ω₂) = B(0, 3 k r)`: the thesis's (conservative) choice; the
//!   proof gives `‖u − ū‖ = k ‖ζ₂‖ ≤ k r` (see `docs/tube.md`).

use dynamics::{Jacobians, Model};

use crate::tube::constants::{Constant, ConstantId};
use crate::tube::design::{DesignKind, TubeDesign};
use crate::tube::error::{SetName, TubeError};
use crate::tube::estimate::{checked_given, positive_lower_bound, upper_bound, Domain, Probe};
use crate::tube::feedback::TubeFeedback;
use crate::tube::first_order::{check_set, disturbance_bound};
use crate::tube::measures::{spectral_norm, symmetric_part_min_eigenvalue};
use crate::tube::sampling::Sampling;
use crate::tube::sets::{BoxSet, Disturbance, Region};

/// How `k` and `ρ` of (D.9) are chosen.
#[derive(Clone, Debug, PartialEq)]
pub enum SecondOrderGain {
    /// Use these; the design is refused unless they satisfy (D.9).
    Given {
        /// The gain `k`.
        k: f64,
        /// The weight `ρ`.
        rho: f64,
    },
    /// The smallest `k` (with `ρ = L/(2(1 − a))`, `a = δ̃/r`) whose `Ω₁` has
    /// this radius; needs `r > δ̃` since `α₁ < 1`.
    ForRadius(f64),
}

/// A second-order tube design problem (App. D).
#[derive(Clone, Debug)]
pub struct SecondOrderProblem<'a, M> {
    /// The nominal dynamics (D.2), state `[x; v]`, evaluated at `t = 0`.
    pub model: &'a M,
    /// The position set `X` (a box).
    pub position_set: BoxSet,
    /// The velocity set `V` (the thesis: `‖v‖₂ ≤ ṽ`).
    pub velocity_set: Region,
    /// The input set `U` (the thesis: `‖u‖₂ ≤ ũ`).
    pub input_set: Region,
    /// The bound on the disturbance of `v̇`.
    pub disturbance: Disturbance,
    /// `L_e` if given.
    pub lipschitz_position: Option<f64>,
    /// `L_v` if given.
    pub lipschitz_velocity: Option<f64>,
    /// `G̲` if given.
    pub g_lower: Option<f64>,
    /// How `k`, `ρ` are chosen.
    pub gain: SecondOrderGain,
    /// How estimated constants are sampled.
    pub sampling: Sampling,
}

/// The points where the form (D.1a) is checked: centre, corners, 16 samples.
const STRUCTURE_SAMPLES: usize = 16;

impl<'a, M: Model> SecondOrderProblem<'a, M> {
    /// A problem with every constant estimated and default sampling.
    pub fn new(
        model: &'a M,
        position_set: BoxSet,
        velocity_set: Region,
        input_set: Region,
        disturbance: Disturbance,
        gain: SecondOrderGain,
    ) -> Self {
        SecondOrderProblem {
            model,
            position_set,
            velocity_set,
            input_set,
            disturbance,
            lipschitz_position: None,
            lipschitz_velocity: None,
            g_lower: None,
            gain,
            sampling: Sampling::default(),
        }
    }

    /// Designs the tubes `Ω₁`, `Ω₂`, the gains and the tightened sets.
    ///
    /// Errors as [`FirstOrderProblem::design`](crate::tube::FirstOrderProblem::design),
    /// plus a model not of the form (D.1), Assumption D.2 failing, and (D.9).
    pub fn design(&self) -> Result<TubeDesign, TubeError> {
        let n = self.check()?;
        let delta = disturbance_bound(&self.disturbance, n)?;
        let x = Region::Box(self.position_set.clone());
        let domain = Domain {
            regions: vec![&x, &self.velocity_set, &self.input_set],
            names: vec!["x", "v", "u"],
        };
        let mut probe = Probe::new(self.model);
        self.check_structure(n, &domain, &mut probe)?;
        let block = |j: &Jacobians, col: usize| j.a.view((n, col), (n, n)).clone_owned();
        let l_e = upper_bound(
            ConstantId::LipschitzPosition,
            self.lipschitz_position,
            &self.sampling,
            &domain,
            "‖∂f/∂x‖₂ over X × V × U",
            |z| spectral_norm(&block(probe.at(z), 0)),
        )?;
        let l_v = upper_bound(
            ConstantId::LipschitzVelocity,
            self.lipschitz_velocity,
            &self.sampling,
            &domain,
            "‖∂f/∂v‖₂ over X × V × U",
            |z| spectral_norm(&block(probe.at(z), n)),
        )?;
        let l = l_e.value.max(l_v.value);
        let g = positive_lower_bound(
            ConstantId::GLower,
            self.g_lower,
            &self.sampling,
            &domain,
            "(D.3) -λ_min((G + Gᵀ)/2), G = ∂v̇/∂u,",
            "D.2",
            |z| symmetric_part_min_eigenvalue(&probe.at(z).b.rows(n, n).clone_owned()),
        )?;
        let (k, rho) = choose_gains(&self.gain, delta.value, l, g.value)?;
        let gain = k.value;
        let alpha1 = 1.0 - l / (2.0 * rho.value);
        let alpha2 = gain * g.value - 1.0 - (1.0 + 2.0 * rho.value) * l;
        let radius = delta.value / alpha1.min(alpha2);
        let margin = 3.0 * gain * radius;
        let empty = |set, equation, by_label| {
            move |s| TubeError::EmptySet {
                set,
                equation,
                by_label,
                shortfall: s,
            }
        };
        let tightened_state =
            (self.position_set.shrink(radius)).map_err(empty(SetName::State, "(D.15a)", "r"))?;
        let tightened_velocity = (self.velocity_set.shrink(2.0 * radius)).map_err(empty(
            SetName::Velocity,
            "(D.15b)",
            "2r",
        ))?;
        let tightened_input =
            (self.input_set.shrink(margin)).map_err(empty(SetName::Input, "(D.15c)", "3k·r"))?;
        let constants = vec![
            delta,
            l_e,
            l_v,
            Constant::computed(ConstantId::LipschitzMax, l, "L = max{L_e, L_v}"),
            g,
            k,
            rho,
            Constant::computed(ConstantId::Alpha1, alpha1, "(D.11): 1 − L/(2ρ)"),
            Constant::computed(ConstantId::Alpha2, alpha2, "(D.11): k G̲ − 1 − (1 + 2ρ) L"),
            Constant::computed(ConstantId::Radius, radius, "(D.10a): δ̃ / min{α₁, α₂}"),
            Constant::computed(
                ConstantId::VelocityRadius,
                2.0 * radius,
                "(D.10b): 2δ̃ / min{α₁, α₂}",
            ),
            Constant::computed(
                ConstantId::InputMargin,
                margin,
                "(D.15c): K(Ω₁ ⊕ Ω₂) = B(0, 3 k r)",
            ),
        ];
        Ok(TubeDesign {
            kind: DesignKind::SecondOrder,
            constants,
            radius,
            velocity_radius: Some(2.0 * radius),
            input_margin: margin,
            state_set: self.position_set.clone(),
            tightened_state,
            velocity_set: Some(self.velocity_set.clone()),
            tightened_velocity: Some(tightened_velocity),
            input_set: self.input_set.clone(),
            tightened_input,
            feedback: TubeFeedback::PositionVelocity { gain },
        })
    }

    /// Dimensions and sets; returns `n`.
    fn check(&self) -> Result<usize, TubeError> {
        let (states, n) = (self.model.state_dim(), self.model.input_dim());
        if states != 2 * n {
            return Err(TubeError::InputCount {
                equation: "(D.1)",
                states,
                inputs: n,
                needed: states / 2,
            });
        }
        let p = &self.position_set;
        check_set(SetName::State, n, p.dim(), p.is_valid())?;
        let v = &self.velocity_set;
        check_set(SetName::Velocity, n, v.dim(), v.is_valid())?;
        let u = &self.input_set;
        check_set(SetName::Input, n, u.dim(), u.is_valid())?;
        Ok(n)
    }

    /// (D.1a): the first `n` rows of the model are `ẋ = v`, checked at the
    /// centre, the corners and a few samples of `X × V × U`.
    fn check_structure(
        &self,
        n: usize,
        domain: &Domain<'_>,
        probe: &mut Probe<'_, M>,
    ) -> Result<(), TubeError> {
        let points = Sampling {
            samples: STRUCTURE_SAMPLES,
            starts: 0,
            ..self.sampling.clone()
        };
        let worst = points
            .maximise(&domain.regions, |z| {
                match kinematics_mismatch(n, probe.at(z)) {
                    Some((.., found, expected)) => (found - expected).abs(),
                    None => 0.0,
                }
            })
            .map_err(|e| TubeError::NonFinite {
                set: SetName::State,
                at: domain.split(&e.at),
            })?;
        match kinematics_mismatch(n, probe.at(&worst.at)) {
            Some((row, var, col, found, expected)) => Err(TubeError::NotSecondOrder {
                row: row + 1,
                var,
                col: col + 1,
                found,
                expected,
                at: domain.split(&worst.at),
            }),
            None => Ok(()),
        }
    }
}

/// The first entry of the rows of `ẋ` whose derivative is not that of
/// `ẋ = v`: `(row, variable, column, found, expected)`.
fn kinematics_mismatch(n: usize, j: &Jacobians) -> Option<(usize, &'static str, usize, f64, f64)> {
    for row in 0..n {
        for col in 0..2 * n {
            let expected = if col == n + row { 1.0 } else { 0.0 };
            let found = j.a[(row, col)];
            if (found - expected).abs() > 1e-12 {
                let (var, c) = if col < n { ("x", col) } else { ("v", col - n) };
                return Some((row, var, c, found, expected));
            }
        }
        for col in 0..n {
            if j.b[(row, col)].abs() > 1e-12 {
                return Some((row, "u", col, j.b[(row, col)], 0.0));
            }
        }
    }
    None
}

/// `k`, `ρ`: checked against (D.9), or the smallest pair for a target radius.
fn choose_gains(
    choice: &SecondOrderGain,
    delta: f64,
    l: f64,
    g: f64,
) -> Result<(Constant, Constant), TubeError> {
    match *choice {
        SecondOrderGain::Given { k, rho } => {
            let rho = checked_given(ConstantId::Rho, rho, rho > 0.0, "finite and > 0")?;
            if rho.value <= l / 2.0 {
                return Err(TubeError::RhoTooSmall {
                    rho: rho.value,
                    bound: l / 2.0,
                });
            }
            let k = checked_given(ConstantId::Gain, k, k > 0.0, "finite and > 0")?;
            let bound = (1.0 + (1.0 + 2.0 * rho.value) * l) / g;
            if k.value <= bound {
                return Err(TubeError::GainTooSmall {
                    equation: "(D.9)",
                    gain: k.value,
                    bound_text: "(1 + (1 + 2 rho) L)/G_lower",
                    bound,
                });
            }
            Ok((k, rho))
        }
        SecondOrderGain::ForRadius(r) => {
            let a = delta / r;
            if !(r.is_finite() && r > 0.0 && delta > 0.0 && a < 1.0) {
                return Err(TubeError::RadiusUnattainable {
                    radius: r,
                    reason: format!("(D.10a) needs r > δ̃ = {delta} > 0, since α₁ = 1 − L/(2ρ) < 1"),
                });
            }
            // α₁ = a fixes the smallest ρ; α₂ = a then the smallest k.
            let rho = if l > 0.0 { l / (2.0 * (1.0 - a)) } else { 1.0 };
            let k = (a + 1.0 + (1.0 + 2.0 * rho) * l) / g;
            let method = format!("(D.10a)-(D.11) solved for r = {r}: α₁ = α₂ = δ̃/r");
            Ok((
                Constant::computed(ConstantId::Gain, k, method.clone()),
                Constant::computed(ConstantId::Rho, rho, method),
            ))
        }
    }
}
