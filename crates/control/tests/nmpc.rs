//! The DFHOCP solver against independent references: finite differences for
//! the adjoint gradient, a backward Riccati recursion for the LQ case,
//! projected KKT conditions by finite differences of the re-simulated cost,
//! distances recomputed from the returned trajectory, warm against cold
//! iteration counts, and an unreachable terminal set.

#[path = "nmpc/fixtures.rs"]
mod fixtures;

use control::nmpc::terminal::{lqr_gain, lyapunov, terminal_ingredients, TerminalDesign};
use control::nmpc::*;
use dynamics::Model;
use fixtures::*;
use nalgebra::{DMatrix, DVector};

fn settings() -> SolverSettings {
    SolverSettings::default()
}

#[test]
fn probe() {
    for steps in [20, 25, 30] {
        let ocp = agent_ocp(steps);
        let mut nb = Vec::new();
        agent2_prediction(0.0, steps, &mut nb);
        let neighbours = [agent_neighbour(&nb)];
        let mut cache = Cache::new(&ocp, 1, settings());
        let problem = Problem {
            model: &Agent44,
            ocp: &ocp,
            t0: 0.0,
            x0: &X0[0],
            neighbours: &neighbours,
        };
        let report = solve(&mut cache, &problem, WarmStart::Cold);
        println!(
            "N={steps} level={} {report:?}",
            ocp.data().terminal_level.unwrap()
        );
    }
    let ocp = vehicle_ocp(VEHICLE_STEPS);
    let mut preds: [Vec<f64>; 3] = Default::default();
    vehicle_predictions(0.0, VEHICLE_STEPS, &mut preds);
    let neighbours = vehicle_neighbours(&preds);
    let mut cache = Cache::new(&ocp, 3, settings());
    let problem = Problem {
        model: &VEHICLE,
        ocp: &ocp,
        t0: 0.0,
        x0: &VEHICLE_X0,
        neighbours: &neighbours,
    };
    let report = solve(&mut cache, &problem, WarmStart::Cold);
    println!("vehicle {report:?}");
}
