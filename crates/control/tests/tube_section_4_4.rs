//! Section 4.4 reproduced from its numbers, and the constants recomputed
//! from its model (see docs/tube.md for where they differ).

#[path = "tube_models.rs"]
mod tube_models;

use control::tube::{
    tighten_pair, BoxSet, ConstantId, Disturbance, FirstOrderProblem, Gain, Region, Sampling,
    Source, TubeError,
};
use tube_models::{section44_state_norm, Section44};

fn ok<T, E: std::fmt::Display>(r: Result<T, E>) -> T {
    r.unwrap_or_else(|e| panic!("{e}"))
}

fn problem(gain: Gain) -> FirstOrderProblem<'static, Section44> {
    FirstOrderProblem::new(
        &Section44,
        BoxSet::symmetric(2, 5.0),
        Region::Box(BoxSet::symmetric(2, 2.125)),
        Disturbance::Norm(0.3),
        gain,
    )
}

fn raw_sampling() -> Sampling {
    Sampling {
        safety_factor: 1.0,
        ..Sampling::default()
    }
}

const GOALS: [[f64; 2]; 3] = [[0.1206, 1.1155], [2.0, 0.0], [0.9, -2.8]];

fn close(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(a, b)| (a - b).abs() < 1e-12)
}

#[test]
fn thesis_constants_give_the_thesis_tube_and_sets() {
    let mut p = problem(Gain::Given(3.5));
    (p.lipschitz, p.j_lower) = (Some(2.5), Some(1.0));
    let d = ok(p.design());
    assert!((d.radius - 0.3).abs() < 1e-12, "{}", d.radius);
    for id in [ConstantId::Lipschitz, ConstantId::JLower, ConstantId::Gain] {
        assert_eq!(d.constant(id).map(|c| &c.source), Some(&Source::Given));
    }
    // Ē_i = (W ⊖ Ω) ⊕ {−x_{i,d}}: the text's E_1, E_2 exactly.
    let e: Vec<BoxSet> = GOALS
        .iter()
        .map(|g| d.tightened_state.translated(&[-g[0], -g[1]]))
        .collect();
    assert!(close(&e[0].lo, &[-4.8206, -5.8155]) && close(&e[0].hi, &[4.5794, 3.5845]));
    assert!(close(&e[1].lo, &[-6.7, -4.7]) && close(&e[1].hi, &[2.7, 4.7]));
    // E_3: the text has -1.9 <= e_{3,2} <= 1.9 (from an E_3 with
    // -2.2 <= e_{3,2} <= 2.2); W - x_{3,d} gives [-2.2, 7.8], tightened [-1.9, 7.5].
    assert!(close(&e[2].lo, &[-5.6, -1.9]) && close(&e[2].hi, &[3.8, 7.5]));
    let untightened = BoxSet::symmetric(2, 5.0).translated(&[-0.9, 2.8]);
    assert!(close(&untightened.hi, &[4.1, 7.8]));
    // Ū = U ⊖ B(0, k r) = [-1.075, 1.075]².
    match &d.tightened_input {
        Region::Box(u) => assert!(close(&u.hi, &[1.075; 2]) && close(&u.lo, &[-1.075; 2])),
        other => panic!("{other:?}"),
    }
    // Connectivity 𝔡 = 5 and collision 𝔯_i + 𝔯_j = 2, tightened by 0.3 + 0.3.
    let pair = ok(tighten_pair(5.0, 2.0, d.radius, d.radius));
    assert!((pair.connectivity - 4.4).abs() < 1e-12 && (pair.collision - 2.6).abs() < 1e-12);
}

/// `J̲ = 1` as the text says; `L` is `‖∂f/∂x‖₂` at `x₁ = ±5, x₂ = 0`
/// (about 3.5357), not 2.5, so `k = 3.5` violates (4.13).
#[test]
fn computed_constants_refuse_the_thesis_gain() {
    let mut p = problem(Gain::Given(3.5));
    p.sampling = raw_sampling();
    let exact_l = section44_state_norm(5.0, 0.0);
    assert!((exact_l - 3.5357).abs() < 1e-4);
    match p.design() {
        Err(TubeError::GainTooSmall { gain, bound, .. }) => {
            assert_eq!(gain, 3.5);
            assert!((bound - exact_l).abs() < 1e-9, "{bound} vs {exact_l}");
        }
        other => panic!("{other:?}"),
    }
    let mut p = problem(Gain::ForRadius(0.3));
    p.sampling = raw_sampling();
    let d = ok(p.design());
    let l = d
        .constant(ConstantId::Lipschitz)
        .map(|c| (c.value, &c.source));
    let j = d.constant(ConstantId::JLower).map(|c| (c.value, &c.source));
    let (l, l_source) = ok(l.ok_or("no L"));
    let (j, j_source) = ok(j.ok_or("no J"));
    assert!(
        (l - exact_l).abs() < 1e-9 && (j - 1.0).abs() < 1e-9,
        "L = {l}, J = {j}"
    );
    for s in [l_source, j_source] {
        assert!(
            matches!(s, Source::Computed { method } if method.starts_with("sampled estimate, not a guaranteed bound"))
        );
    }
    // Radius 0.3 needs k = (1 + L)/J ≈ 4.536, and Ū shrinks to ≈ ±0.764.
    let k = ok(d.value(ConstantId::Gain).ok_or("no k"));
    assert!((k - (1.0 + exact_l)).abs() < 1e-9 && (d.radius - 0.3).abs() < 1e-12);
    match &d.tightened_input {
        Region::Box(u) => assert!((u.hi[0] - (2.125 - 0.3 * k)).abs() < 1e-12),
        other => panic!("{other:?}"),
    }
}

/// The text's disturbance `δ(t) = [0.3 cos t, 0.2 cos 2t]` has norm
/// `√0.13 ≈ 0.3606` at `t = 0`, above the stated `δ̃ = 0.3`.
#[test]
fn thesis_disturbance_exceeds_its_stated_bound() {
    let sup = (0..=100_000)
        .map(|i| {
            let t = i as f64 * 1e-4 * std::f64::consts::TAU;
            (0.3 * t.cos()).hypot(0.2 * (2.0 * t).cos())
        })
        .fold(0.0, f64::max);
    assert!((sup - 0.13f64.sqrt()).abs() < 1e-12 && sup > 0.3);
    // Its box [-0.3, 0.3] × [-0.2, 0.2] gives the same bound, computed.
    let mut p = problem(Gain::Given(3.5));
    p.disturbance = Disturbance::Box(BoxSet::new(vec![-0.3, -0.2], vec![0.3, 0.2]));
    (p.lipschitz, p.j_lower) = (Some(2.5), Some(1.0));
    let d = ok(p.design());
    let delta = ok(d.constant(ConstantId::DisturbanceBound).ok_or("no δ̃"));
    assert!((delta.value - sup).abs() < 1e-12 && !delta.is_given());
    // With the thesis's k, L, J the tube is then 0.3606 wide, not 0.3.
    assert!((d.radius - sup).abs() < 1e-12);
}
