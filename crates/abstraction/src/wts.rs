//! The agents' weighted transition systems `T_i` of Def. 6.2 over the
//! compliant cells `Ŝ`, coupled through their actions: the transitions of
//! agent `i` from cell `l_i` depend on the cells `l_j` of its neighbours,
//! so they are computed on the fly from the tuple `pr_i(l) = (l_i, l_j...)`.
//!
//! A cell `l'` is a successor of `l_i` under `(l_j...)` when its interior
//! meets the open ball of radius `λ v_max δt` around the reference endpoint
//! `χ(δt)` (cell centres as reference points). Then some endpoint `p` lies
//! in `l'` and in the ball, and the law of [`crate::transition`] drives the
//! agent from every point of `l_i` to `p` in exactly `δt` with
//! `‖u_i‖ <= v_max`, whatever the neighbours do from their cells: the
//! transition is well-posed. The converse is not claimed: the WTS is a sound
//! under-approximation of what the agent can do.

use std::collections::BTreeSet;

use mitl::{Time, Wts};

use crate::cells::{CellId, Cells};
use crate::coupling::Coupling;
use crate::discretization::Discretization;
use crate::error::AbstractionError;
use crate::transition::{reference_endpoint, TransitionLaw};

/// How far, relative to `d_max`, a transition's start may lie outside its
/// cell: integration error only. The input bound of docs/abstraction.md has
/// strict slack, which covers it.
pub const ROUNDING: f64 = 1e-9;

/// A well-posed space-time discretization of coupled agents over compliant
/// cells: everything the per-agent WTSs need.
#[derive(Clone, Debug)]
pub struct Abstraction<C: Coupling> {
    coupling: C,
    cells: Cells,
    discretization: Discretization,
}

impl<C: Coupling> Abstraction<C> {
    /// The abstraction of `coupling` over `cells` with `discretization`.
    ///
    /// # Errors
    /// Cells of another dimension than the agents', or cells larger than the
    /// discretization's `d_max` (Remark 6.4 allows smaller ones only).
    pub fn new(
        coupling: C,
        cells: Cells,
        discretization: Discretization,
    ) -> Result<Abstraction<C>, AbstractionError> {
        if cells.roi().dim() != coupling.dim() {
            return Err(AbstractionError::DimensionMismatch {
                name: "the region of interest".into(),
                got: cells.roi().dim(),
                expected: coupling.dim(),
            });
        }
        let d_hat = cells.diameter();
        if d_hat > discretization.d_max * (1.0 + 1e-12) {
            return Err(AbstractionError::CellsTooLarge {
                d_hat,
                d_max: discretization.d_max,
            });
        }
        Ok(Abstraction {
            coupling,
            cells,
            discretization,
        })
    }

    /// The coupled dynamics.
    pub fn coupling(&self) -> &C {
        &self.coupling
    }

    /// The cells `Ŝ`.
    pub fn cells(&self) -> &Cells {
        &self.cells
    }

    /// `(d_max, δt)` and the constants.
    pub fn discretization(&self) -> &Discretization {
        &self.discretization
    }

    /// The cell of a position, for the initial states `S_i^init` of Def. 6.2.
    ///
    /// # Errors
    /// A position outside the region of interest.
    pub fn cell_of(&self, x: &[f64]) -> Result<CellId, AbstractionError> {
        self.cells
            .locate(x)
            .ok_or_else(|| AbstractionError::OutsideCells(x.to_vec()))
    }

    /// The reference points of the neighbours' cells, flattened.
    fn frozen(&self, agent: usize, neighbours: &[CellId]) -> Vec<f64> {
        let degree = self.coupling.graph().neighbours(agent).len();
        assert_eq!(
            neighbours.len(),
            degree,
            "agent {agent} has {degree} neighbours, {} cells given",
            neighbours.len()
        );
        neighbours
            .iter()
            .flat_map(|&l| self.cells.cell(l).bounds.centre())
            .collect()
    }

    /// `χ(δt)` for `agent` in `own` with neighbours in `neighbours` (in the
    /// order of [`crate::Graph::neighbours`]).
    ///
    /// # Panics
    /// A wrong number of neighbour cells, or a cell id out of range.
    pub fn reference_endpoint(&self, agent: usize, own: CellId, neighbours: &[CellId]) -> Vec<f64> {
        let frozen = self.frozen(agent, neighbours);
        let centre = self.cells.cell(own).bounds.centre();
        reference_endpoint(
            &self.coupling,
            agent,
            &centre,
            &frozen,
            self.discretization.dt,
        )
    }

    /// `Post_i(l_i, pr_i(l))`: the cells reachable by a well-posed transition
    /// of duration `δt` (Def. 6.2), ascending.
    ///
    /// Cost: one reference endpoint and a grid lookup of the cells within
    /// `λ v_max δt` of it.
    ///
    /// # Panics
    /// A wrong number of neighbour cells, or a cell id out of range.
    pub fn successors(&self, agent: usize, own: CellId, neighbours: &[CellId]) -> Vec<CellId> {
        let end = self.reference_endpoint(agent, own, neighbours);
        self.cells.within(&end, self.discretization.radius())
    }

