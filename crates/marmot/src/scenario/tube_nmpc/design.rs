//! The `[sets]` and `[tube]` tables: the offline tube design of
//! `control::tube` with the constants the file gives, and, when it gives
//! any, the same design with every constant computed, for the summary to
//! show side by side (Section 4.4's printed constants disagree with the
//! model, see `docs/tube.md`).

use control::tube::{
    BoxSet, Disturbance, FirstOrderProblem, Gain, Region, SecondOrderGain, SecondOrderProblem,
    TubeDesign, TubeError,
};
use dynamics::models::Plant;
use toml::Spanned;

use super::model::Order;
use super::raw::{RawRegion, RawSets, RawTube};
use crate::input::{Located, Source};

/// The sets of Problem 4.1 as the file gives them.
pub(super) struct Sets {
    pub(super) state: BoxSet,
    pub(super) velocity: Option<Region>,
    pub(super) input: Region,
}

/// The design used, and the all-computed one beside it.
pub(super) struct Designs {
    pub(super) used: TubeDesign,
    pub(super) computed: Option<TubeDesign>,
    pub(super) notes: Vec<String>,
}

fn region(
    source: &Source,
    raw: &Spanned<RawRegion>,
    dim: usize,
    what: &str,
) -> Result<Region, Located> {
    let r = raw.get_ref();
    let bad = |msg: String| source.error_at(raw.span(), format!("sets.{what}: {msg}"));
    match (&r.lower, &r.upper, r.radius) {
        (Some(lo), Some(hi), None) => {
            if lo.len() != dim || hi.len() != dim {
                return Err(bad(format!("lower and upper need {dim} components")));
            }
            let b = BoxSet::new(lo.clone(), hi.clone());
            if b.is_valid() {
                Ok(Region::Box(b))
            } else {
                Err(bad("bounds must be finite with lower <= upper".into()))
            }
        }
        (None, None, Some(radius)) if radius.is_finite() && radius > 0.0 => {
            Ok(Region::Ball { dim, radius })
        }
        _ => Err(bad(
            "give `lower` and `upper` (a box) or a positive `radius` (a ball)".into(),
        )),
    }
}

/// Reads `[sets]` for a model with `order`, `n` states and `m` inputs.
pub(super) fn read_sets(
    source: &Source,
    raw: &Spanned<RawSets>,
    order: Order,
    n: usize,
    m: usize,
) -> Result<Sets, Located> {
    let s = raw.get_ref();
    let positions = match order {
        Order::First => n,
        Order::Second(p) => p,
    };
    let state = match region(source, &s.state, positions, "state")? {
        Region::Box(b) => b,
        Region::Ball { .. } => {
            return Err(source.error_at(s.state.span(), "sets.state must be a box"))
        }
    };
    let velocity = match (order, &s.velocity) {
        (Order::Second(p), Some(v)) => Some(region(source, v, p, "velocity")?),
        (Order::Second(_), None) => {
            return Err(source.error_at(raw.span(), "a second-order model needs sets.velocity"))
        }
        (Order::First, Some(v)) => {
            return Err(source.error_at(v.span(), "sets.velocity is for second-order models"))
        }
        (Order::First, None) => None,
    };
    Ok(Sets {
        state,
        velocity,
        input: region(source, &s.input, m, "input")?,
    })
}

/// Which constants the file gives.
fn gives_constants(t: &RawTube) -> bool {
    [
        t.lipschitz,
        t.j_lower,
        t.lipschitz_position,
        t.lipschitz_velocity,
        t.g_lower,
    ]
    .iter()
    .any(Option::is_some)
}

/// The design with the file's constants (`given = true`) or all computed.
fn design(
    plant: &Plant,
    order: Order,
    sets: &Sets,
    t: &RawTube,
    given: bool,
    radius: Option<f64>,
) -> Result<Result<TubeDesign, TubeError>, String> {
    let bound = Disturbance::Norm(*t.disturbance_bound.get_ref());
    let radius = radius.or(t.radius);
    Ok(match order {
        Order::First => {
            let gain = match (t.gain, radius) {
                (_, Some(r)) if t.gain.is_none() || !given => Gain::ForRadius(r),
                (Some(k), _) => Gain::Given(k),
                _ => return Err("give tube.gain (k) or tube.radius".into()),
            };
            let mut p =
                FirstOrderProblem::new(plant, sets.state.clone(), sets.input.clone(), bound, gain);
            if given {
                p.lipschitz = t.lipschitz;
                p.j_lower = t.j_lower;
            }
            p.feedback_directions = t.feedback_directions.clone();
            p.design()
        }
        Order::Second(_) => {
            let gain = match (t.gain, t.rho, radius) {
                (_, _, Some(r)) if t.gain.is_none() || !given => SecondOrderGain::ForRadius(r),
                (Some(k), Some(rho), _) => SecondOrderGain::Given { k, rho },
                _ => return Err("give tube.gain (k) with tube.rho, or tube.radius".into()),
            };
            let velocity = sets.velocity.clone().unwrap_or(Region::Ball {
                dim: 0,
                radius: 0.0,
            });
            let mut p = SecondOrderProblem::new(
                plant,
                sets.state.clone(),
                velocity,
                sets.input.clone(),
                bound,
                gain,
            );
            if given {
                p.lipschitz_position = t.lipschitz_position;
                p.lipschitz_velocity = t.lipschitz_velocity;
                p.g_lower = t.g_lower;
            }
            p.design()
        }
    })
}

/// The design the run uses, refused with the tube module's message, and
/// the computed comparison when constants are given.
pub(super) fn read_designs(
    source: &Source,
    plant: &Plant,
    order: Order,
    sets: &Sets,
    raw: &Spanned<RawTube>,
) -> Result<Designs, Located> {
    let t = raw.get_ref();
    let located = |msg: String| source.error_at(raw.span(), msg);
    let used = design(plant, order, sets, t, true, None)
        .map_err(located)?
        .map_err(|e| located(format!("the tube design is refused: {e}")))?;
    let mut notes = Vec::new();
    if !gives_constants(t) {
        return Ok(Designs {
            used,
            computed: None,
            notes,
        });
    }
    let computed = match design(plant, order, sets, t, false, None).map_err(located)? {
        Ok(d) => Some(d),
        Err(e) => {
            notes.push(format!(
                "with every constant computed, the given gain is refused: {e}"
            ));
            match design(plant, order, sets, t, false, Some(used.radius)).map_err(located)? {
                Ok(d) => {
                    notes.push(format!(
                        "with every constant computed, the tube radius {} needs k = {:.4}",
                        used.radius,
                        d.value(control::tube::ConstantId::Gain).unwrap_or(f64::NAN)
                    ));
                    Some(d)
                }
                Err(e) => {
                    notes.push(format!(
                        "with every constant computed, no design gives radius {}: {e}",
                        used.radius
                    ));
                    None
                }
            }
        }
    };
    if let Some(c) = &computed {
        for given in used.constants.iter().filter(|c| c.is_given()) {
            if let Some(value) = c.value(given.id) {
                if (value - given.value).abs() > 1e-6 * given.value.abs().max(1.0) {
                    notes.push(format!(
                        "given {} = {} but computed {} = {:.6}",
                        given.id, given.value, given.id, value
                    ));
                }
            }
        }
    }
    Ok(Designs {
        used,
        computed,
        notes,
    })
}
