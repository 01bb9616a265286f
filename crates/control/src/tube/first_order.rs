//! The tube design of Lemma 4.1 for `ẋ = f(x, u) + δ`, `‖δ‖₂ ≤ δ̃` (4.1)-(4.2),
//! also used for the vehicle of App. E (Lemma E.1 is Lemma 4.1 for
//! `f(e, u) = 𝐉(e) u`).
//!
//! * `L` (4.11): `‖f(x, u) − f(x̄, u)‖₂ ≤ L ‖x − x̄‖₂` for `x, x̄ ∈ W`, `u ∈ U`.
//!   On the convex box `W`, `L = sup_{W × U} ‖∂f/∂x‖₂` is the smallest such
//!   constant (mean-value inequality along the segment).
//! * `J̲` (4.5): `λ_min((J + Jᵀ)/2) ≥ J̲ > 0` on `W × U`, `J = ∂f/∂u` (4.4)
//!   (with the feedback directions `S`, of `J S`; `S = I` in the thesis).
//! * `k > L / J̲` (4.13); the radius `δ̃ / (k J̲ − L)` of `Ω` (4.14);
//!   `κ = −k S (e − ē)` (4.12).
//! * `W̄ = W ⊖ Ω` (4.18a), `Ū = U ⊖ KΩ` (4.18b), with `KΩ = B(0, k r)`.

use dynamics::Model;

use crate::tube::constants::{Constant, ConstantId};
use crate::tube::design::{DesignKind, TubeDesign};
use crate::tube::error::{SetName, TubeError};
use crate::tube::estimate::{checked_given, positive_lower_bound, upper_bound, Domain, Probe};
use crate::tube::feedback::TubeFeedback;
use crate::tube::measures::{spectral_norm, symmetric_part_min_eigenvalue};
use crate::tube::sampling::Sampling;
use crate::tube::sets::{BoxSet, Disturbance, Region};

/// How the gain `k` of (4.13) is chosen.
#[derive(Clone, Debug, PartialEq)]
pub enum Gain {
    /// Use this `k`; the design is refused unless `k > L/J̲`.
    Given(f64),
    /// The `k` whose tube (4.14) has this radius: `k = (δ̃/r + L)/J̲`.
    ForRadius(f64),
}

/// A first-order tube design problem (Ch. 4, App. E).
#[derive(Clone, Debug)]
pub struct FirstOrderProblem<'a, M> {
    /// The nominal dynamics `f` (4.3), evaluated at `t = 0` for the constants.
    pub model: &'a M,
    /// The state set `W` (a box).
    pub state_set: BoxSet,
    /// The input set `U` (convex: a box or a ball).
    pub input_set: Region,
    /// The disturbance bound (4.2).
    pub disturbance: Disturbance,
    /// `L` if given; otherwise estimated.
    pub lipschitz: Option<f64>,
    /// `J̲` if given; otherwise estimated.
    pub j_lower: Option<f64>,
    /// How `k` is chosen.
    pub gain: Gain,
    /// The diagonal (±1) of `S` in `κ = −k S (e − ē)`; `None` is `S = I`.
    pub feedback_directions: Option<Vec<f64>>,
    /// How estimated constants are sampled.
    pub sampling: Sampling,
}

impl<'a, M: Model> FirstOrderProblem<'a, M> {
    /// A problem with every constant estimated, `S = I` and default sampling.
    pub fn new(
        model: &'a M,
        state_set: BoxSet,
        input_set: Region,
        disturbance: Disturbance,
        gain: Gain,
    ) -> Self {
        FirstOrderProblem {
            model,
            state_set,
            input_set,
            disturbance,
            lipschitz: None,
            j_lower: None,
            gain,
            feedback_directions: None,
            sampling: Sampling::default(),
        }
    }

