//! The scenario file as written: serde types for each table, their defaults,
//! and the [`Angle`] that reads `"pi/4"` as well as numbers.

use std::fmt;

use dynamics::rigid_body::STANDARD_GRAVITY;
use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    #[allow(dead_code)]
    kind: String,
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    pub(super) simulation: Spanned<RawSimulation>,
    pub(super) plant: Spanned<RawPlant>,
    pub(super) team: Option<Spanned<RawTeam>>,
    pub(super) random_team: Option<Spanned<RawRandomTeam>>,
    pub(super) formation: Spanned<RawFormation>,
    pub(super) performance: Spanned<RawPerformance>,
    pub(super) velocity: Spanned<RawVelocity>,
    pub(super) control: Spanned<RawControl>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSimulation {
    pub(super) duration: Spanned<f64>,
    #[serde(default = "default_rate")]
    pub(super) output_rate: Spanned<f64>,
    #[serde(default = "default_rtol")]
    pub(super) rtol: f64,
    #[serde(default = "default_atol")]
    pub(super) atol: f64,
    #[serde(default = "default_min_step")]
    pub(super) min_step: f64,
    pub(super) max_step: Option<f64>,
    #[serde(default)]
    pub(super) stepping: RawStepping,
    #[serde(default)]
    pub(super) integrator: RawIntegrator,
    #[serde(default = "default_pitch_margin")]
    pub(super) pitch_margin: f64,
    #[serde(default = "default_bound")]
    pub(super) bound: f64,
    /// The most output samples `duration × output_rate`.
    #[serde(default = "default_max_samples")]
    pub(super) max_samples: f64,
}

/// Default of `simulation.max_samples`.
pub(super) const MAX_SAMPLES: f64 = 1e7;

fn default_max_samples() -> f64 {
    MAX_SAMPLES
}

fn default_rate() -> Spanned<f64> {
    Spanned::new(0..0, 100.0)
}
fn default_rtol() -> f64 {
    1e-6
}
fn default_atol() -> f64 {
    1e-8
}
fn default_min_step() -> f64 {
    1e-12
}
fn default_pitch_margin() -> f64 {
    0.01
}
fn default_bound() -> f64 {
    1e6
}

#[derive(Clone, Copy, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum RawStepping {
    #[default]
    Dense,
    Exact,
}

/// `simulation.integrator`: the explicit Dormand–Prince 5(4) (the default:
/// earlier runs keep their results, and it is 1.3-4× more accurate at the
/// same tolerances) or the linearly implicit ROS34PW2 (4-5× faster at 4-10
/// agents, 1.3× at 100, 0.7× at 1000: `docs/benchmarks.md` "Formation control").
#[derive(Clone, Copy, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum RawIntegrator {
    #[default]
    Dopri5,
    Rosenbrock,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPlant {
    pub(super) seed: Option<u64>,
    #[serde(default = "default_gravity")]
    pub(super) gravity: f64,
    #[serde(default = "positive_unit")]
    pub(super) mass: Spanned<[f64; 2]>,
    #[serde(default = "positive_unit")]
    pub(super) inertia: Spanned<[f64; 2]>,
    #[serde(default = "unit")]
    pub(super) amplitude: Spanned<[f64; 2]>,
    #[serde(default = "unit")]
    pub(super) frequency: Spanned<[f64; 2]>,
    #[serde(default = "unit")]
    pub(super) a1: Spanned<[f64; 2]>,
    #[serde(default = "unit")]
    pub(super) a2: Spanned<[f64; 2]>,
    pub(super) bodies: Option<Vec<Spanned<RawBody>>>,
}