    /// The endpoint the law aims at in `target`: from the point of `target`
    /// nearest to `χ(δt)`, the farthest point towards the cell's centre (at
    /// most half-way) that stays in the reachable ball, so that it lies in
    /// the cell's interior.
    fn aim(&self, end: &[f64], target: CellId) -> Vec<f64> {
        let bounds = &self.cells.cell(target).bounds;
        let (q, m) = (bounds.nearest(end), bounds.centre());
        let r = self.discretization.radius();
        let a: Vec<f64> = q.iter().zip(end).map(|(q, c)| q - c).collect();
        let b: Vec<f64> = m.iter().zip(&q).map(|(m, q)| m - q).collect();
        let (aa, ab, bb) = (dot(&a, &a), dot(&a, &b), dot(&b, &b));
        let theta = if bb > 0.0 {
            ((-ab + (ab * ab - bb * (aa - r * r)).max(0.0).sqrt()) / bb).clamp(0.0, 0.5)
        } else {
            0.0
        };
        q.iter().zip(&b).map(|(q, b)| q + theta * b).collect()
    }

    /// The feedback law of the transition `own → target` of `agent` with
    /// neighbours in `neighbours`, started from `x0 ∈ own`.
    ///
    /// # Errors
    /// `x0` not in `own` (up to [`ROUNDING`]` · d_max`, so that a run can
    /// chain transitions from numerically integrated endpoints), or `target`
    /// not a successor.
    ///
    /// # Panics
    /// A wrong number of neighbour cells, or a cell id out of range.
    pub fn transition(
        &self,
        agent: usize,
        own: CellId,
        neighbours: &[CellId],
        target: CellId,
        x0: &[f64],
    ) -> Result<TransitionLaw<'_, C>, AbstractionError> {
        let bounds = &self.cells.cell(own).bounds;
        if bounds.distance(x0) > ROUNDING * self.discretization.d_max {
            return Err(AbstractionError::NotInCell {
                point: x0.to_vec(),
                cell: own.0,
            });
        }
        let frozen = self.frozen(agent, neighbours);
        let centre = bounds.centre();
        let end = reference_endpoint(
            &self.coupling,
            agent,
            &centre,
            &frozen,
            self.discretization.dt,
        );
        let distance = self.cells.cell(target).bounds.distance(&end);
        let radius = self.discretization.radius();
        if distance >= radius {
            return Err(AbstractionError::NotASuccessor {
                agent,
                own: own.0,
                target: target.0,
                distance,
                radius,
            });
        }
        let p = self.aim(&end, target);
        TransitionLaw::new(
            &self.coupling,
            &self.discretization,
            agent,
            &centre,
            &frozen,
            x0,
            &p,
        )
    }

    /// The WTS `T_i` of `agent` (Def. 6.2).
    ///
    /// # Panics
    /// When `agent` is out of range.
    pub fn agent(&self, agent: usize) -> AgentWts<'_, C> {
        assert!(agent < self.coupling.graph().agents(), "no agent {agent}");
        AgentWts {
            abstraction: self,
            agent,
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The WTS `T_i = (S_i, S_i^init, Act_i, →_i, t_i, Σ_i, L_i)` of one agent
/// (Def. 6.2): states are the cells, actions the tuples `(l_i, l_j...)`,
/// every transition lasts `δt`, labels are the agent's services.
#[derive(Clone, Copy, Debug)]
pub struct AgentWts<'a, C: Coupling> {
    abstraction: &'a Abstraction<C>,
    agent: usize,
}

