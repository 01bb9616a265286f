//! Where in the file each agent and edge was written, and the validation
//! errors of a formation problem located at the entry they concern.

use std::ops::Range;

use control::formation::ValidationError;

use crate::input::{Located, Source};

/// Where in the file each edge and agent was written, for error messages.
pub(super) struct Spans {
    pub(super) team: Range<usize>,
    pub(super) edges_key: Range<usize>,
    pub(super) edges: Option<Vec<Range<usize>>>,
    pub(super) pairs: Vec<[usize; 2]>,
    pub(super) agents: Vec<Range<usize>>,
    pub(super) formation: Range<usize>,
    pub(super) velocity: Range<usize>,
    pub(super) control: Range<usize>,
}

/// Every validation error at the entry it concerns (the first one's position).
pub(super) fn invalid(source: &Source, spans: &Spans, errors: &[ValidationError]) -> Located {
    let span = errors.first().map_or(0..0, |e| error_span(spans, e));
    let lines: Vec<String> = errors.iter().map(|e| format!("  {e}")).collect();
    source.error_at(
        span,
        format!(
            "the formation problem is invalid ({} violation{}):\n{}",
            errors.len(),
            if errors.len() == 1 { "" } else { "s" },
            lines.join("\n")
        ),
    )
}

fn error_span(spans: &Spans, e: &ValidationError) -> Range<usize> {
    let agent = |a: usize| {
        spans
            .agents
            .get(a - 1)
            .cloned()
            .unwrap_or(spans.team.clone())
    };
    let edge = |pair: [usize; 2]| match &spans.edges {
        Some(edges) => spans
            .pairs
            .iter()
            .position(|&p| p == pair)
            .and_then(|k| edges.get(k).cloned())
            .unwrap_or(spans.team.clone()),
        None => agent(pair[1]),
    };
    match e {
        ValidationError::Graph(_) => spans
            .edges
            .as_ref()
            .map_or(spans.team.clone(), |_| spans.edges_key.clone()),
        ValidationError::Bounds { .. }
        | ValidationError::EdgeParameter { .. }
        | ValidationError::PitchInfeasible { .. } => spans.formation.clone(),
        ValidationError::InitialDistance { edge: pair, .. }
        | ValidationError::InitialDistanceEnvelope { edge: pair, .. }
        | ValidationError::InitialOrientation { edge: pair, .. } => edge(*pair),
        ValidationError::InitialPitch(p) => agent(p.agent),
        ValidationError::InitialVelocity { agent: a, .. } => agent(*a),
        ValidationError::AgentParameter { .. } => spans.control.clone(),
        ValidationError::VelocityParameter { .. } => spans.velocity.clone(),
    }
}
