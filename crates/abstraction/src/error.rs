//! The crate's one error type.
//!
//! Policy: misuse by the calling program (slices of the wrong length, a
//! neighbour tuple of the wrong arity, an agent index out of range) panics
//! with a message; everything a user can get wrong in a description (a
//! graph, a region, a discretization that is not well-posed) is returned as
//! an [`AbstractionError`] that explains itself with the numbers involved.
//!
//! Agents are 0-based indices in the fields (as everywhere in the API) but
//! 1-based in the messages, as users number them in their files (agent 1 is
//! index 0); thus `SelfLoop(4)` reads "edge {5, 5} is a self-loop". Axes
//! likewise: axis 0 is "coordinate 1" of a `lo`/`hi` list.

use thiserror::Error;

/// Why a description cannot be abstracted.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AbstractionError {
    /// A graph with fewer than two agents.
    #[error("the communication graph needs at least 2 agents, got {0}")]
    TooFewAgents(usize),
    /// An edge naming an agent that does not exist.
    #[error("edge {{{}, {}}} names an agent outside 1..={agents}", a + 1, b + 1)]
    EdgeOutOfRange {
        /// One end.
        a: usize,
        /// The other end.
        b: usize,
        /// The number of agents.
        agents: usize,
    },
    /// An edge from an agent to itself.
    #[error("edge {{{}, {}}} is a self-loop", .0 + 1, .0 + 1)]
    SelfLoop(usize),
    /// The same edge twice.
    #[error("edge {{{}, {}}} is given twice", a + 1, b + 1)]
    DuplicateEdge {
        /// One end.
        a: usize,
        /// The other end.
        b: usize,
    },
    /// Assumption 6.1 fails: some agent cannot be reached from the first (index 0).
    #[error("the communication graph is not connected (Assumption 6.1): agent {} cannot be reached from agent 1", .0 + 1)]
    Disconnected(usize),
    /// A parameter that must be a positive finite number is not.
    #[error("{name} must be a positive finite number, got {value}")]
    NotPositive {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A constant derived from the data overflowed (or underflowed to an
    /// indefinite value): every check of (6.8)-(6.9) would pass vacuously.
    #[error("the constant {name} = {value} is not finite with v_max = {v_max:e}: v_max is too large for the constants of (6.8)-(6.9) (or d_max too small) to be computed in floating point")]
    NotFinite {
        /// The constant.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The input bound it was derived from.
        v_max: f64,
    },
    /// A region of the decomposition reaches outside the region of interest.
    #[error("region `{name}` reaches outside the region of interest on coordinate {}: [{lo}, {hi}] is not inside [{roi_lo}, {roi_hi}] (Def. 6.1: the regions decompose the region of interest)", axis + 1)]
    RegionOutside {
        /// The region's name.
        name: String,
        /// The axis.
        axis: usize,
        /// The region's bounds on that axis.
        lo: f64,
        /// Upper bound.
        hi: f64,
        /// The region of interest's bounds on that axis.
        roi_lo: f64,
        /// Upper bound.
        roi_hi: f64,
    },
    /// The design parameter λ of (6.8)-(6.9) outside (0, 1).
    #[error("the design parameter λ must lie in (0, 1), got {0}")]
    LambdaOutOfRange(f64),
    /// R̄ of Theorem 6.1 not above `K2 v_max`.
    #[error("R̄ = {r_bar} must exceed K2·v_max = {k2} · {v_max} = {} (Theorem 6.1)", k2 * v_max)]
    RadiusTooSmall {
        /// The R̄ asked for.
        r_bar: f64,
        /// K2 of Theorem 6.1.
        k2: f64,
        /// The input bound.
        v_max: f64,
    },
    /// (C1) asks for `M > v_max`.
    #[error("(C1) needs the coupling bound M = {m} to exceed v_max = {v_max}")]
    VelocityNotBelowBound {
        /// The coupling bound M.
        m: f64,
        /// The input bound.
        v_max: f64,
    },
    /// (6.8) fails: the cells are too large for this input bound and λ.
    #[error("cell diameter d_max = {d_max} violates (6.8): with v_max = {v_max}, λ = {lambda}, M·L = {ml} the discriminant (1-λ)²v_max² - 4·M·L·d_max = {discriminant} is negative, so no time step works; the largest admissible diameter is (1-λ)²v_max²/(4·M·L) = {largest}")]
    DiameterTooLarge {
        /// The diameter asked for.
        d_max: f64,
        /// The largest diameter (6.8) admits.
        largest: f64,
        /// The input bound.
        v_max: f64,
        /// The design parameter.
        lambda: f64,
        /// The product M·L.
        ml: f64,
        /// The (negative) discriminant of (6.9).
        discriminant: f64,
    },
    /// (6.9) fails: the time step lies outside `[τ-, τ+]`.
    #[error("time step δt = {dt} violates (6.9): with d_max = {d_max}, v_max = {v_max}, λ = {lambda}, M·L = {ml} it must lie in [τ-, τ+] = [{lower:e}, {upper:e}] (where M·L·δt² - (1-λ)·v_max·δt + d_max <= 0)")]
    TimeStepOutside {
        /// The time step asked for.
        dt: f64,
        /// τ- of (6.9).
        lower: f64,
        /// τ+ of (6.9).
        upper: f64,
        /// The cell diameter.
        d_max: f64,
        /// The input bound.
        v_max: f64,
        /// The design parameter.
        lambda: f64,
        /// The product M·L.
        ml: f64,
    },
    /// A box whose lower corner is not below its upper corner on some axis.
    #[error("box `{name}`: on coordinate {} the lower bound {lo} is not below the upper bound {hi}", axis + 1)]
    EmptyBox {
        /// The box's name.
        name: String,
        /// The axis.
        axis: usize,
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
    /// A box of another dimension than the region of interest.
    #[error("box `{name}` has dimension {got}, the region of interest has {expected}")]
    DimensionMismatch {
        /// The box's name.
        name: String,
        /// Its dimension.
        got: usize,
        /// The expected dimension.
        expected: usize,
    },
    /// Two regions of the decomposition overlap (Def. 6.1 asks for disjoint interiors).
    #[error("regions `{a}` and `{b}` overlap: the interiors of a cell decomposition must be disjoint (Def. 6.1)")]
    Overlap {
        /// One region.
        a: String,
        /// The other.
        b: String,
    },
    /// A service offered to two agents (Section 6.4 asks Σ_i ∩ Σ_j = ∅).
    #[error("service `{service}` is offered to agents {} and {}: the agents' service sets must be disjoint (Section 6.4)", a + 1, b + 1)]
    SharedService {
        /// The service.
        service: String,
        /// One agent.
        a: usize,
        /// The other.
        b: usize,
    },
    /// A region labels services for an agent that does not exist.
    #[error("region `{region}` labels services for agent {}, but there are {agents} agents", agent + 1)]
    UnknownAgent {
        /// The region.
        region: String,
        /// The agent named.
        agent: usize,
        /// The number of agents.
        agents: usize,
    },
    /// The uniform grid would have too many cells.
    #[error("a grid of diameter {d_max} over the region of interest has {cells} cells, more than the limit of {limit} grid cells (the `max_cells` of `Cells::compliant`; or raise d_max or shrink the region of interest)")]
    TooManyCells {
        /// The diameter.
        d_max: f64,
        /// The number of grid cells it needs (saturated).
        cells: u128,
        /// The limit.
        limit: usize,
    },
    /// Cells larger than the discretization's diameter (Remark 6.4 allows
    /// only smaller ones).
    #[error("the cells have diameter up to {d_hat}, above the discretization's d_max = {d_max} (Remark 6.4 allows only smaller cells)")]
    CellsTooLarge {
        /// The largest cell diameter d̂_max.
        d_hat: f64,
        /// The discretization's d_max.
        d_max: f64,
    },
    /// A point outside the cells.
    #[error("point {0:?} lies in no cell of the abstraction")]
    OutsideCells(Vec<f64>),
    /// A point outside the cell it is said to be in.
    #[error("point {point:?} is not in cell {cell}")]
    NotInCell {
        /// The point.
        point: Vec<f64>,
        /// The cell.
        cell: usize,
    },
    /// A target cell that is not a successor for this configuration.
    #[error("cell {target} is not a successor of cell {own} for agent {} in this configuration (its distance {distance} to the reference endpoint is not below the ball radius {radius})", agent + 1)]
    NotASuccessor {
        /// The agent.
        agent: usize,
        /// Its cell.
        own: usize,
        /// The target asked for.
        target: usize,
        /// Distance from the reference endpoint to the target cell.
        distance: f64,
        /// The radius λ·v_max·δt.
        radius: f64,
    },
    /// An endpoint outside the reachable ball.
    #[error("endpoint {point:?} is at distance {distance} from the reference endpoint, beyond the reachable radius λ·v_max·δt = {radius}")]
    OutsideBall {
        /// The endpoint.
        point: Vec<f64>,
        /// Its distance from the reference endpoint.
        distance: f64,
        /// The radius.
        radius: f64,
    },
    /// δt has no exact decimal form for a WTS weight.
    #[error("δt = {0} cannot be written as an exact transition weight")]
    Weight(f64),
    /// The WTS handed to `mitl` is not one (for example, no initial state).
    #[error(transparent)]
    Wts(#[from] mitl::WtsError),
}

#[cfg(test)]
mod tests {
    use super::AbstractionError;

    #[test]
    fn messages_number_agents_from_one() {
        assert_eq!(
            AbstractionError::SelfLoop(4).to_string(),
            "edge {5, 5} is a self-loop"
        );
        let e = AbstractionError::Disconnected(2).to_string();
        assert!(e.ends_with("agent 3 cannot be reached from agent 1"), "{e}");
        let e = AbstractionError::SharedService {
            service: "s".into(),
            a: 0,
            b: 1,
        };
        assert!(e.to_string().contains("offered to agents 1 and 2"), "{e}");
        let e = AbstractionError::EdgeOutOfRange {
            a: 0,
            b: 8,
            agents: 5,
        };
        assert_eq!(e.to_string(), "edge {1, 9} names an agent outside 1..=5");
        let e = AbstractionError::EmptyBox {
            name: "b".into(),
            axis: 1,
            lo: 2.0,
            hi: 1.0,
        };
        assert!(e.to_string().contains("on coordinate 2 "), "{e}");
    }
}
