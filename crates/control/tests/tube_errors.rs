//! Refused designs (Remark 4.8, Remark D.3, Assumption 4.3 / D.2, (4.13),
//! (D.9)) with their exact messages, and caller overrides respected.

#[path = "tube_models.rs"]
mod tube_models;

use control::tube::{
    vehicle, BoxSet, ConstantId, Disturbance, FirstOrderProblem, Gain, Region, SecondOrderGain,
    SecondOrderProblem, SetName, Source, TubeError,
};
use dynamics::{Model, Scalar};
use tube_models::{Integrator, Robot2, Section44, Vehicle};

fn message<T: std::fmt::Debug>(r: Result<T, TubeError>) -> String {
    match r {
        Ok(d) => panic!("accepted: {d:?}"),
        Err(e) => e.to_string(),
    }
}

/// Section 4.4 with the thesis's constants given and `U`, `W` replaced.
fn thesis(input: Region, state: BoxSet) -> FirstOrderProblem<'static, Section44> {
    let mut p = FirstOrderProblem::new(
        &Section44,
        state,
        input,
        Disturbance::Norm(0.3),
        Gain::Given(3.5),
    );
    (p.lipschitz, p.j_lower) = (Some(2.5), Some(1.0));
    p
}

#[test]
fn empty_input_set() {
    let p = thesis(
        Region::Box(BoxSet::symmetric(2, 1.0)),
        BoxSet::symmetric(2, 5.0),
    );
    assert_eq!(
        message(p.design()),
        "input set (4.18b): bound |u_1| <= 1 tightened by k·r = 1.05 becomes empty (short by 0.05)"
    );
    let p = thesis(
        Region::Ball {
            dim: 2,
            radius: 0.8,
        },
        BoxSet::symmetric(2, 5.0),
    );
    assert_eq!(
        message(p.design()),
        "input set (4.18b): bound ‖u‖ <= 0.8 tightened by k·r = 1.05 becomes empty (short by 0.25)"
    );
}

#[test]
fn empty_state_set_names_the_component() {
    let w = BoxSet::new(vec![-5.0, 1.0], vec![5.0, 1.5]);
    let p = thesis(Region::Box(BoxSet::symmetric(2, 2.125)), w);
    let e = p.design().expect_err("W too thin");
    assert!(
        matches!(&e, TubeError::EmptySet { set: SetName::State, shortfall, .. } if shortfall.component == Some(1))
    );
    assert_eq!(
        e.to_string(),
        "state set (4.18a): bound 1 <= x_2 <= 1.5 tightened by r = 0.3 becomes empty (short by 0.05)"
    );
}

#[test]
fn gain_below_l_over_j() {
    let mut p = thesis(
        Region::Box(BoxSet::symmetric(2, 2.125)),
        BoxSet::symmetric(2, 5.0),
    );
    p.gain = Gain::Given(2.5);
    assert_eq!(
        message(p.design()),
        "gain k = 2.5 does not satisfy (4.13): it must exceed L/J_lower = 2.5"
    );
}

#[test]
fn given_constants_are_checked() {
    let mut p = thesis(
        Region::Box(BoxSet::symmetric(2, 2.125)),
        BoxSet::symmetric(2, 5.0),
    );
    p.lipschitz = Some(-1.0);
    assert_eq!(message(p.design()), "given L = -1 must be finite and >= 0");
    p.lipschitz = Some(2.5);
    p.j_lower = Some(0.0);
    assert_eq!(
        message(p.design()),
        "given J_lower = 0 must be finite and > 0"
    );
    p.j_lower = Some(1.0);
    p.disturbance = Disturbance::Norm(f64::NAN);
    assert_eq!(
        message(p.design()),
        "disturbance set has non-finite or unordered bounds"
    );
    p.disturbance = Disturbance::Norm(0.3);
    p.state_set = BoxSet::symmetric(3, 5.0);
    assert_eq!(
        message(p.design()),
        "state set has dimension 3, the model needs 2"
    );
    p.state_set = BoxSet::symmetric(2, 5.0);
    p.disturbance = Disturbance::Box(BoxSet::symmetric(3, 0.1));
    assert_eq!(
        message(p.design()),
        "disturbance set has dimension 3, the model needs 2"
    );
    p.disturbance = Disturbance::Norm(0.3);
    (p.lipschitz, p.sampling.safety_factor) = (None, 0.9);
    assert_eq!(
        message(p.design()),
        "sampling safety factor 0.9 must be finite and >= 1"
    );
    (p.lipschitz, p.sampling.safety_factor) = (Some(2.5), 1.05);
    p.feedback_directions = Some(vec![1.0, 0.5]);
    assert_eq!(
        message(p.design()),
        "feedback directions [1, 0.5] must be 2 entries of +1 or -1"
    );
}

