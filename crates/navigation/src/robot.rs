//! Robots (7.1) and the team (Section 7.2): a [`RobotClass`] holds what
//! robots with one transition table share (dynamics, bounds, radius, the
//! DFHOCP (7.8) weights and horizon); a [`Robot`] holds what is its own
//! (initial state, sensing radius `𝔡_i`, labels `L_i` (7.4), task `φ_i`).
//! [`Team::new`] checks (7.2), Assumption 7.2 (7.7), that each robot starts
//! with its whole ball inside a RoI that is not unsafe, and that no two
//! robots overlap at `t = 0`.

use std::collections::BTreeSet;

use control::nmpc::{Bounds, Dfhocp, DfhocpData, Horizon, SolverSettings};
use dynamics::Model;
use mitl::Formula;
use nalgebra::{DMatrix, DVector};

use crate::error::NavError;
use crate::ids::{ClassId, RobotId, RoiId};
use crate::workspace::{distance, Workspace};

/// What robots sharing one transition table have in common.
#[derive(Clone, Debug)]
pub struct RobotClass<M> {
    /// Its name in reports.
    pub name: String,
    /// The nominal dynamics `f_i` of (7.1) (or a kinematic model `ẋ = R(θ) u`).
    pub model: M,
    /// The state components that form the position `x_i ∈ W` (as many as
    /// the workspace has dimensions).
    pub position: Vec<usize>,
    /// The radius `𝔯_i` of the ball covering the robot.
    pub radius: f64,
    /// The desired state `x_{i,d}` of a transition with its position
    /// components still to be set to the target RoI's centre (zeros for the
    /// velocities of (7.1b), the heading to hold, …).
    pub rest: Vec<f64>,
    /// Horizon `T = N h`, sampling period `h` and RK4 substeps.
    pub horizon: Horizon,
    /// Stage weight `Q_i` of (7.8a).
    pub q: DMatrix<f64>,
    /// Stage weight `R_i` of (7.8a).
    pub r: DMatrix<f64>,
    /// Terminal weight `P_i` of (7.8a).
    pub p: DMatrix<f64>,
    /// The input set `U_i` as a box (a norm ball enters as its inscribed box).
    pub input_bounds: Bounds,
    /// The velocity set `V_i` and any other state box, on all state
    /// components (infinite where unconstrained; the position components
    /// are further bounded by `W` shrunk by the radius).
    pub state_bounds: Option<Bounds>,
    /// The DFHOCP solver's settings.
    pub solver: SolverSettings,
}

impl<M: Model> RobotClass<M> {
    /// The DFHOCP (7.8) of a transition to `target`: `x_d` is [`Self::rest`]
    /// with the position at the RoI's centre; the state box is
    /// [`Self::state_bounds`] intersected, on the position, with `W` shrunk
    /// by the radius. No terminal set: see `docs/navigation.md`.
    ///
    /// # Errors
    /// [`NavError::Class`] when the data do not make a valid DFHOCP.
    pub fn ocp(&self, workspace: &Workspace, target: RoiId) -> Result<Dfhocp, NavError> {
        let n = self.model.state_dim();
        let mut x_d = self.rest.clone();
        for (&c, &y) in self.position.iter().zip(&workspace.roi(target).centre) {
            x_d[c] = y;
        }
        let mut bounds = self
            .state_bounds
            .clone()
            .unwrap_or_else(|| Bounds::new(vec![f64::NEG_INFINITY; n], vec![f64::INFINITY; n]));
        for (k, &c) in self.position.iter().enumerate() {
            bounds.lower[c] = bounds.lower[c].max(workspace.lower()[k] + self.radius);
            bounds.upper[c] = bounds.upper[c].min(workspace.upper()[k] - self.radius);
        }
        let data = DfhocpData {
            horizon: self.horizon,
            target: x_d,
            input_reference: vec![0.0; self.model.input_dim()],
            q: self.q.clone(),
            r: self.r.clone(),
            p: self.p.clone(),
            input_bounds: self.input_bounds.clone(),
            state_bounds: Some(bounds),
            terminal_level: None,
            position: self.position.clone(),
        };
        Dfhocp::new(n, self.model.input_dim(), data).map_err(|e| NavError::Class {
            class: self.name.clone(),
            what: e.to_string(),
        })
    }

    /// The position components of `state`.
    pub fn position_of(&self, state: &[f64]) -> Vec<f64> {
        self.position.iter().map(|&c| state[c]).collect()
    }
}

