//! Raw scenario to validated [`Scenario`]: the team and graph, the edge
//! specifications, the plant's bodies and the integrator, with errors located
//! in the file.

use control::formation::{Integrator, Problem, Rho0, VelocitySpec};
use dynamics::rigid_body::{BodyRanges, Disturbance};
use dynamics::{Dopri5, RigidBody, Rosenbrock, SplitMix64, Stepping};
use toml::Spanned;

use super::graph::{edge_specs, read_graph, sensing_note};
use super::raw::{
    RawIntegrator, RawPlant, RawRho0, RawScenario, RawSimulation, RawStepping, MAX_SAMPLES,
};
use super::spans::Spans;
use super::team::read_team;
use super::Scenario;
use crate::input::number::{self, Need};
use crate::input::{Located, Source};

/// Builds the [`Scenario`] and notes where its parts were written.
pub(super) fn build(source: &Source, raw: &RawScenario) -> Result<(Scenario, Spans), Located> {
    check_numbers(source, raw)?;
    let mut team = read_team(source, raw)?;
    let n = team.initial.len();
    let mut notes = Vec::new();
    let graph = read_graph(source, &team, &mut notes)?;
    team.spans.pairs = graph.edges().iter().map(|e| [e[0] + 1, e[1] + 1]).collect();
    let edges = edge_specs(source, raw, &team, &graph, &mut notes)?;
    sensing_note(&team, &mut notes);
    let bodies = read_bodies(source, &raw.plant, n)?;
    let (solver, outputs) = read_solver(source, &raw.simulation)?;
    let v = &raw.velocity.get_ref();
    let rho0 = match v.rho0 {
        RawRho0::Fixed(r) => Rho0::Fixed(r),
        RawRho0::Scaled { times, plus } => Rho0::Scaled { times, plus },
    };
    let problem = Problem {
        graph,
        edges,
        initial: team.initial,
        velocity: VelocitySpec {
            rho0,
            rho_inf: v.rho_inf,
            rate: v.l,
        },
        gains: team
            .gains
            .iter()
            .map(|g| g.unwrap_or(raw.control.get_ref().gamma))
            .collect(),
        pitch_margin: raw.simulation.get_ref().pitch_margin,
    };
    let scenario = Scenario {
        name: raw.name.clone().unwrap_or_else(|| source.name.clone()),
        problem,
        bodies,
        solver,
        outputs,
        radii: team.radii,
        bound: raw.simulation.get_ref().bound,
        notes,
    };
    Ok((scenario, team.spans))
}

/// One body per agent: `plant.bodies` as given, or drawn from the ranges with `plant.seed`.
fn read_bodies(
    source: &Source,
    plant: &Spanned<RawPlant>,
    n: usize,
) -> Result<Vec<RigidBody>, Located> {
    let p = plant.get_ref();
    if let Some(list) = &p.bodies {
        if list.len() != n {
            return Err(source.error_at(
                plant.span(),
                format!("plant.bodies has {} entries for {n} agents", list.len()),
            ));
        }
        return list
            .iter()
            .map(|b| {
                let r = b.get_ref();
                let d = Disturbance {
                    amplitude: r.amplitude,
                    frequency: r.frequency,
                    a1: r.a1,
                    a2: r.a2,
                };
                RigidBody::new(r.mass, r.inertia, p.gravity, d)
                    .map_err(|e| source.error_at(b.span(), e.to_string()))
            })
            .collect();
    }
    let Some(seed) = p.seed else {
        return Err(source.error_at(
            plant.span(),
            "give plant.seed (parameters drawn from the ranges) or plant.bodies",
        ));
    };
    let range = |r: &Spanned<[f64; 2]>, positive: bool| {
        let [lo, hi] = *r.get_ref();
        let ok = lo <= hi && lo.is_finite() && hi.is_finite() && (!positive || lo > 0.0);
        if ok {
            Ok((lo, hi))
        } else {
            let need = if positive { "0 < lo <= hi" } else { "lo <= hi" };
            Err(source.error_at(r.span(), format!("range [{lo}, {hi}]: need {need}")))
        }
    };
    let ranges = BodyRanges {
        mass: range(&p.mass, true)?,
        inertia: range(&p.inertia, true)?,
        amplitude: range(&p.amplitude, false)?,
        frequency: range(&p.frequency, false)?,
        a1: range(&p.a1, false)?,
        a2: range(&p.a2, false)?,
    };
    let mut rng = SplitMix64::new(seed);
    (0..n)
        .map(|_| {
            ranges
                .sample(&mut rng, p.gravity)
                .map_err(|e| source.error_at(plant.span(), e.to_string()))
        })
        .collect()
}

