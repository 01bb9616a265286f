//! Built-in models against hand-computed values, their num-dual Jacobians
//! against hand-derived analytic Jacobians at random points, and expression
//! models against the matching built-ins (values and Jacobians).

use dynamics::expr::{ExprField, ExprModel};
use dynamics::models::{
    auv_error, AuvErrorKinematics, AuvKinematics, DampedOscillator, ErrorCoordinates, HeadingSign,
    Omnidirectional, SecondOrder, Section44Agent, Unicycle,
};
use dynamics::{jacobians, Model, SplitMix64};
use nalgebra::DMatrix;
use num_dual::Dual64;

const NO_PARAMS: &[(&str, f64)] = &[];

fn rhs<M: Model>(m: &M, x: &[f64], u: &[f64]) -> Vec<f64> {
    let mut dx = vec![0.0; m.state_dim()];
    m.rhs(0.0, x, u, &mut dx);
    dx
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= tol * (1.0 + y.abs()))
}

fn assert_matrix(what: &str, got: &DMatrix<f64>, want: &[Vec<f64>]) {
    assert_eq!(got.nrows(), want.len(), "{what}: rows");
    for (r, row) in want.iter().enumerate() {
        for (c, w) in row.iter().enumerate() {
            let g = got[(r, c)];
            assert!(
                (g - w).abs() <= 1e-12 * (1.0 + w.abs()),
                "{what}[{r},{c}] = {g}, want {w}"
            );
        }
    }
}

/// Draws `count` points `(x, u)` in the given boxes.
fn points(
    seed: u64,
    count: usize,
    xs: &[(f64, f64)],
    us: &[(f64, f64)],
) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut rng = SplitMix64::new(seed);
    (0..count)
        .map(|_| {
            let x = xs.iter().map(|&(lo, hi)| rng.uniform(lo, hi)).collect();
            let u = us.iter().map(|&(lo, hi)| rng.uniform(lo, hi)).collect();
            (x, u)
        })
        .collect()
}

/// Checks the dual-number Jacobians of `m` against `analytic(x, u) = (A, B)`.
fn check_jacobians<M: Model>(
    m: &M,
    pts: &[(Vec<f64>, Vec<f64>)],
    analytic: impl Fn(&[f64], &[f64]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>),
) {
    for (x, u) in pts {
        let (a, b) = jacobians(m, 0.0, x, u);
        let (wa, wb) = analytic(x, u);
        assert_matrix(&format!("A at {x:?}, {u:?}"), &a, &wa);
        assert_matrix(&format!("B at {x:?}, {u:?}"), &b, &wb);
    }
}

/// Values and Jacobians of two models agree at every point.
fn check_same<M: Model, N: Model>(m: &M, n: &N, pts: &[(Vec<f64>, Vec<f64>)]) {
    for (x, u) in pts {
        assert!(
            close(&rhs(m, x, u), &rhs(n, x, u), 1e-13),
            "values at {x:?}, {u:?}"
        );
        let (a1, b1) = jacobians(m, 0.0, x, u);
        let (a2, b2) = jacobians(n, 0.0, x, u);
        assert!((a1 - a2).abs().max() < 1e-12, "A at {x:?}");
        assert!((b1 - b2).abs().max() < 1e-12, "B at {x:?}");
    }
}

const SECTION44: [&str; 2] = [
    "(0.1 - 0.1*exp(-x2))/(1 + exp(-x2)) + 0.25*x1^2 + 2*u1",
    "0.25*x1^2 + u2 + 0.1*u2^3",
];

#[test]
fn section44_values() {
    let m = Section44Agent;
    assert_eq!(rhs(&m, &[0.0, 0.0], &[0.0, 0.0]), vec![0.0, 0.0]);
    assert!(close(
        &rhs(&m, &[1.0, 0.0], &[1.0, 1.0]),
        &[2.25, 1.35],
        1e-15
    ));
    // e^{-ln 3} = 1/3, so the first term is (0.1 - 0.1/3)/(4/3) = 0.05.
    let x = [2.0, 3f64.ln()];
    assert!(close(&rhs(&m, &x, &[-0.5, 2.0]), &[0.05, 3.8], 1e-14));
    let d = Section44Agent::disturbance(std::f64::consts::FRAC_PI_2);
    assert!(d[0].abs() < 1e-15 && (d[1] + 0.2).abs() < 1e-15);
}