/// One robot `i ∈ V`.
#[derive(Clone, Debug)]
pub struct Robot {
    /// Its name in reports.
    pub name: String,
    /// Its class (dynamics, bounds, radius, weights).
    pub class: ClassId,
    /// Its initial state `x_i(0)` (and `v_i(0)`).
    pub initial: Vec<f64>,
    /// Its sensing radius `𝔡_i` (7.2)-(7.3).
    pub sensing: f64,
    /// `L_i(R_z)` for every RoI, indexed by [`RoiId`] (7.4).
    pub labels: Vec<BTreeSet<String>>,
    /// Its task `φ_i`.
    pub formula: Formula,
}

/// The team: workspace, classes, robots in priority order.
#[derive(Clone, Debug)]
pub struct Team<M> {
    workspace: Workspace,
    classes: Vec<RobotClass<M>>,
    robots: Vec<Robot>,
    starts: Vec<RoiId>,
}

impl<M: Model> Team<M> {
    /// Validates the team (see the module documentation).
    ///
    /// # Errors
    /// [`NavError::Class`], [`NavError::Robot`] or [`NavError::Assumption`]
    /// naming the class, robot, RoI or condition at fault.
    pub fn new(
        workspace: Workspace,
        classes: Vec<RobotClass<M>>,
        robots: Vec<Robot>,
    ) -> Result<Team<M>, NavError> {
        if robots.is_empty() {
            return Err(NavError::Assumption {
                what: "the team has no robot".into(),
            });
        }
        for class in &classes {
            check_class(class, &workspace)?;
        }
        let mut starts = Vec::with_capacity(robots.len());
        for robot in &robots {
            starts.push(check_robot(robot, &classes, &workspace)?);
        }
        let team = Team {
            workspace,
            classes,
            robots,
            starts,
        };
        team.check_assumption_7_2()?;
        team.check_sensing()?;
        team.check_separation()?;
        Ok(team)
    }

    /// Assumption 7.2 (7.7): `max_i 𝔯_i < min_z p_z`.
    fn check_assumption_7_2(&self) -> Result<(), NavError> {
        let Some((class, r)) = self
            .classes
            .iter()
            .map(|c| (c, c.radius))
            .max_by(|a, b| a.1.total_cmp(&b.1))
        else {
            return Ok(());
        };
        match self
            .workspace
            .rois()
            .iter()
            .find(|roi| roi.radius <= r)
        {
            Some(roi) => Err(NavError::Assumption {
                what: format!(
                    "Assumption 7.2 (7.7): the largest robot radius {r} (class {}) must be smaller than every RoI radius, but RoI {} has radius {}",
                    class.name, roi.name, roi.radius
                ),
            }),
            None => Ok(()),
        }
    }

    /// (7.2): `𝔡_i > max_{j ≠ k} (𝔯_j + 𝔯_k)`.
    fn check_sensing(&self) -> Result<(), NavError> {
        let mut radii: Vec<f64> = self.robots.iter().map(|r| self.radius(r)).collect();
        radii.sort_by(|a, b| b.total_cmp(a));
        let pair = match radii.as_slice() {
            [a, b, ..] => a + b,
            _ => return Ok(()),
        };
        match self.robots.iter().find(|r| r.sensing <= pair) {
            Some(r) => Err(NavError::Robot {
                robot: r.name.clone(),
                what: format!(
                    "(7.2): its sensing radius {} must exceed the largest sum of two robot radii, {pair}",
                    r.sensing
                ),
            }),
            None => Ok(()),
        }
    }

    /// No two robots overlap at `t = 0`.
    fn check_separation(&self) -> Result<(), NavError> {
        for (i, a) in self.robots.iter().enumerate() {
            for b in &self.robots[i + 1..] {
                let gap = distance(&self.start_position(a), &self.start_position(b))
                    - self.radius(a)
                    - self.radius(b);
                if gap <= 0.0 {
                    return Err(NavError::Robot {
                        robot: a.name.clone(),
                        what: format!("overlaps robot {} at t = 0 (gap {gap:.3})", b.name),
                    });
                }
            }
        }
        Ok(())
    }

    fn start_position(&self, robot: &Robot) -> Vec<f64> {
        self.classes[robot.class.0].position_of(&robot.initial)
    }

    fn radius(&self, robot: &Robot) -> f64 {
        self.classes[robot.class.0].radius
    }

    /// The workspace.
    pub fn workspace(&self) -> &Workspace {
        &self.workspace
    }

    /// The classes, indexed by [`ClassId`].
    pub fn classes(&self) -> &[RobotClass<M>] {
        &self.classes
    }

    /// The robots in priority order, indexed by [`RobotId`].
    pub fn robots(&self) -> &[Robot] {
        &self.robots
    }

