//! The nominal model between sampling instants: the input held over one
//! period `[t_k, t_k + h]` (the sampled-data law of (7.8)), integrated by
//! classical RK4 with at least the DFHOCP's own substeps, so that the
//! simulated state is the one the solver predicted; and the predicted
//! positions of a given input sequence (the fallback's publication).

use control::nmpc::Dfhocp;
use dynamics::{rk4_step, Model, Scalar};

/// `ẋ = f(t, x, u) + w` with `w` held: the real plant under an additive
/// disturbance.
pub(crate) struct Disturbed<'a, M> {
    pub(crate) model: &'a M,
    pub(crate) w: &'a [f64],
}

impl<M: Model> Model for Disturbed<'_, M> {
    fn state_dim(&self) -> usize {
        self.model.state_dim()
    }

    fn input_dim(&self) -> usize {
        self.model.input_dim()
    }

    fn rhs<S: Scalar>(&self, t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        self.model.rhs(t, x, u, dx);
        for (d, &w) in dx.iter_mut().zip(self.w) {
            *d += S::from(w);
        }
    }
}

/// A disturbance buffer and the function that refills it.
pub(crate) type Noise<'a> = (&'a mut [f64], &'a mut dyn FnMut(&mut [f64]));

/// Integrates `x` over one period of `ocp` from `t0` with the input `u`
/// held, calling `observe(x)` at the `samples` equally spaced instants
/// `t0 + j h / samples`, `j = 1, …, samples` (the last is `t0 + h`). Each
/// sample interval takes `⌈substeps / samples⌉` RK4 steps. When `w` is
/// given, `draw(w)` fills the additive disturbance held over each sample
/// interval (`ẋ = f(t, x, u) + w`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn advance<M: Model>(
    model: &M,
    ocp: &Dfhocp,
    t0: f64,
    x: &mut [f64],
    u: &[f64],
    samples: usize,
    mut w: Option<Noise<'_>>,
    mut observe: impl FnMut(&[f64]),
) {
    let (samples, dt, steps) = crate::tube::substep(&ocp.data().horizon, samples);
    for j in 0..samples {
        if let Some((w, draw)) = &mut w {
            draw(w);
        }
        for s in 0..steps {
            let t = t0 + (j * steps + s) as f64 * dt;
            match &w {
                None => rk4_step(model, t, dt, x, u),
                Some((w, _)) => rk4_step(&Disturbed { model, w }, t, dt, x, u),
            }
        }
        observe(x);
    }
}

/// The predicted positions (the components `ocp.data().position`) of
/// `inputs` from `x0` at `k = 0, …, N`, with the DFHOCP's discretisation,
/// written into `out` row after row.
pub(crate) fn predict<M: Model>(
    model: &M,
    ocp: &Dfhocp,
    x0: &[f64],
    inputs: &[f64],
    t0: f64,
    out: &mut [f64],
) {
    let data = ocp.data();
    let (m, position) = (ocp.input_dim(), &data.position);
    let dt = data.horizon.step / data.horizon.substeps as f64;
    let mut x = x0.to_vec();
    for (s, row) in out.chunks_mut(position.len().max(1)).enumerate() {
        for (o, &c) in row.iter_mut().zip(position) {
            *o = x[c];
        }
        if s < data.horizon.steps {
            let u = &inputs[s * m..(s + 1) * m];
            for j in 0..data.horizon.substeps {
                let t = t0 + s as f64 * data.horizon.step + j as f64 * dt;
                rk4_step(model, t, dt, &mut x, u);
            }
        }
    }
}

/// `u_s ← u_{s+1}`, the last input repeated: the previous solution shifted
/// by one period (Section 4.3.2).
pub(crate) fn shift_inputs(plan: &mut [f64], m: usize) {
    if plan.len() > m {
        plan.copy_within(m.., 0);
        let len = plan.len();
        plan.copy_within(len - 2 * m..len - m, len - m);
    }
}