    /// Designs the tube: constants, gain, radius, tightened sets, feedback.
    ///
    /// Errors: a set of the wrong dimension or with bad bounds, a given
    /// constant out of range, Assumption 4.3 failing at a sampled point, a
    /// gain violating (4.13), or a tightened set left empty (Remark 4.8).
    pub fn design(&self) -> Result<TubeDesign, TubeError> {
        let directions = self.check()?;
        let delta = disturbance_bound(&self.disturbance, self.model.state_dim())?;
        let w = Region::Box(self.state_set.clone());
        let domain = Domain {
            regions: vec![&w, &self.input_set],
            names: vec!["x", "u"],
        };
        let mut probe = Probe::new(self.model);
        let l = upper_bound(
            ConstantId::Lipschitz,
            self.lipschitz,
            &self.sampling,
            &domain,
            "(4.11) ‖∂f/∂x‖₂ over W × U",
            |z| spectral_norm(&probe.at(z).a),
        )?;
        let j = positive_lower_bound(
            ConstantId::JLower,
            self.j_lower,
            &self.sampling,
            &domain,
            "(4.5) -λ_min((J S + (J S)ᵀ)/2), J = ∂f/∂u (4.4),",
            "4.3",
            |z| {
                let mut js = probe.at(z).b.clone();
                for (c, s) in directions.iter().enumerate() {
                    js.column_mut(c).scale_mut(*s);
                }
                symmetric_part_min_eigenvalue(&js)
            },
        )?;
        let k = choose_gain(&self.gain, delta.value, l.value, j.value)?;
        let gain = k.value;
        let radius = delta.value / (gain * j.value - l.value);
        let margin = gain * radius;
        let tightened_state = self
            .state_set
            .shrink(radius)
            .map_err(|s| TubeError::EmptySet {
                set: SetName::State,
                equation: "(4.18a)",
                by_label: "r",
                shortfall: s,
            })?;
        let tightened_input = self
            .input_set
            .shrink(margin)
            .map_err(|s| TubeError::EmptySet {
                set: SetName::Input,
                equation: "(4.18b)",
                by_label: "k·r",
                shortfall: s,
            })?;
        let constants = vec![
            delta,
            l,
            j,
            k,
            Constant::computed(ConstantId::Radius, radius, "(4.14): δ̃ / (k J̲ − L)"),
            Constant::computed(ConstantId::InputMargin, margin, "(4.18b): k r"),
        ];
        Ok(TubeDesign {
            kind: DesignKind::FirstOrder,
            constants,
            radius,
            velocity_radius: None,
            input_margin: margin,
            state_set: self.state_set.clone(),
            tightened_state,
            velocity_set: None,
            tightened_velocity: None,
            input_set: self.input_set.clone(),
            tightened_input,
            feedback: TubeFeedback::Proportional { gain, directions },
        })
    }

    /// Dimensions and sets; returns the feedback directions.
    fn check(&self) -> Result<Vec<f64>, TubeError> {
        let (n, m) = (self.model.state_dim(), self.model.input_dim());
        if m != n {
            return Err(TubeError::InputCount {
                equation: "(4.4)",
                states: n,
                inputs: m,
                needed: n,
            });
        }
        check_set(
            SetName::State,
            n,
            self.state_set.dim(),
            self.state_set.is_valid(),
        )?;
        check_set(
            SetName::Input,
            n,
            self.input_set.dim(),
            self.input_set.is_valid(),
        )?;
        let directions = self.feedback_directions.clone().unwrap_or(vec![1.0; n]);
        if directions.len() != n || directions.iter().any(|s| s.abs() != 1.0) {
            return Err(TubeError::InvalidDirections {
                found: directions,
                expected: n,
            });
        }
        Ok(directions)
    }
}

/// `δ̃` of (4.2): given as a norm, or the norm of a box's farthest corner
/// (a box must have dimension `dim`, the number of disturbed states).
pub(crate) fn disturbance_bound(d: &Disturbance, dim: usize) -> Result<Constant, TubeError> {
    if let Disturbance::Box(b) = d {
        check_set(SetName::Disturbance, dim, b.dim(), true)?;
    }
    if !d.is_valid() {
        return Err(TubeError::InvalidSet {
            set: SetName::Disturbance,
        });
    }
    Ok(match d {
        Disturbance::Norm(v) => Constant::given(ConstantId::DisturbanceBound, *v),
        Disturbance::Box(_) => Constant::computed(
            ConstantId::DisturbanceBound,
            d.norm_bound(),
            "(4.2): the Euclidean norm of the disturbance box's farthest corner (exact)",
        ),
    })
}

/// A set's dimension and bounds.
pub(crate) fn check_set(
    set: SetName,
    expected: usize,
    found: usize,
    valid: bool,
) -> Result<(), TubeError> {
    if found != expected {
        return Err(TubeError::Dimension {
            set,
            expected,
            found,
        });
    }
    if !valid {
        return Err(TubeError::InvalidSet { set });
    }
    Ok(())
}

/// The gain: checked against (4.13), or solved from a target radius (4.14).
fn choose_gain(choice: &Gain, delta: f64, l: f64, j: f64) -> Result<Constant, TubeError> {
    let bound = l / j;
    match *choice {
        Gain::Given(k) => {
            let k = checked_given(ConstantId::Gain, k, k > 0.0, "finite and > 0")?;
            if k.value > bound {
                Ok(k)
            } else {
                Err(TubeError::GainTooSmall {
                    equation: "(4.13)",
                    gain: k.value,
                    bound_text: "L/J_lower",
                    bound,
                })
            }
        }
        Gain::ForRadius(r) => {
            if !(r.is_finite() && r > 0.0 && delta > 0.0) {
                return Err(TubeError::RadiusUnattainable {
                    radius: r,
                    reason: "(4.14) needs a finite radius > 0 and a disturbance bound > 0".into(),
                });
            }
            Ok(Constant::computed(
                ConstantId::Gain,
                (delta / r + l) / j,
                format!("(4.14) solved for the target radius r = {r}: k = (δ̃/r + L)/J̲"),
            ))
        }
    }
}