impl<C: Coupling> AgentWts<'_, C> {
    /// The agent `i`.
    pub fn agent(&self) -> usize {
        self.agent
    }

    /// `N_i`, whose cells form the action with the agent's own.
    pub fn neighbours(&self) -> &[usize] {
        self.abstraction.coupling.graph().neighbours(self.agent)
    }

    /// `S_i = Î`, the number of states.
    pub fn num_states(&self) -> usize {
        self.abstraction.cells.len()
    }

    /// `L_i(l)`.
    pub fn label(&self, cell: CellId) -> &BTreeSet<String> {
        self.abstraction.cells.services(self.agent, cell)
    }

    /// `t_i`: every transition lasts `δt`.
    pub fn duration(&self) -> f64 {
        self.abstraction.discretization.dt
    }

    /// The successors of `own` under the action `(own, neighbours)`.
    ///
    /// # Panics
    /// A wrong number of neighbour cells, or a cell id out of range.
    pub fn successors(&self, own: CellId, neighbours: &[CellId]) -> Vec<CellId> {
        self.abstraction.successors(self.agent, own, neighbours)
    }

    /// The part of `T_i` spanned by the given actions `(l_i, (l_j...))` as a
    /// [`mitl::Wts`]: states `c<k>` for every cell, labelled by `L_i`,
    /// initial states `initial`, one transition `c<l_i> —(l_i,l_j,...)→ c<l'>`
    /// of weight `δt` per successor `l'` of each action.
    ///
    /// # Errors
    /// `δt` without an exact decimal form, or no initial state ([`mitl::WtsError`]).
    ///
    /// # Panics
    /// A wrong number of neighbour cells, or a cell id out of range.
    pub fn to_wts(
        &self,
        initial: &[CellId],
        actions: &[(CellId, Vec<CellId>)],
    ) -> Result<Wts, AbstractionError> {
        let dt = self.duration();
        let weight: Time = format!("{dt}")
            .parse()
            .map_err(|_| AbstractionError::Weight(dt))?;
        let name = |l: CellId| format!("c{}", l.0);
        let states = (0..self.num_states())
            .map(|k| (name(CellId(k)), self.label(CellId(k)).clone()))
            .collect();
        let mut transitions = Vec::new();
        for (own, neighbours) in actions {
            let action: Vec<String> = std::iter::once(own)
                .chain(neighbours)
                .map(|l| l.0.to_string())
                .collect();
            let action = format!("({})", action.join(","));
            for next in self.successors(*own, neighbours) {
                transitions.push((name(*own), Some(action.clone()), name(next), weight));
            }
        }
        let initial: Vec<String> = initial.iter().map(|&l| name(l)).collect();
        Ok(Wts::new(states, &initial, transitions)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{
        Boundedness, Consensus, Constants, Cuboid, Decomposition, Graph, TimeStep, MAX_GRID_CELLS,
    };

    fn two_agents(cell_diameter: f64) -> Result<Abstraction<Consensus>, AbstractionError> {
        let graph = Graph::path(2).expect("path");
        let bounds = Boundedness::with_margin(&graph, 1.0, 0.1)?;
        let constants = Constants::consensus(&graph, &bounds);
        let d_max = crate::largest_diameter(&constants, 0.5, 1.0)? / 2.0;
        let disc = Discretization::choose(constants, 0.5, 1.0, d_max, TimeStep::Largest)?;
        let side = 20.0 * d_max;
        let roi = Cuboid::new(vec![0.0, 0.0], vec![side, side]).expect("box");
        let s = Decomposition::new(2, 2, Vec::new())?;
        let cells = Cells::compliant(roi, cell_diameter * d_max, &s, MAX_GRID_CELLS)?;
        Abstraction::new(Consensus::new(graph, 2), cells, disc)
    }

    #[test]
    fn cells_larger_than_d_max_are_rejected() {
        assert!(matches!(
            two_agents(1.5),
            Err(AbstractionError::CellsTooLarge { .. })
        ));
        assert!(two_agents(0.5).is_ok());
    }

    #[test]
    fn transitions_check_their_arguments() {
        let abs = two_agents(1.0).expect("abstraction");
        let centre = abs.cells().roi().centre();
        let own = abs.cell_of(&centre).expect("inside");
        assert!(matches!(
            abs.cell_of(&[-1.0, 0.0]),
            Err(AbstractionError::OutsideCells(_))
        ));
        let succ = abs.successors(0, own, &[own]);
        // Both agents in one cell: no drift, a ball of radius λ v δt around the centre.
        assert!(succ.contains(&own));
        let far = abs.cell_of(&[0.0, 0.0]).expect("corner cell");
        assert!(!succ.contains(&far));
        let e = abs
            .transition(0, own, &[own], far, &centre)
            .expect_err("not a successor");
        assert!(matches!(e, AbstractionError::NotASuccessor { .. }));
        let e = abs
            .transition(0, own, &[own], own, &[0.0, 0.0])
            .expect_err("not in the cell");
        assert!(matches!(e, AbstractionError::NotInCell { .. }));
        // From the cell's centre, with the neighbour there too, the self-loop
        // aims at the centre itself: the law applies no input.
        let frozen = abs.cells().cell(own).bounds.centre();
        let law = abs
            .transition(0, own, &[own], own, &frozen)
            .expect("a self-loop");
        let mut u = [0.0; 2];
        law.input(0.0, &frozen, &frozen, &mut u);
        assert!(u.iter().all(|v| v.abs() < 1e-12), "{u:?}");
        let beyond: Vec<f64> = frozen
            .iter()
            .map(|c| c + abs.discretization().radius())
            .collect();
        let e = TransitionLaw::new(
            abs.coupling(),
            abs.discretization(),
            0,
            &frozen,
            &frozen,
            &frozen,
            &beyond,
        )
        .expect_err("outside the ball");
        assert!(matches!(e, AbstractionError::OutsideBall { .. }));
    }
}
