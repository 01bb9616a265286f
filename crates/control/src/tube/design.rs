//! The result of an offline tube design: every constant with its source,
//! the tube radii, the sets before and after tightening, and the feedback
//! the closed loop applies. Plain fields, so that a report can map it.

use crate::tube::constants::{Constant, ConstantId};
use crate::tube::feedback::TubeFeedback;
use crate::tube::sets::{BoxSet, Region};

/// Which part of the thesis a design implements.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DesignKind {
    /// `ẋ = f(x, u) + δ`: Lemma 4.1, (4.13)-(4.18); also App. E (E.8)-(E.13).
    FirstOrder,
    /// `ẋ = v, v̇ = f(x, v) + G u + δ`: Lemma D.1, (D.9)-(D.15).
    SecondOrder,
}

/// An offline tube design.
#[derive(Clone, Debug, PartialEq)]
pub struct TubeDesign {
    /// Which lemma the design implements.
    pub kind: DesignKind,
    /// Every constant, in the order they were determined, with its source.
    pub constants: Vec<Constant>,
    /// The radius of `Ω` (4.14), `Ω₁` (D.10a) or (E.10).
    pub radius: f64,
    /// The radius of `Ω₂` (D.10b), second-order designs only.
    pub velocity_radius: Option<f64>,
    /// How far the input set is tightened: `k r` (4.18b) or `3 k r` (D.15c).
    pub input_margin: f64,
    /// `W` (Ch. 4), `X` (App. D), `E` (App. E), in the model's coordinates.
    pub state_set: BoxSet,
    /// `W ⊖ Ω` (4.18a), `X ⊖ Ω₁` (D.15a), `E ⊖ Ω` (E.13a).
    pub tightened_state: BoxSet,
    /// `V` (App. D).
    pub velocity_set: Option<Region>,
    /// `V ⊖ Ω₂` (D.15b).
    pub tightened_velocity: Option<Region>,
    /// `U`.
    pub input_set: Region,
    /// `U ⊖ KΩ` (4.18b), (E.13b) or `U ⊖ K(Ω₁ ⊕ Ω₂)` (D.15c).
    pub tightened_input: Region,
    /// The feedback `κ` of (4.12), (D.8), (E.8).
    pub feedback: TubeFeedback,
}

impl TubeDesign {
    /// The constant `id`, if the design has it.
    pub fn constant(&self, id: ConstantId) -> Option<&Constant> {
        self.constants.iter().find(|c| c.id == id)
    }

    /// The value of constant `id`, if the design has it.
    pub fn value(&self, id: ConstantId) -> Option<f64> {
        self.constant(id).map(|c| c.value)
    }
}