/// Range checks of `[formation]`'s distances and `[plant]`'s gravity, which
/// the specification takes as given (its own checks cover the envelopes).
fn check_numbers(source: &Source, raw: &RawScenario) -> Result<(), Located> {
    let (f, span) = (raw.formation.get_ref(), raw.formation.span());
    number::check_opt(
        source,
        span.clone(),
        "formation.d_col",
        f.d_col,
        Need::Positive,
    )?;
    number::check_opt(
        source,
        span.clone(),
        "formation.d_con",
        f.d_con,
        Need::Positive,
    )?;
    number::check_opt(
        source,
        span.clone(),
        "formation.C_col",
        f.c_col,
        Need::Finite,
    )?;
    number::check_opt(source, span, "formation.C_con", f.c_con, Need::Finite)?;
    let gravity = raw.plant.get_ref().gravity;
    number::check(
        source,
        raw.plant.span(),
        "plant.gravity",
        gravity,
        Need::Finite,
    )?;
    Ok(())
}

/// The integrator and the output times `0, 1/rate, ...`, ending at `duration`.
fn read_solver(
    source: &Source,
    simulation: &Spanned<RawSimulation>,
) -> Result<(Integrator, Vec<f64>), Located> {
    let s = simulation.get_ref();
    let duration = *s.duration.get_ref();
    let rate = *s.output_rate.get_ref();
    if !(duration.is_finite() && duration > 0.0) {
        return Err(source.error_at(
            s.duration.span(),
            format!("duration must be positive, got {duration}"),
        ));
    }
    if !(rate.is_finite() && rate > 0.0) {
        return Err(source.error_at(
            s.output_rate.span(),
            format!("output_rate must be positive, got {rate}"),
        ));
    }
    if !(s.max_samples.is_finite() && s.max_samples >= 1.0) {
        return Err(source.error_at(
            simulation.span(),
            format!(
                "simulation.max_samples must be a finite number of at least 1, got {}",
                s.max_samples
            ),
        ));
    }
    if duration * rate > s.max_samples {
        return Err(source.error_at(
            s.duration.span(),
            format!(
                "duration {duration} x output_rate {rate} = {:e} samples exceeds the limit of {:e} (simulation.max_samples raises it; default {MAX_SAMPLES:e}; or shorten simulation.duration or lower simulation.output_rate)",
                duration * rate,
                s.max_samples
            ),
        ));
    }
    let positive = [
        ("rtol", s.rtol),
        ("atol", s.atol),
        ("min_step", s.min_step),
        ("bound", s.bound),
    ];
    if let Some((what, v)) = positive.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
        return Err(source.error_at(
            simulation.span(),
            format!("simulation.{what} must be positive, got {v}"),
        ));
    }
    let count = (duration * rate + 1e-9).floor() as usize;
    let mut outputs: Vec<f64> = (0..=count).map(|k| k as f64 / rate).collect();
    if outputs.last().is_some_and(|&t| t < duration - 1e-12) {
        outputs.push(duration);
    }
    let stepping = match s.stepping {
        RawStepping::Dense => Stepping::Dense,
        RawStepping::Exact => Stepping::Exact,
    };
    let max_step = s.max_step.unwrap_or(f64::INFINITY);
    let solver = match s.integrator {
        RawIntegrator::Dopri5 => Integrator::Explicit(Dopri5 {
            rtol: s.rtol,
            atol: s.atol,
            min_step: s.min_step,
            max_step,
            stepping,
            ..Dopri5::default()
        }),
        RawIntegrator::Rosenbrock => Integrator::LinearlyImplicit {
            solver: Rosenbrock {
                rtol: s.rtol,
                atol: s.atol,
                min_step: s.min_step,
                max_step,
                stepping,
                ..Rosenbrock::default()
            },
            // One thread: two, with threads started per evaluation, were
            // slower at every size measured (docs/benchmarks.md).
            threads: 1,
        },
    };
    Ok((solver, outputs))
}