fn default_gravity() -> f64 {
    STANDARD_GRAVITY
}
fn positive_unit() -> Spanned<[f64; 2]> {
    Spanned::new(0..0, [0.1, 1.0])
}
fn unit() -> Spanned<[f64; 2]> {
    Spanned::new(0..0, [0.0, 1.0])
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawBody {
    pub(super) mass: f64,
    pub(super) inertia: [f64; 3],
    #[serde(default)]
    pub(super) amplitude: f64,
    #[serde(default)]
    pub(super) frequency: f64,
    #[serde(default)]
    pub(super) a1: f64,
    #[serde(default)]
    pub(super) a2: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTeam {
    pub(super) radius: Option<f64>,
    pub(super) sensing: Option<f64>,
    pub(super) agents: Vec<Spanned<RawAgent>>,
    pub(super) edges: Option<Spanned<Vec<Spanned<RawEdge>>>>,
}

/// `[l, m]`, or `{ edge = [l, m], d_des = ..., q_des = [...] }` overriding `[formation]`.
#[derive(Deserialize)]
#[serde(untagged)]
pub(super) enum RawEdge {
    Pair([usize; 2]),
    Table(RawEdgeTable),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawEdgeTable {
    pub(super) edge: [usize; 2],
    pub(super) d_des: Option<f64>,
    pub(super) q_des: Option<[Angle; 3]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAgent {
    pub(super) position: [f64; 3],
    #[serde(default)]
    pub(super) orientation: [Angle; 3],
    #[serde(default)]
    pub(super) velocity: [f64; 6],
    pub(super) radius: Option<f64>,
    pub(super) sensing: Option<f64>,
    pub(super) gamma: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRandomTeam {
    pub(super) agents: usize,
    pub(super) seed: u64,
    pub(super) radius: f64,
    pub(super) sensing: f64,
    #[serde(default = "default_gap")]
    pub(super) gap: f64,
    #[serde(default)]
    pub(super) q_max: Angle,
    /// The most `agents` (placement is quadratic in the team's size).
    #[serde(default = "default_max_agents")]
    pub(super) max_agents: usize,
}

fn default_gap() -> f64 {
    0.1
}

/// Default of `random_team.max_agents`.
pub(super) const MAX_RANDOM_AGENTS: usize = 10_000;

fn default_max_agents() -> usize {
    MAX_RANDOM_AGENTS
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFormation {
    pub(super) d_des: f64,
    pub(super) q_des: [Angle; 3],
    pub(super) d_col: Option<f64>,
    pub(super) d_con: Option<f64>,
    #[serde(rename = "C_col")]
    pub(super) c_col: Option<f64>,
    #[serde(rename = "C_con")]
    pub(super) c_con: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPerformance {
    pub(super) rho_p_inf: f64,
    pub(super) l_p: f64,
    pub(super) rho_q0: Angle,
    pub(super) rho_q_inf: Angle,
    pub(super) l_q: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawVelocity {
    pub(super) rho0: RawRho0,
    pub(super) rho_inf: f64,
    pub(super) l: f64,
}

#[derive(Deserialize)]
#[serde(untagged)]
pub(super) enum RawRho0 {
    Fixed(f64),
    Scaled { times: f64, plus: f64 },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawControl {
    pub(super) gamma: f64,
}

/// An angle: a number (radians) or a string `"pi/4"`, `"-2*pi/3"`, `"pi"`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Angle(pub(super) f64);

impl<'de> Deserialize<'de> for Angle {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Angle, D::Error> {
        d.deserialize_any(AngleVisitor)
    }
}

struct AngleVisitor;

impl Visitor<'_> for AngleVisitor {
    type Value = Angle;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("an angle in radians: a number, or a string like \"pi/4\" or \"-2*pi/3\"")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Angle, E> {
        Ok(Angle(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Angle, E> {
        Ok(Angle(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Angle, E> {
        Ok(Angle(v as f64))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Angle, E> {
        parse_angle(v).map(Angle).ok_or_else(|| {
            E::custom(format!(
                "`{v}` is not an angle: write a number, or `[-][a*]pi[/b]` like \"pi/4\""
            ))
        })
    }
}

/// `[-][a*]pi[/b]`, or a plain number.
fn parse_angle(text: &str) -> Option<f64> {
    let t = text.trim();
    if let Ok(x) = t.parse::<f64>() {
        return Some(x);
    }
    let (sign, t) = match t.strip_prefix('-') {
        Some(rest) => (-1.0, rest.trim()),
        None => (1.0, t),
    };
    let (factor, t) = match t.split_once('*') {
        Some((a, rest)) => (a.trim().parse::<f64>().ok()?, rest.trim()),
        None => (1.0, t),
    };
    let (pi, divisor) = match t.split_once('/') {
        Some((p, b)) => (p.trim(), b.trim().parse::<f64>().ok()?),
        None => (t, 1.0),
    };
    (pi == "pi" && divisor != 0.0).then(|| sign * factor * std::f64::consts::PI / divisor)
}
