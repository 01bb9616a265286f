//! `marmot check --log`: a real run's CSV trace and its `run.mcap` read as
//! timed words through predicates, checked against the robot's task, give
//! the verdict the run itself reports; bad logs are refused with
//! `file:line:column`.

mod common;

use common::{bad, marmot, run_into, scratch, stderr, stdout, write};

/// `B(x, 0.4)` inside the RoI of `centre` and radius 0.6 (Def. 7.1: the
/// robot is in a RoI when its whole ball is), over the columns `[x, y]` of
/// robot1's position.
fn inside(name: &str, centre: [f64; 2], radius: f64, [x, y]: [&str; 2]) -> String {
    format!(
        "{name}=sqrt(({x} - ({}))^2 + ({y} - ({}))^2) + 0.4 < {radius}",
        centre[0], centre[1]
    )
}

/// robot1's position in `trajectories.csv` and the `/trajectories` topic.
const TRACE: [&str; 2] = ["robot1_x1", "robot1_x2"];
/// robot1's position in its `foxglove.PoseInFrame` topic (protobuf).
const POSE: [&str; 2] = ["pose_position_x", "pose_position_y"];

#[test]
fn a_runs_own_trace_gives_the_verdict_the_run_reports() {
    let (summary, out) = run_into("check-logs-ch7", "scenarios/thesis/ch7-nexus.toml");
    let task = &summary["executed_runs"][0];
    assert_eq!(task["robot"], "robot1", "{task}");
    let formula = "G[0,120] !obs && F[10,25] mission13 && F[30,45] mission11";
    let props = |columns| {
        [
            inside("mission11", [1.75, 0.4], 0.6, columns),
            inside("mission13", [-1.55, -0.45], 0.6, columns),
            inside("obs", [0.95, 1.45], 0.5, columns),
        ]
    };
    let csv = out.join("trajectories.csv").display().to_string();
    let mcap = out.join("run.mcap").display().to_string();
    let logs = [
        (vec!["--log", &csv], props(TRACE)),
        (
            vec!["--log", &mcap, "--topic", "/trajectories"],
            props(TRACE),
        ),
        (vec!["--log", &mcap, "--topic", "/robot1/pose"], props(POSE)),
    ];
    for (log, props) in &logs {
        let mut args = vec!["check", "-f", formula, "--format", "json"];
        args.extend(log.iter().copied());
        for p in props {
            args.extend(["--prop", p.as_str()]);
        }
        let o = marmot(&args);
        let verdict: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
        common::schema::assert_matches_schema(&verdict);
        assert_eq!(verdict["inputs"][0]["role"], "log", "{verdict}");
        assert_eq!(
            verdict["verdict"],
            task["verdict"],
            "{log:?}: {}",
            stderr(&o)
        );
        assert_eq!(o.status.code(), Some(0), "{log:?}");
        // Robot1 needs 18 s to reach R3: not there within 5 s.
        let mut early = vec!["check", "-f", "F[0,5] mission13", "--prop", &props[1]];
        early.extend(log.iter().copied());
        let o = marmot(&early);
        assert_eq!(o.status.code(), Some(1), "{log:?}: {}", stdout(&o));
        assert!(stdout(&o).starts_with("violated"), "{}", stdout(&o));
    }
}

#[test]
fn bad_logs_and_propositions_are_located() {
    let dir = scratch("check-logs-bad");
    let check = |text: &str, prop: &str| {
        let path = write(&dir, "log.csv", text);
        let e = bad(&["check", "-f", "F p", "--log", &path, "--prop", prop]);
        e.replace(&path, "log.csv")
    };
    let e = check("t,dist\n0,1\n1,x\n", "p=dist<1");
    assert!(
        e.contains("log.csv:3:3: `x` in column `dist` is not a number"),
        "{e}"
    );
    let e = check("t,dist\n0,1\n0,2\n", "p=dist<1");
    assert!(e.contains("log.csv:3:1: time 0 does not increase"), "{e}");
    let e = check("time,dist\n0,1\n", "p=dist<1");
    assert!(e.contains("log.csv:1:1: no time column `t`"), "{e}");
    let e = check("t,dist\n0,1\n", "p=dst<1");
    assert!(
        e.contains("--prop `p=dst<1`, column 3: unknown symbol `dst`"),
        "{e}"
    );
    let path = write(&dir, "log.csv", "t,dist\n0,1\n");
    let e = bad(&[
        "check", "-f", "F p", "--log", &path, "--prop", "p=dist<1", "--topic", "/x",
    ]);
    assert!(e.contains("--topic is for MCAP logs"), "{e}");
    let o = marmot(&["check", "-f", "F p", "--log", &path, "--prop", "p=dist<=1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}