#[test]
fn section44_jacobians_and_the_input_jacobian_of_the_text() {
    let pts = points(1, 50, &[(-5.0, 5.0); 2], &[(-2.125, 2.125); 2]);
    check_jacobians(&Section44Agent, &pts, |x, u| {
        let e = (-x[1]).exp();
        let a = vec![
            vec![0.5 * x[0], 0.2 * e / ((1.0 + e) * (1.0 + e))],
            vec![0.5 * x[0], 0.0],
        ];
        // J = diag(2, 1 + 0.3 u2²), Section 4.4.
        let b = vec![vec![2.0, 0.0], vec![0.0, 1.0 + 0.3 * u[1] * u[1]]];
        (a, b)
    });
}

#[test]
fn section44_as_expressions_equals_the_builtin() {
    let expr = ExprModel::new(2, 2, &SECTION44, NO_PARAMS).unwrap_or_else(|e| panic!("{e}"));
    let pts = points(2, 50, &[(-5.0, 5.0); 2], &[(-3.0, 3.0); 2]);
    check_same(&expr, &Section44Agent, &pts);
    // The same model with named parameters.
    let with_params = ExprModel::new(
        2,
        2,
        &[
            "(a - a*exp(-x2))/(1 + exp(-x2)) + q*x1^2 + b*u1",
            "q*x1^2 + u2 + c*u2^3",
        ],
        &[("a", 0.1), ("q", 0.25), ("b", 2.0), ("c", 0.1)],
    )
    .unwrap_or_else(|e| panic!("{e}"));
    check_same(&with_params, &Section44Agent, &pts);
}

