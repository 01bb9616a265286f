//! The designs on the built-in models of `dynamics::models` agree with the
//! test models and with closed-form constants.

#[path = "tube_models.rs"]
mod tube_models;

use control::tube::{
    vehicle, BoxSet, ConstantId, Disturbance, FirstOrderProblem, Gain, Region, Sampling,
    SecondOrderGain, SecondOrderProblem, TubeDesign, TubeError,
};
use dynamics::models::{
    AuvErrorKinematics, DampedOscillator, HeadingSign, SecondOrder, Section44Agent,
};
use dynamics::Model;
use tube_models::{Section44, Vehicle};

fn raw() -> Sampling {
    Sampling {
        safety_factor: 1.0,
        ..Sampling::default()
    }
}

fn first_order<M: Model>(
    model: &M,
    state: BoxSet,
    input: f64,
    directions: Option<Vec<f64>>,
) -> Result<TubeDesign, TubeError> {
    let n = model.state_dim();
    let mut p = FirstOrderProblem::new(
        model,
        state,
        Region::Box(BoxSet::symmetric(n, input)),
        Disturbance::Norm(0.05),
        Gain::ForRadius(0.1),
    );
    p.feedback_directions = directions;
    p.sampling = raw();
    p.design()
}

fn same(a: &TubeDesign, b: &TubeDesign) {
    for id in [ConstantId::Lipschitz, ConstantId::JLower, ConstantId::Gain] {
        let (x, y) = (a.value(id), b.value(id));
        assert!(
            matches!((x, y), (Some(x), Some(y)) if (x - y).abs() < 1e-9),
            "{id}: {x:?} vs {y:?}"
        );
    }
}

#[test]
fn section_4_4_agent_builtin_matches() {
    let w = BoxSet::symmetric(2, 5.0);
    let ours = first_order(&Section44, w.clone(), 2.125, None).expect("design");
    let theirs = first_order(&Section44Agent, w, 2.125, None).expect("design");
    same(&ours, &theirs);
}

/// Flipping the sign of `e_o` (the built-in's `HeadingSign::Flipped`) and
/// reversing the yaw feedback (`vehicle::FEEDBACK_DIRECTIONS`) are the same
/// repair of Remark E.1; the thesis sign with `S = I` is refused either way.
#[test]
fn vehicle_repairs_agree() {
    let e = vehicle::error_state_set(1.0, 10.0, (-3.0, 3.0));
    let s = Some(vehicle::FEEDBACK_DIRECTIONS.to_vec());
    let ours = first_order(&Vehicle, e.clone(), 1.0, s).expect("design");
    let flipped = AuvErrorKinematics {
        sign: HeadingSign::Flipped,
    };
    let theirs = first_order(&flipped, e.clone(), 1.0, None).expect("design");
    same(&ours, &theirs);
    // J̲ = min c (1 − |s|/(2 e_d)) at e_d = 1, |e_o| = cos 1.
    let j = (1f64).sin() * (1.0 - (1f64).cos() / 2.0);
    assert!(ours
        .value(ConstantId::JLower)
        .is_some_and(|v| (v - j).abs() < 1e-9));
    let thesis = AuvErrorKinematics::default();
    assert!(matches!(
        first_order(&thesis, e, 1.0, None),
        Err(TubeError::AssumptionFails { value, .. }) if (value + 1.0).abs() < 1e-9
    ));
}

/// `f_i = −k_i x_i − d_i v_i − c_i v_i |v_i|`, `G = diag(1, 2)` on
/// `‖v‖ ≤ 1.5`: `L_e = max k_i`, `L_v = max (d_i + 2 c_i · 1.5)`, `G̲ = 1`.
#[test]
fn damped_oscillator_constants_are_closed_form() {
    let field =
        DampedOscillator::new(vec![0.5, 0.8], vec![0.3, 0.2], vec![0.1, 0.25]).expect("valid");
    let model = SecondOrder::new(field, &[vec![1.0, 0.0], vec![0.0, 2.0]]).expect("valid");
    let mut p = SecondOrderProblem::new(
        &model,
        BoxSet::symmetric(2, 3.0),
        Region::Ball {
            dim: 2,
            radius: 1.5,
        },
        Region::Ball {
            dim: 2,
            radius: 5.0,
        },
        Disturbance::Norm(0.1),
        SecondOrderGain::ForRadius(0.3),
    );
    p.sampling = raw();
    let d = p.design().expect("design");
    let v = |id| d.value(id).expect("constant");
    assert!((v(ConstantId::LipschitzPosition) - 0.8).abs() < 1e-9);
    assert!((v(ConstantId::LipschitzVelocity) - (0.2 + 2.0 * 0.25 * 1.5)).abs() < 1e-6);
    assert!((v(ConstantId::GLower) - 1.0).abs() < 1e-9);
    assert!((d.radius - 0.3).abs() < 1e-12);
}
