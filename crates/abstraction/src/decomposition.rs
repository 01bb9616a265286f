//! The user's labelled cell decomposition `S = {S_ℓ}` of Assumption 6.2:
//! boxes, each offering a set of services to each agent (the labels
//! `L_i(S_ℓ) ⊆ Σ_i` of (6.4)). Regions have disjoint interiors (Def. 6.1);
//! the parts of the region of interest that no region covers offer no
//! services (see [`crate::Cells`]).

use std::collections::{BTreeMap, BTreeSet};

use crate::cuboid::Cuboid;
use crate::error::AbstractionError;

/// A labelled region `S_ℓ`.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// Its name, for messages and reports.
    pub name: String,
    /// The box.
    pub bounds: Cuboid,
    /// `L_i(S_ℓ)` for each agent `i` that has services here.
    pub services: BTreeMap<usize, BTreeSet<String>>,
}

impl Region {
    /// The region `[lo, hi]` named `name` with per-agent services.
    ///
    /// # Errors
    /// Corners of different dimensions, or `lo < hi` failing on some axis.
    pub fn new(
        name: impl Into<String>,
        lo: Vec<f64>,
        hi: Vec<f64>,
        services: BTreeMap<usize, BTreeSet<String>>,
    ) -> Result<Region, AbstractionError> {
        let name = name.into();
        if lo.len() != hi.len() {
            return Err(AbstractionError::DimensionMismatch {
                name,
                got: hi.len(),
                expected: lo.len(),
            });
        }
        let axis = Cuboid::first_flat_axis(&lo, &hi).unwrap_or(0);
        match Cuboid::new(lo.clone(), hi.clone()) {
            Some(bounds) => Ok(Region {
                name,
                bounds,
                services,
            }),
            None => Err(AbstractionError::EmptyBox {
                name,
                axis,
                lo: lo.get(axis).copied().unwrap_or(f64::NAN),
                hi: hi.get(axis).copied().unwrap_or(f64::NAN),
            }),
        }
    }
}

/// A validated decomposition `S` for `agents` agents in `R^dim`.
#[derive(Clone, Debug, PartialEq)]
pub struct Decomposition {
    dim: usize,
    regions: Vec<Region>,
}

impl Decomposition {
    /// Validates the regions: one dimension, disjoint interiors (Def. 6.1),
    /// services only for existing agents, no service offered to two agents
    /// (`Σ_i ∩ Σ_j = ∅`, Section 6.4).
    ///
    /// # Errors
    /// The first violation found, naming the regions, agents or service.
    pub fn new(
        agents: usize,
        dim: usize,
        regions: Vec<Region>,
    ) -> Result<Decomposition, AbstractionError> {
        let mut owner: BTreeMap<&str, usize> = BTreeMap::new();
        for (k, r) in regions.iter().enumerate() {
            if r.bounds.dim() != dim {
                return Err(AbstractionError::DimensionMismatch {
                    name: r.name.clone(),
                    got: r.bounds.dim(),
                    expected: dim,
                });
            }
            if let Some(other) = regions[..k]
                .iter()
                .find(|o| o.bounds.intersection(&r.bounds).is_some())
            {
                return Err(AbstractionError::Overlap {
                    a: other.name.clone(),
                    b: r.name.clone(),
                });
            }
            for (&agent, services) in &r.services {
                if agent >= agents {
                    return Err(AbstractionError::UnknownAgent {
                        region: r.name.clone(),
                        agent,
                        agents,
                    });
                }
                for s in services {
                    match owner.insert(s, agent) {
                        Some(a) if a != agent => {
                            return Err(AbstractionError::SharedService {
                                service: s.clone(),
                                a,
                                b: agent,
                            })
                        }
                        _ => {}
                    }
                }
            }
        }
        Ok(Decomposition { dim, regions })
    }

    /// The dimension of the workspace.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The regions, in the order given.
    pub fn regions(&self) -> &[Region] {
        &self.regions
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn serve(agent: usize, s: &str) -> BTreeMap<usize, BTreeSet<String>> {
        BTreeMap::from([(agent, BTreeSet::from([s.to_string()]))])
    }

    #[test]
    fn validation_names_the_culprits() {
        let a = Region::new("a", vec![0.0, 0.0], vec![1.0, 1.0], serve(0, "p")).expect("a");
        let b = Region::new("b", vec![0.5, 0.5], vec![2.0, 2.0], serve(1, "q")).expect("b");
        let c = Region::new("c", vec![1.0, 0.0], vec![2.0, 1.0], serve(1, "p")).expect("c");
        let e = Decomposition::new(2, 2, vec![a.clone(), b]).expect_err("overlap");
        assert_eq!(
            e,
            AbstractionError::Overlap {
                a: "a".into(),
                b: "b".into()
            }
        );
        let e = Decomposition::new(2, 2, vec![a.clone(), c.clone()]).expect_err("shared");
        assert!(matches!(
            e,
            AbstractionError::SharedService { a: 0, b: 1, .. }
        ));
        let e = Decomposition::new(1, 2, vec![c]).expect_err("agent");
        assert!(matches!(e, AbstractionError::UnknownAgent { agent: 1, .. }));
        let e =
            Region::new("flat", vec![0.0, 1.0], vec![1.0, 1.0], BTreeMap::new()).expect_err("flat");
        assert!(matches!(e, AbstractionError::EmptyBox { axis: 1, .. }));
        assert!(Decomposition::new(2, 2, vec![a]).is_ok());
    }
}
