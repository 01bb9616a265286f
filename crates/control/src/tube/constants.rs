//! The constants of a tube design, each with where its value came from, so
//! that a report can say "computed" (and how) or "given" per constant.

use std::fmt;

/// Which constant of the design.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ConstantId {
    /// `δ̃`, the disturbance norm bound (4.2).
    DisturbanceBound,
    /// `L`, the Lipschitz constant of `f` in `x` over `W × U` (4.11), (E.9).
    Lipschitz,
    /// `J̲`, the lower bound of `λ_min((J + Jᵀ)/2)` over `W × U` (4.5), Remark E.1.
    JLower,
    /// `L_e`, the Lipschitz constant of `f(x, v)` in `x` (App. D).
    LipschitzPosition,
    /// `L_v`, the Lipschitz constant of `f(x, v)` in `v` (App. D).
    LipschitzVelocity,
    /// `L = max{L_e, L_v}` (App. D).
    LipschitzMax,
    /// `G̲`, the lower bound of `λ_min((G + Gᵀ)/2)` (D.3).
    GLower,
    /// `k`, the feedback gain (4.13), (D.9), (E.9).
    Gain,
    /// `ρ`, the backstepping weight of (D.9).
    Rho,
    /// `α₁ = 1 − L/(2ρ)` (D.11).
    Alpha1,
    /// `α₂ = k G̲ − 1 − (1 + 2ρ) L` (D.11).
    Alpha2,
    /// The tube radius (4.14), (D.10a), (E.10).
    Radius,
    /// The velocity tube radius (D.10b).
    VelocityRadius,
    /// How far the input set is tightened: `k r` (4.18b), (E.13b) or `3 k r` (D.15c).
    InputMargin,
}

impl ConstantId {
    /// The symbol used in the thesis and the reports.
    pub fn symbol(self) -> &'static str {
        match self {
            ConstantId::DisturbanceBound => "delta_tilde",
            ConstantId::Lipschitz => "L",
            ConstantId::JLower => "J_lower",
            ConstantId::LipschitzPosition => "L_e",
            ConstantId::LipschitzVelocity => "L_v",
            ConstantId::LipschitzMax => "L",
            ConstantId::GLower => "G_lower",
            ConstantId::Gain => "k",
            ConstantId::Rho => "rho",
            ConstantId::Alpha1 => "alpha_1",
            ConstantId::Alpha2 => "alpha_2",
            ConstantId::Radius => "tube_radius",
            ConstantId::VelocityRadius => "velocity_tube_radius",
            ConstantId::InputMargin => "input_margin",
        }
    }
}

impl fmt::Display for ConstantId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

/// Where a constant's value came from.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// Computed by the design; `method` says how (and whether it is a
    /// guaranteed bound or a sampled estimate).
    Computed {
        /// The method, with the equation it implements.
        method: String,
    },
    /// Given by the caller and used as is.
    Given,
}

/// One constant of a design.
#[derive(Clone, Debug, PartialEq)]
pub struct Constant {
    /// Which constant.
    pub id: ConstantId,
    /// Its value.
    pub value: f64,
    /// Where the value came from.
    pub source: Source,
}

impl Constant {
    /// A constant given by the caller.
    pub fn given(id: ConstantId, value: f64) -> Constant {
        Constant {
            id,
            value,
            source: Source::Given,
        }
    }

    /// A constant computed by `method`.
    pub fn computed(id: ConstantId, value: f64, method: impl Into<String>) -> Constant {
        Constant {
            id,
            value,
            source: Source::Computed {
                method: method.into(),
            },
        }
    }

    /// Whether the value was given.
    pub fn is_given(&self) -> bool {
        self.source == Source::Given
    }
}
