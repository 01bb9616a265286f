//! The DBM operations against brute force on a grid of two-clock
//! valuations: a zone is compared with the constraints it was built from, by
//! membership of every point of the grid.
//!
//! Grid: clocks in `[0, 8]` in steps of 1/6 (every non-empty two-clock zone
//! with integer constants has a point with denominator 3, so emptiness is
//! seen on the grid); delays and reset values in steps of 1/12 (the ends of
//! their admissible intervals lie on the 1/6 grid, so an interval of positive
//! length contains a 1/12 step). Values are stored as integers of 1/12.

use proptest::prelude::*;
use tck_zone::dbm::{Bound, Dbm};

const DEN: i64 = 12;
const TOP: i64 = 8 * DEN;

/// `x_i - x_j ≺ c` with DBM indices (0 the reference clock).
type Constraint = (usize, usize, i64, bool);

fn arb_constraints() -> impl Strategy<Value = Vec<Constraint>> {
    let one = (0usize..3, 0usize..3, -2i64..=3, any::<bool>())
        .prop_filter("i != j", |(i, j, _, _)| i != j);
    prop::collection::vec(one, 0..5)
}

fn bound(c: i64, strict: bool) -> Bound {
    if strict {
        Bound::lt(c)
    } else {
        Bound::le(c)
    }
}

fn zone(cs: &[Constraint]) -> (Dbm, bool) {
    let mut z = Dbm::universe(2);
    for &(i, j, c, s) in cs {
        z.constrain(i, j, bound(c, s));
    }
    let nonempty = z.canonicalize();
    (z, nonempty)
}

/// Whether the point `(v[0], v[1]) / DEN` satisfies the raw constraints.
fn satisfies(cs: &[Constraint], v: [i64; 2]) -> bool {
    let val = |i: usize| if i == 0 { 0 } else { v[i - 1] };
    cs.iter().all(|&(i, j, c, s)| {
        let d = val(i) - val(j);
        if s {
            d < c * DEN
        } else {
            d <= c * DEN
        }
    })
}

/// The 1/6 grid.
fn grid() -> impl Iterator<Item = [i64; 2]> {
    (0..=TOP)
        .step_by(2)
        .flat_map(|x| (0..=TOP).step_by(2).map(move |y| [x, y]))
}

fn inside(z: &Dbm, v: [i64; 2]) -> bool {
    z.contains(&v, DEN)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn canonical_form_keeps_the_points_and_decides_emptiness(cs in arb_constraints()) {
        let (z, nonempty) = zone(&cs);
        let mut any = false;
        for v in grid() {
            let s = satisfies(&cs, v);
            any |= s;
            if nonempty {
                prop_assert_eq!(inside(&z, v), s, "{:?} at {:?}", cs, v);
            }
        }
        prop_assert_eq!(nonempty, any, "{:?}", cs);
    }

    #[test]
    fn canonical_bounds_are_tight(cs in arb_constraints()) {
        let (z, nonempty) = zone(&cs);
        prop_assume!(nonempty);
        for i in 0..3 {
            for j in 0..3 {
                let Some(c) = z.get(i, j).constant() else { continue };
                let diff = |v: [i64; 2]| {
                    let val = |k: usize| if k == 0 { 0 } else { v[k - 1] };
                    val(i) - val(j)
                };
                let best = grid().filter(|&v| satisfies(&cs, v)).map(diff).max();
                let Some(best) = best else { continue };
                if z.get(i, j).is_strict() {
                    prop_assert!(best < c * DEN && best > c * DEN - DEN / 2, "{:?} ({i},{j})", cs);
                } else {
                    prop_assert_eq!(best, c * DEN, "{:?} ({},{})", cs, i, j);
                }
            }
        }
    }

    #[test]
    fn incremental_intersection_is_the_closure(cs in arb_constraints(), extra in arb_constraints()) {
        let (mut z, nonempty) = zone(&cs);
        prop_assume!(nonempty);
        let mut all = cs.clone();
        all.extend(&extra);
        let (reference, reference_nonempty) = zone(&all);
        let nonempty = extra.iter().all(|&(i, j, c, s)| z.intersect(i, j, bound(c, s)));
        prop_assert_eq!(nonempty, reference_nonempty, "{:?} + {:?}", cs, extra);
        if nonempty {
            prop_assert_eq!(z, reference);
        }
    }

    #[test]
    fn up_is_the_time_successors(cs in arb_constraints()) {
        let (mut z, nonempty) = zone(&cs);
        prop_assume!(nonempty);
        z.up();
        for v in grid() {
            let reference = (0..=v[0].min(v[1])).any(|d| satisfies(&cs, [v[0] - d, v[1] - d]));
            prop_assert_eq!(inside(&z, v), reference, "{:?} at {:?}", cs, v);
        }
    }

    #[test]
    fn reset_projects_and_sets(cs in arb_constraints(), x in 0usize..2, c in 0i64..3) {
        let (mut z, nonempty) = zone(&cs);
        prop_assume!(nonempty);
        z.reset(x + 1, c);
        for v in grid() {
            let reference = v[x] == c * DEN
                && (0..=2 * TOP).any(|old| {
                    let mut w = v;
                    w[x] = old;
                    satisfies(&cs, w)
                });
            prop_assert_eq!(inside(&z, v), reference, "{:?} reset {} := {} at {:?}", cs, x, c, v);
        }
    }

    #[test]
    fn extrapolation_only_adds_m_simulated_points(cs in arb_constraints(), m0 in 0i64..3, m1 in 0i64..3) {
        let (z, nonempty) = zone(&cs);
        prop_assume!(nonempty);
        let max = [0, m0, m1];
        let mut e = z.clone();
        e.extrapolate(&max);
        let mut again = e.clone();
        again.extrapolate(&max);
        prop_assert_eq!(&again, &e, "idempotent");
        let above = |k: usize, a: i64| a > max[k + 1] * DEN;
        // Some w ∈ Z with w[k] = v[k] where v[k] ≤ M(k) and w[k] > M(k) elsewhere.
        let mut cache = std::collections::HashMap::new();
        let mut simulated = |v: [i64; 2]| -> bool {
            let fixed = [0, 1].map(|k| (!above(k, v[k])).then_some(v[k]));
            *cache.entry(fixed).or_insert_with(|| {
                let values = |k: usize| -> Vec<i64> {
                    match fixed[k] {
                        Some(a) => vec![a],
                        None => (0..=2 * TOP).filter(|&a| above(k, a)).collect(),
                    }
                };
                values(0).iter().any(|&a| values(1).iter().any(|&b| inside(&z, [a, b])))
            })
        };
        for v in grid() {
            if inside(&z, v) {
                prop_assert!(inside(&e, v), "Z ⊆ Extra(Z)");
            }
            if inside(&e, v) {
                prop_assert!(simulated(v), "{:?} M={:?}: {:?} in Extra(Z) is not M-simulated by Z", cs, max, v);
            }
        }
    }
}

#[test]
fn the_zero_zone_is_the_origin() {
    let z = Dbm::zero(2);
    assert!(inside(&z, [0, 0]));
    assert!(!inside(&z, [1, 0]));
    assert!(!inside(&z, [1, 1]));
    let mut u = z.clone();
    u.up();
    assert!(inside(&u, [5, 5]) && !inside(&u, [5, 4]));
}