/// Remark E.1 as printed fails: with `S = I` the symmetric part of `𝐉` has
/// the eigenvalue `−cos ψ_e`, `−1` at `ψ_e = 0`.
#[test]
fn vehicle_as_printed_violates_assumption_4_3() {
    let p = FirstOrderProblem::new(
        &Vehicle,
        vehicle::error_state_set(1.0, 10.0, (-3.0, 3.0)),
        Region::Box(BoxSet::symmetric(3, 1.0)),
        Disturbance::Norm(0.05),
        Gain::ForRadius(0.1),
    );
    match p.design() {
        Err(TubeError::AssumptionFails {
            assumption,
            value,
            at,
            ..
        }) => {
            assert_eq!(assumption, "4.3");
            assert!((value + 1.0).abs() < 1e-9, "{value}");
            assert_eq!(at[0].0, "x");
            assert!(at[0].1[2].abs() < 1e-6, "at e_o = {}", at[0].1[2]);
        }
        other => panic!("{other:?}"),
    }
}

/// With the reversed yaw feedback, `e_d` must exceed `|e_o|/2`: a set
/// reaching down to `e_d = 0.2` with `|e_o|` up to `cos 0.2` is refused.
#[test]
fn vehicle_near_the_target_is_refused() {
    let mut p = FirstOrderProblem::new(
        &Vehicle,
        vehicle::error_state_set(0.2, 10.0, (-3.0, 3.0)),
        Region::Box(BoxSet::symmetric(3, 1.0)),
        Disturbance::Norm(0.05),
        Gain::ForRadius(0.1),
    );
    p.feedback_directions = Some(vehicle::FEEDBACK_DIRECTIONS.to_vec());
    match p.design() {
        Err(TubeError::AssumptionFails { value, at, .. }) => {
            let (d, o) = (at[0].1[0], at[0].1[2]);
            let c = (1.0 - o * o).sqrt();
            assert!(
                value < 0.0 && 2.0 * d < o.abs(),
                "{value} at e_d = {d}, e_o = {o}"
            );
            assert!((value - c * (1.0 - o.abs() / (2.0 * d))).abs() < 1e-9);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn second_order_refusals() {
    let base = |gain| {
        let mut p = SecondOrderProblem::new(
            &Robot2,
            BoxSet::symmetric(2, 3.0),
            Region::Ball {
                dim: 2,
                radius: 2.0,
            },
            Region::Ball {
                dim: 2,
                radius: 4.0,
            },
            Disturbance::Norm(0.1),
            gain,
        );
        (p.lipschitz_position, p.lipschitz_velocity, p.g_lower) = (Some(0.5), Some(0.6), Some(1.5));
        p
    };
    let p = base(SecondOrderGain::Given { k: 5.0, rho: 0.3 });
    assert_eq!(
        message(p.design()),
        "rho = 0.3 does not satisfy (D.9): it must exceed L/2 = 0.3"
    );
    let p = base(SecondOrderGain::Given { k: 1.6, rho: 1.0 });
    assert_eq!(
        message(p.design()),
        "gain k = 1.6 does not satisfy (D.9): it must exceed (1 + (1 + 2 rho) L)/G_lower = 1.866667"
    );
    let p = base(SecondOrderGain::ForRadius(0.1));
    assert_eq!(
        message(p.design()),
        "tube radius 0.1 cannot be reached: (D.10a) needs r > δ̃ = 0.1 > 0, since α₁ = 1 − L/(2ρ) < 1"
    );
    // r = 0.5: Ω₂ has radius 1; V of radius 0.9 is too small.
    let mut p = base(SecondOrderGain::ForRadius(0.5));
    p.velocity_set = Region::Ball {
        dim: 2,
        radius: 0.9,
    };
    assert_eq!(
        message(p.design()),
        "velocity set (D.15b): bound ‖v‖ <= 0.9 tightened by 2r = 1 becomes empty (short by 0.1)"
    );
}

#[test]
fn first_order_needs_a_square_input_jacobian() {
    // Leaky has 2 states and 1 input.
    let p = FirstOrderProblem::new(
        &Leaky,
        BoxSet::symmetric(2, 1.0),
        Region::Box(BoxSet::symmetric(1, 1.0)),
        Disturbance::Norm(0.1),
        Gain::ForRadius(0.5),
    );
    assert_eq!(
        message(p.design()),
        "(4.4) needs 2 inputs for 2 states; the model has 1"
    );
}

/// `ẋ₁ = v₁ + 0.1 x₁`: not of the form (D.1a).
struct Leaky;
impl Model for Leaky {
    fn state_dim(&self) -> usize {
        2
    }
    fn input_dim(&self) -> usize {
        1
    }
    fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        dx[0] = x[1] + x[0] * 0.1;
        dx[1] = u[0];
    }
}

#[test]
fn second_order_form_is_checked() {
    let p = SecondOrderProblem::new(
        &Leaky,
        BoxSet::symmetric(1, 1.0),
        Region::Ball {
            dim: 1,
            radius: 1.0,
        },
        Region::Ball {
            dim: 1,
            radius: 1.0,
        },
        Disturbance::Norm(0.1),
        SecondOrderGain::ForRadius(0.5),
    );
    assert_eq!(
        message(p.design()),
        "the model is not of the form (D.1): d(dx_1)/dx_1 = 0.1 at x = [0], v = [0], u = [0], expected 0"
    );
}

/// Given constants are used as given; the others are computed, with their
/// method, and the summary can tell them apart.
#[test]
fn overrides_are_respected() {
    let model = Integrator(2);
    let mut p = FirstOrderProblem::new(
        &model,
        BoxSet::symmetric(2, 5.0),
        Region::Box(BoxSet::symmetric(2, 2.0)),
        Disturbance::Norm(0.2),
        Gain::Given(4.0),
    );
    p.lipschitz = Some(1.25);
    let d = p.design().expect("valid");
    let l = d.constant(ConstantId::Lipschitz).expect("L");
    assert_eq!((l.value, &l.source), (1.25, &Source::Given));
    let j = d.constant(ConstantId::JLower).expect("J");
    assert!(
        matches!(&j.source, Source::Computed { method } if method.contains("safety factor 1.05"))
    );
    assert!((j.value - 1.0 / 1.05).abs() < 1e-12);
    let r = 0.2 / (4.0 * j.value - 1.25);
    assert!((d.radius - r).abs() < 1e-15);
    assert_eq!(
        d.constant(ConstantId::Gain).map(|c| c.is_given()),
        Some(true)
    );
    // Every constant of the design is listed once.
    let ids: Vec<ConstantId> = d.constants.iter().map(|c| c.id).collect();
    assert_eq!(
        ids,
        [
            ConstantId::DisturbanceBound,
            ConstantId::Lipschitz,
            ConstantId::JLower,
            ConstantId::Gain,
            ConstantId::Radius,
            ConstantId::InputMargin
        ]
    );
    // App. D: given L_e, L_v, G; k, ρ computed for the radius.
    let mut p = SecondOrderProblem::new(
        &Robot2,
        BoxSet::symmetric(2, 3.0),
        Region::Ball {
            dim: 2,
            radius: 2.0,
        },
        Region::Ball {
            dim: 2,
            radius: 4.0,
        },
        Disturbance::Norm(0.1),
        SecondOrderGain::ForRadius(0.25),
    );
    (p.lipschitz_position, p.lipschitz_velocity, p.g_lower) = (Some(0.5), Some(0.6), Some(1.5));
    let d = p.design().expect("valid");
    let v = |id| d.value(id).expect("constant");
    assert_eq!(
        (v(ConstantId::LipschitzMax), v(ConstantId::GLower)),
        (0.6, 1.5)
    );
    // a = δ̃/r = 0.4: ρ = L/(2(1 − a)) = 0.5, k = (a + 1 + (1 + 2ρ)L)/G = 1.733…
    assert!((v(ConstantId::Rho) - 0.5).abs() < 1e-12);
    assert!((v(ConstantId::Gain) - (0.4 + 1.0 + 2.0 * 0.6) / 1.5).abs() < 1e-12);
    assert!(
        (v(ConstantId::Alpha1) - 0.4).abs() < 1e-12 && (v(ConstantId::Alpha2) - 0.4).abs() < 1e-12
    );
    assert!(
        (d.radius - 0.25).abs() < 1e-12
            && d.velocity_radius.is_some_and(|r| (r - 0.5).abs() < 1e-12)
    );
    assert!((d.input_margin - 3.0 * v(ConstantId::Gain) * 0.25).abs() < 1e-12);
}