    /// Every robot id, in priority order.
    pub fn robot_ids(&self) -> impl Iterator<Item = RobotId> {
        (0..self.robots.len()).map(RobotId)
    }

    /// The robot `id`.
    pub fn robot(&self, id: RobotId) -> &Robot {
        &self.robots[id.0]
    }

    /// The class of robot `id`.
    pub fn class_of(&self, id: RobotId) -> &RobotClass<M> {
        &self.classes[self.robots[id.0].class.0]
    }

    /// The RoI robot `id` starts in (its whole ball inside, Def. 7.1 item 2).
    pub fn start(&self, id: RobotId) -> RoiId {
        self.starts[id.0]
    }
}

fn check_class<M: Model>(class: &RobotClass<M>, ws: &Workspace) -> Result<(), NavError> {
    let bad = |what: String| {
        Err(NavError::Class {
            class: class.name.clone(),
            what,
        })
    };
    let n = class.model.state_dim();
    if class.position.len() != ws.dim() {
        return bad(format!(
            "its position has {} components, the workspace {} dimensions",
            class.position.len(),
            ws.dim()
        ));
    }
    if let Some(&c) = class.position.iter().find(|&&c| c >= n) {
        return bad(format!(
            "position component {} is beyond its {n} states",
            c + 1
        ));
    }
    if !(class.radius.is_finite() && class.radius > 0.0) {
        return bad(format!("radius {} is not positive", class.radius));
    }
    if class.rest.len() != n || class.rest.iter().any(|v| !v.is_finite()) {
        return bad(format!(
            "the desired state needs {n} finite values, got {:?}",
            class.rest
        ));
    }
    class.ocp(ws, RoiId(0))?;
    finite_at_input_bounds(class).or_else(bad)
}

/// Checks the DFHOCP (7.8) stays in `f64` at the corners `lower` and
/// `upper` of the input box: the model's step over one sampling period from
/// the desired state, and the stage cost `‖x‖²_Q + ‖u‖²_R` (7.8a) there,
/// are finite. A bound like `1e300` is finite, but its square is not, and
/// the solver would fail on it at the first period.
fn finite_at_input_bounds<M: Model>(class: &RobotClass<M>) -> Result<(), String> {
    let substeps = class.horizon.substeps.max(1);
    let h = class.horizon.step / substeps as f64;
    for u in [&class.input_bounds.lower, &class.input_bounds.upper] {
        let mut x = class.rest.clone();
        for _ in 0..substeps {
            dynamics::rk4_step(&class.model, 0.0, h, &mut x, u);
        }
        let xv = DVector::from_column_slice(&x);
        let uv = DVector::from_column_slice(u);
        let cost = (xv.transpose() * &class.q * &xv)[0] + (uv.transpose() * &class.r * &uv)[0];
        if !(cost.is_finite() && x.iter().all(|v| v.is_finite())) {
            return Err(format!(
                "at the input bound u = {u:?} the model's step from the desired state or \
                 the stage cost (7.8a) is not finite in f64: the input bounds are too large"
            ));
        }
    }
    Ok(())
}

fn check_robot<M: Model>(
    robot: &Robot,
    classes: &[RobotClass<M>],
    ws: &Workspace,
) -> Result<RoiId, NavError> {
    let bad = |what: String| {
        Err(NavError::Robot {
            robot: robot.name.clone(),
            what,
        })
    };
    let Some(class) = classes.get(robot.class.0) else {
        return bad(format!("class index {} does not exist", robot.class.0));
    };
    let n = class.model.state_dim();
    if robot.initial.len() != n || robot.initial.iter().any(|v| !v.is_finite()) {
        return bad(format!(
            "the initial state needs {n} finite values, got {:?}",
            robot.initial
        ));
    }
    if !(robot.sensing.is_finite() && robot.sensing > 0.0) {
        return bad(format!("sensing radius {} is not positive", robot.sensing));
    }
    if robot.labels.len() != ws.rois().len() {
        return bad(format!(
            "labels for {} RoI, the workspace has {}",
            robot.labels.len(),
            ws.rois().len()
        ));
    }
    let x = class.position_of(&robot.initial);
    match ws.region_of(&x, class.radius) {
        None => bad(format!(
            "starts at {x:?}, where its ball (radius {}) is not inside any RoI (Def. 7.1 needs it inside one)",
            class.radius
        )),
        Some(z) if ws.roi(z).unsafe_region => {
            bad(format!("starts in the unsafe RoI {}", ws.roi(z).name))
        }
        Some(z) => Ok(z),
    }
}
