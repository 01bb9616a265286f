//! The scale study's smallest scenario, `scenarios/navigation-random-10.toml`
//! (10 random RoI, 10 robots; docs/benchmarks.md, "Navigation (Chapter 7)"):
//! it runs end to end, reports its outcome clearly, and the same seed gives
//! the same workspace, tables and plans.

mod common;

use common::{json, marmot, stderr};
use serde_json::Value;

/// Runs the scenario as JSON; exit 0 (every check passed) or 1 (the run
/// finished and some check failed, each failure listed), never a panic.
fn run() -> Value {
    let o = marmot(&[
        "run",
        "scenarios/navigation-random-10.toml",
        "--format",
        "json",
    ]);
    let err = stderr(&o);
    assert!(!err.contains("panicked"), "{err}");
    let code = o.status.code();
    assert!(matches!(code, Some(0 | 1)), "exit {code:?}: {err}");
    let summary = json(&o);
    let passed = summary["verification"]["passed"].as_bool().expect("passed");
    assert_eq!(passed, code == Some(0), "{summary}");
    assert_eq!(summary["status"], if passed { "passed" } else { "failed" });
    if !passed {
        let failures = summary["verification"]["failures"]
            .as_array()
            .expect("failures");
        assert!(!failures.is_empty(), "a failed run names its failures");
    }
    summary
}

/// The plans without their wall-clock times.
fn plans(summary: &Value) -> Value {
    let mut plans = summary["plans"].clone();
    for p in plans.as_array_mut().expect("plans") {
        p.as_object_mut().expect("plan").remove("time_ms");
    }
    plans
}

#[test]
fn the_10_robot_random_workspace_runs_end_to_end_deterministically() {
    let first = run();
    let plans_1 = plans(&first);
    assert_eq!(plans_1.as_array().map(Vec::len), Some(10));
    assert_eq!(
        first["workspace"]["rois"].as_array().map(Vec::len),
        Some(10)
    );
    for p in plans_1.as_array().expect("plans") {
        assert!(
            p["final"]["visits"].is_array(),
            "every robot is planned: {p}"
        );
    }
    let second = run();
    assert_eq!(first["workspace"], second["workspace"]);
    assert_eq!(first["transition_tables"], second["transition_tables"]);
    assert_eq!(plans_1, plans(&second));
    assert_eq!(first["verification"], second["verification"]);
}
