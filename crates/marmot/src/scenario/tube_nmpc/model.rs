//! The `[model]` table: a built-in plant by name with its parameters, or
//! expressions (`f` for `ẋ = f(x, u)`, `field` and `g` for App. D), and the
//! disturbance `w`; expression errors located at the character of the entry.

use std::ops::Range;

use control::decentralized::DisturbanceFn;
use dynamics::expr::{ExprDisturbance, ExprError, ExprField, ExprModel};
use dynamics::models::{
    AuvErrorKinematics, DampedOscillator, HeadingSign, Omnidirectional, Plant, SecondOrder,
    Section44Agent, Unicycle,
};
use dynamics::Model;
use toml::Spanned;

use super::raw::RawModel;
use crate::input::{Located, Source};

/// The built-in models a scenario names with `builtin = "..."`.
pub(super) const BUILTINS: &str = "section44, damped, auv-error, unicycle, omnidirectional";

/// First order `ẋ = f(x, u)` (Ch. 4, App. E) or second order `[x; v]` (App. D).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Order {
    First,
    /// With `n` positions (state `2n`).
    Second(usize),
}

/// The plant, its order and the disturbance built from `[model]`.
pub(crate) struct BuiltModel {
    pub(crate) plant: Plant,
    pub(crate) order: Order,
    pub(crate) disturbance: Option<ExprDisturbance>,
}

/// Reads `[model]`.
pub(crate) fn read_model(source: &Source, raw: &Spanned<RawModel>) -> Result<BuiltModel, Located> {
    let m = raw.get_ref();
    let params: Vec<(String, f64)> = m.params.iter().map(|(k, v)| (k.clone(), *v)).collect();
    let at = |span: Range<usize>, msg: String| source.error_at(span, msg);
    let (plant, order) = match (&m.builtin, &m.f, &m.field) {
        (Some(name), None, None) => builtin(source, raw, name)?,
        (None, Some(f), None) => {
            let n = f.get_ref().len();
            let strings: Vec<&str> = f.get_ref().iter().map(|s| s.get_ref().as_str()).collect();
            let model = ExprModel::new(n, m.inputs.unwrap_or(n), &strings, &params)
                .map_err(|e| expr_error(source, f, &e))?;
            (Plant::FirstOrder(model), Order::First)
        }
        (None, None, Some(field)) => {
            let n = field.get_ref().len();
            let strings: Vec<&str> = field.get_ref().iter().map(|s| s.get_ref().as_str()).collect();
            let f = ExprField::new(n, &strings, &params).map_err(|e| expr_error(source, field, &e))?;
            let g = m.g.as_ref().ok_or_else(|| at(raw.span(), "a second-order model (`field`) needs `g`, the input matrix G of (D.1b), by rows".into()))?;
            let model = SecondOrder::new(f, g.get_ref()).map_err(|e| at(g.span(), e.to_string()))?;
            (Plant::SecondOrder(model), Order::Second(n))
        }
        _ => {
            return Err(at(
                raw.span(),
                format!("give exactly one of `builtin` ({BUILTINS}), `f` (first order) or `field` (second order)"),
            ))
        }
    };
    let disturbance = match &m.w {
        None => None,
        Some(w) => {
            let strings: Vec<&str> = w.get_ref().iter().map(|s| s.get_ref().as_str()).collect();
            let built = match order {
                Order::First => ExprDisturbance::new(plant.state_dim(), &strings, &params),
                Order::Second(n) => ExprDisturbance::second_order(n, &strings, &params),
            };
            Some(built.map_err(|e| expr_error(source, w, &e))?)
        }
    };
    Ok(BuiltModel {
        plant,
        order,
        disturbance,
    })
}

fn builtin(
    source: &Source,
    raw: &Spanned<RawModel>,
    name: &Spanned<String>,
) -> Result<(Plant, Order), Located> {
    let m = raw.get_ref();
    let model_error = |e: dynamics::models::ModelError| source.error_at(raw.span(), e.to_string());
    Ok(match name.get_ref().as_str() {
        "section44" => (Plant::Section44(Section44Agent), Order::First),
        "damped" => {
            let need = |v: &Option<Vec<f64>>, what: &str| {
                v.clone().ok_or_else(|| {
                    source.error_at(raw.span(), format!("model `damped` needs `{what}`"))
                })
            };
            let field = DampedOscillator::new(need(&m.k, "k")?, need(&m.d, "d")?, need(&m.c, "c")?)
                .map_err(model_error)?;
            let n = m.k.as_ref().map_or(0, Vec::len);
            let g = m.g.as_ref().ok_or_else(|| {
                source.error_at(
                    raw.span(),
                    "model `damped` needs `g`, the input matrix G of (D.1b), by rows",
                )
            })?;
            let model = SecondOrder::new(field, g.get_ref())
                .map_err(|e| source.error_at(g.span(), e.to_string()))?;
            (Plant::DampedSecondOrder(model), Order::Second(n))
        }
        "auv-error" => {
            let sign = match m.sign.as_ref().map(|s| (s.get_ref().as_str(), s.span())) {
                None | Some(("thesis", _)) => HeadingSign::Thesis,
                Some(("flipped", _)) => HeadingSign::Flipped,
                Some((other, span)) => {
                    return Err(source
                        .error_at(span, format!("unknown sign `{other}` (thesis or flipped)")))
                }
            };
            (Plant::AuvError(AuvErrorKinematics { sign }), Order::First)
        }
        "unicycle" => (Plant::Unicycle(Unicycle), Order::First),
        "omnidirectional" => (
            Plant::Omnidirectional(Omnidirectional {
                body_frame: m.body_frame.unwrap_or(true),
            }),
            Order::First,
        ),
        other => {
            return Err(source.error_at(
                name.span(),
                format!("unknown model `{other}` (built-in models: {BUILTINS})"),
            ))
        }
    })
}

/// An expression error at the character it concerns: the entry's opening
/// quote plus the error's column (exact for strings without escapes on one
/// line, see `docs/models.md`), or the entry or list when it has none.
fn expr_error(source: &Source, list: &Spanned<Vec<Spanned<String>>>, e: &ExprError) -> Located {
    let entry = e.index().and_then(|i| list.get_ref().get(i));
    let span = entry.map_or(list.span(), Spanned::span);
    let (line, mut column) = source.line_col(span.start);
    if let (Some(_), Some(c)) = (entry, e.column()) {
        column += c;
    }
    Located {
        file: source.name.clone(),
        position: Some((line, column)),
        message: e.to_string(),
    }
}

/// The disturbance as the closed loop takes it: `w` on the state
/// derivative (first order) or on `v̇` (second order, zero on `ẋ`).
pub(super) fn disturbance_fn(built: &BuiltModel) -> DisturbanceFn {
    let w = built.disturbance.clone();
    let order = built.order;
    Box::new(move |t, x, _nominal, out| {
        out.fill(0.0);
        if let Some(w) = &w {
            match order {
                Order::First => w.eval(t, x, out),
                Order::Second(n) => w.eval(t, x, &mut out[n..]),
            }
        }
    })
}