fn oscillator() -> SecondOrder<DampedOscillator> {
    let f = DampedOscillator::new(vec![1.0, 2.0], vec![0.5, 0.0], vec![0.1, 1.0])
        .unwrap_or_else(|e| panic!("{e}"));
    SecondOrder::new(f, &[vec![2.0, 0.5], vec![0.0, 1.0]]).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn second_order_values() {
    let m = oscillator();
    assert_eq!((m.state_dim(), m.input_dim()), (4, 2));
    let dx = rhs(&m, &[1.0, -1.0, 2.0, -3.0], &[1.0, 2.0]);
    assert!(close(&dx, &[2.0, -3.0, 0.6, 13.0], 1e-15), "{dx:?}");
}

#[test]
fn second_order_jacobians() {
    let (k, d, c) = ([1.0, 2.0], [0.5, 0.0], [0.1, 1.0]);
    let pts = points(3, 50, &[(-2.0, 2.0); 4], &[(-1.0, 1.0); 2]);
    check_jacobians(&oscillator(), &pts, |x, _| {
        let mut a = vec![vec![0.0; 4]; 4];
        a[0][2] = 1.0;
        a[1][3] = 1.0;
        for i in 0..2 {
            a[2 + i][i] = -k[i];
            a[2 + i][2 + i] = -d[i] - 2.0 * c[i] * x[2 + i].abs();
        }
        let b = vec![vec![0.0; 2], vec![0.0; 2], vec![2.0, 0.5], vec![0.0, 1.0]];
        (a, b)
    });
}

#[test]
fn second_order_from_expressions_equals_the_builtin() {
    let f = ExprField::new(
        2,
        &["-x1 - 0.5*v1 - 0.1*v1*abs(v1)", "-2*x2 - v2*abs(v2)"],
        NO_PARAMS,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let expr =
        SecondOrder::new(f, &[vec![2.0, 0.5], vec![0.0, 1.0]]).unwrap_or_else(|e| panic!("{e}"));
    let pts = points(4, 50, &[(-2.0, 2.0); 4], &[(-1.0, 1.0); 2]);
    check_same(&expr, &oscillator(), &pts);
}

#[test]
fn second_order_refuses_bad_parameters() {
    let f =
        || DampedOscillator::new(vec![1.0], vec![0.0], vec![0.0]).unwrap_or_else(|e| panic!("{e}"));
    assert!(SecondOrder::new(f(), &[vec![1.0], vec![1.0]]).is_err());
    assert!(SecondOrder::new(f(), &[vec![f64::NAN]]).is_err());
    assert!(DampedOscillator::new(vec![1.0], vec![], vec![0.0]).is_err());
    assert!(DampedOscillator::new(vec![f64::INFINITY], vec![0.0], vec![0.0]).is_err());
}

#[test]
fn auv_kinematics_values_and_jacobians() {
    let psi = std::f64::consts::FRAC_PI_3;
    let dx = rhs(&AuvKinematics, &[1.0, 2.0, 3.0, psi], &[2.0, -1.0, 0.5]);
    assert!(close(&dx, &[1.0, 3f64.sqrt(), -1.0, 0.5], 1e-15), "{dx:?}");
    let pts = points(
        5,
        50,
        &[(-5.0, 5.0), (-5.0, 5.0), (-5.0, 5.0), (-4.0, 4.0)],
        &[(-1.0, 1.0); 3],
    );
    check_jacobians(&AuvKinematics, &pts, |x, u| {
        let (s, c) = x[3].sin_cos();
        let mut a = vec![vec![0.0; 4]; 4];
        a[0][3] = -u[0] * s;
        a[1][3] = u[0] * c;
        let b = vec![
            vec![c, 0.0, 0.0],
            vec![s, 0.0, 0.0],
            vec![0.0, 1.0, 0.0],
            vec![0.0, 0.0, 1.0],
        ];
        (a, b)
    });
}

#[test]
fn auv_error_kinematics_values_and_jacobians() {
    // e_o = 0.6, so cos ψ_e = 0.8.
    let m = AuvErrorKinematics::default();
    let dx = rhs(&m, &[2.0, 1.0, 0.6], &[1.0, -1.0, 0.5]);
    assert!(
        close(&dx, &[0.8, -1.0, -0.6 * 0.8 / 2.0 - 0.8 * 0.5], 1e-15),
        "{dx:?}"
    );
    let flipped = AuvErrorKinematics {
        sign: HeadingSign::Flipped,
    };
    let dx = rhs(&flipped, &[2.0, 1.0, 0.6], &[1.0, -1.0, 0.5]);
    assert!(
        close(&dx, &[0.8, -1.0, -0.6 * 0.8 / 2.0 + 0.8 * 0.5], 1e-15),
        "{dx:?}"
    );
    let pts = points(
        6,
        50,
        &[(0.2, 5.0), (-3.0, 3.0), (-0.95, 0.95)],
        &[(-1.0, 1.0); 3],
    );
    for (model, s) in [(m, 1.0), (flipped, -1.0)] {
        check_jacobians(&model, &pts, |e, u| {
            let c = (1.0 - e[2] * e[2]).sqrt();
            let a = vec![
                vec![0.0, 0.0, -e[2] * u[0] / c],
                vec![0.0; 3],
                vec![
                    e[2] * c * u[0] / (e[0] * e[0]),
                    0.0,
                    -u[0] * (1.0 - 2.0 * e[2] * e[2]) / (c * e[0]) + s * u[2] * e[2] / c,
                ],
            ];
            let b = vec![
                vec![c, 0.0, 0.0],
                vec![0.0, 1.0, 0.0],
                vec![-e[2] * c / e[0], 0.0, -s * c],
            ];
            (a, b)
        });
    }
}

/// (E.2) is the time derivative of the map (E.1) along `η̇ = J(η) u`: the
/// chain rule through [`auv_error`] on dual numbers equals the error model.
#[test]
fn auv_error_model_is_the_derivative_of_the_error_map() {
    let mut rng = SplitMix64::new(7);
    let target = [0.5, -1.0, 2.0];
    let mut checked = 0;
    for _ in 0..200 {
        let mut eta: Vec<f64> = (0..3).map(|_| rng.uniform(-5.0, 5.0)).collect();
        eta.push(rng.uniform(-4.0, 4.0));
        let u: Vec<f64> = (0..3).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let eta_dot = rhs(&AuvKinematics, &eta, &u);
        let along: Vec<Dual64> = eta
            .iter()
            .zip(&eta_dot)
            .map(|(&x, &d)| Dual64::new(x, d))
            .collect();
        for sign in [HeadingSign::Thesis, HeadingSign::Flipped] {
            let Some(e) = auv_error(&along, target, sign) else {
                assert!(auv_error(&eta, target, sign).is_none());
                continue;
            };
            let value: Vec<f64> = e.iter().map(|d| d.re).collect();
            let rate: Vec<f64> = e.iter().map(|d| d.eps).collect();
            let model = rhs(&AuvErrorKinematics { sign }, &value, &u);
            assert!(
                close(&rate, &model, 1e-11),
                "{eta:?} {u:?}: {rate:?} vs {model:?}"
            );
            checked += 1;
        }
    }
    assert!(checked > 100, "only {checked} points in the domain");
    // Outside the domain: on the target, or facing it (cos ψ_e < 0).
    assert!(auv_error(&[0.5, -1.0, 0.0, 0.3], target, HeadingSign::Thesis).is_none());
    assert!(auv_error(
        &[1.5, -1.0, 0.0, std::f64::consts::PI],
        target,
        HeadingSign::Thesis
    )
    .is_none());
}

#[test]
fn auv_error_as_expressions_equals_the_builtin() {
    let c = "sqrt(1 - x3^2)";
    let f = [
        format!("{c}*u1"),
        "u2".to_string(),
        format!("-x3*{c}*u1/x1 - {c}*u3"),
    ];
    let expr = ExprModel::new(3, 3, &f, NO_PARAMS).unwrap_or_else(|e| panic!("{e}"));
    let pts = points(
        8,
        50,
        &[(0.2, 5.0), (-3.0, 3.0), (-0.95, 0.95)],
        &[(-1.0, 1.0); 3],
    );
    check_same(&expr, &AuvErrorKinematics::default(), &pts);
}

#[test]
fn unicycle_values_jacobians_and_expression() {
    let dx = rhs(
        &Unicycle,
        &[1.0, 1.0, std::f64::consts::FRAC_PI_2],
        &[2.0, -0.5],
    );
    assert!(close(&dx, &[0.0, 2.0, -0.5], 1e-15), "{dx:?}");
    let pts = points(
        9,
        50,
        &[(-5.0, 5.0), (-5.0, 5.0), (-4.0, 4.0)],
        &[(-1.0, 1.0); 2],
    );
    check_jacobians(&Unicycle, &pts, |x, u| {
        let (s, c) = x[2].sin_cos();
        let a = vec![
            vec![0.0, 0.0, -u[0] * s],
            vec![0.0, 0.0, u[0] * c],
            vec![0.0; 3],
        ];
        let b = vec![vec![c, 0.0], vec![s, 0.0], vec![0.0, 1.0]];
        (a, b)
    });
    let expr = ExprModel::new(3, 2, &["u1*cos(x3)", "u1*sin(x3)", "u2"], NO_PARAMS)
        .unwrap_or_else(|e| panic!("{e}"));
    check_same(&expr, &Unicycle, &pts);
}

#[test]
fn omnidirectional_values_jacobians_and_expression() {
    let body = Omnidirectional::default();
    let world = Omnidirectional { body_frame: false };
    let half_pi = std::f64::consts::FRAC_PI_2;
    let dx = rhs(&body, &[0.0, 0.0, half_pi], &[1.0, 2.0, 3.0]);
    assert!(close(&dx, &[-2.0, 1.0, 3.0], 1e-15), "{dx:?}");
    assert_eq!(
        rhs(&world, &[0.0, 0.0, half_pi], &[1.0, 2.0, 3.0]),
        vec![1.0, 2.0, 3.0]
    );
    let pts = points(
        10,
        50,
        &[(-5.0, 5.0), (-5.0, 5.0), (-4.0, 4.0)],
        &[(-1.0, 1.0); 3],
    );
    check_jacobians(&body, &pts, |x, u| {
        let (s, c) = x[2].sin_cos();
        let a = vec![
            vec![0.0, 0.0, -u[0] * s - u[1] * c],
            vec![0.0, 0.0, u[0] * c - u[1] * s],
            vec![0.0; 3],
        ];
        let b = vec![vec![c, -s, 0.0], vec![s, c, 0.0], vec![0.0, 0.0, 1.0]];
        (a, b)
    });
    check_jacobians(&world, &pts, |_, _| {
        let eye = |r: usize| (0..3).map(|c| if r == c { 1.0 } else { 0.0 }).collect();
        (vec![vec![0.0; 3]; 3], (0..3).map(eye).collect())
    });
    let expr = ExprModel::new(
        3,
        3,
        &["u1*cos(x3) - u2*sin(x3)", "u1*sin(x3) + u2*cos(x3)", "u3"],
        NO_PARAMS,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    check_same(&expr, &body, &pts);
}

/// `ė = f(e + x_d, u)`: values and Jacobians are those of `f` at `e + x_d`.
#[test]
fn error_coordinates_shift_the_state() {
    let xd = vec![0.1206, 1.1155];
    let shifted = ErrorCoordinates::new(Section44Agent, xd.clone());
    for (e, u) in points(11, 20, &[(-5.0, 5.0); 2], &[(-2.0, 2.0); 2]) {
        let x: Vec<f64> = e.iter().zip(&xd).map(|(a, b)| a + b).collect();
        assert_eq!(rhs(&shifted, &e, &u), rhs(&Section44Agent, &x, &u));
        let (a1, b1) = jacobians(&shifted, 0.0, &e, &u);
        let (a2, b2) = jacobians(&Section44Agent, 0.0, &x, &u);
        assert_eq!((a1, b1), (a2, b2));
    }
}

/// Remark E.1 claims `λ_min((𝐉 + 𝐉ᵀ)/2) > 0` on (E.3). With the sign of
/// (E.1e) the `e_o` row has `-cos ψ_e` on the diagonal, so the symmetric
/// part is indefinite; with [`HeadingSign::Flipped`] its eigenvalues are
/// `1` and `c (1 ± |e_o| / (2 e_d))`, positive when `e_d > |e_o| / 2`
/// (docs/models.md).
#[test]
fn remark_e1_fails_as_printed_and_holds_flipped_away_from_the_target() {
    let pts = points(
        12,
        200,
        &[(0.05, 5.0), (-3.0, 3.0), (-0.99, 0.99)],
        &[(-1.0, 1.0); 3],
    );
    for (e, u) in &pts {
        let lambda_min = |sign| {
            let (_, b) = jacobians(&AuvErrorKinematics { sign }, 0.0, e, u);
            let sym = (&b + b.transpose()) * 0.5;
            sym.symmetric_eigenvalues().min()
        };
        let c = (1.0 - e[2] * e[2]).sqrt();
        assert!(lambda_min(HeadingSign::Thesis) <= -c + 1e-12, "{e:?}");
        let want = (c * (1.0 - e[2].abs() / (2.0 * e[0]))).min(1.0);
        let got = lambda_min(HeadingSign::Flipped);
        assert!((got - want).abs() < 1e-12, "{e:?}: {got} vs {want}");
        assert_eq!(got > 0.0, e[0] > e[2].abs() / 2.0, "{e:?}");
    }
}
