//! One process per robot over Zenoh, on loopback: `marmot deploy` of
//! Section 4.4 gives the in-process run of `marmot run` (every trace value
//! to 1e-9); an agent process killed mid-run leaves the others safe, its
//! silence seen and reported. Every process is started and stopped here,
//! every wait bounded.

mod common;

use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

use common::csv::Table;
use common::{marmot, root, scratch, stderr, write};
use serde_json::Value;

const THESIS: &str = "scenarios/thesis/ch4-tube-nmpc.toml";

/// A CSV trace's rows of numbers.
fn read_csv(path: &Path) -> Vec<Vec<f64>> {
    Table::read(path).rows
}

fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The in-process run's output directory (run once per test binary).
fn in_process(name: &str) -> PathBuf {
    let dir = scratch(name);
    let out = marmot(&["run", THESIS, "--out", dir.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    dir
}

#[test]
fn the_deployed_run_equals_the_in_process_run() {
    let _serial = one_at_a_time();
    let reference = in_process("deploy-reference");
    let dir = scratch("deploy-equal");
    // A deadline no fault-free period on a loaded machine reaches: a late
    // period would (rightly) break the equality.
    let started = Instant::now();
    let out = marmot(&[
        "deploy",
        THESIS,
        "--out",
        dir.to_str().expect("utf-8"),
        "--timeout-s",
        "300",
        "--deadline-ms",
        "20000",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(started.elapsed() < Duration::from_secs(300));
    for label in ["1", "2", "3"] {
        let name = format!("traces/agent-{label}.csv");
        let (a, b) = (read_csv(&reference.join(&name)), read_csv(&dir.join(&name)));
        assert_eq!(a.len(), 1001, "{name}");
        assert_eq!(a.len(), b.len(), "{name}");
        for (k, (ra, rb)) in a.iter().zip(&b).enumerate() {
            assert_eq!(ra.len(), rb.len());
            for (c, (x, y)) in ra.iter().zip(rb).enumerate() {
                assert!(
                    (x - y).abs() <= 1e-9,
                    "{name} row {k} column {c}: {x} vs {y}"
                );
            }
        }
    }
    let (a, b) = (
        read_json(&reference.join("summary.json")),
        read_json(&dir.join("summary.json")),
    );
    assert_eq!(a["passed"], Value::Bool(true));
    assert_eq!(b["passed"], Value::Bool(true));
    common::schema::assert_matches_schema(&b);
    for closed in ["/deployment", "/deployment/agents/0"] {
        let mut t = b.clone();
        t.pointer_mut(closed)
            .and_then(Value::as_object_mut)
            .unwrap_or_else(|| panic!("no object at {closed}"))
            .insert("no_such_key".into(), 0.into());
        let caught = std::panic::catch_unwind(|| common::schema::assert_matches_schema(&t));
        assert!(caught.is_err(), "{closed} must refuse an unknown key");
    }
    assert_eq!(a["solver"]["fallbacks"], b["solver"]["fallbacks"]);
    assert!(dir.join("figures/fig4.8-workspace.svg").is_file());
    let agents = b["deployment"]["agents"]
        .as_array()
        .expect("deployment agents");
    assert_eq!(agents.len(), 3);
    for a in agents {
        assert_eq!(a["late_periods"].as_array().map(Vec::len), Some(0), "{a}");
        assert_eq!(a["silenced"].as_array().map(Vec::len), Some(0), "{a}");
        // One prediction and one position per period.
        assert_eq!(a["messages_sent"], 200, "{a}");
    }
    check_stamps(&dir.join("agents"), &["1", "2", "3"], 100);
    let (a, b) = (shown_predictions(&reference), shown_predictions(&dir));
    assert_eq!(a.len(), b.len(), "frames shown");
    for (f, (fa, fb)) in a.iter().zip(&b).enumerate() {
        assert_eq!(fa.len(), 3, "frame {f}: a trajectory per robot");
        for (i, (pa, pb)) in fa.iter().zip(fb).enumerate() {
            // Horizon N = 10: N + 1 planar positions per prediction.
            assert_eq!(pa.len(), 22, "frame {f}, robot {i}");
            assert_eq!(pb.len(), pa.len(), "frame {f}, robot {i}");
            for (x, y) in pa.iter().zip(pb) {
                assert!((x - y).abs() <= 1e-9, "frame {f}, robot {i}: {x} vs {y}");
            }
        }
    }
}

/// The predicted trajectories of every frame of `DIR/index.html`'s
/// animation: per frame, per robot, its positions' coordinates.
fn shown_predictions(dir: &Path) -> Vec<Vec<Vec<f64>>> {
    let html = std::fs::read_to_string(dir.join("index.html")).expect("index.html");
    let json = html
        .split("<script type=\"application/json\" id=\"animation-data\">")
        .nth(1)
        .and_then(|rest| rest.split("</script>").next())
        .expect("the animation's data");
    let animation: Value = serde_json::from_str(json).expect("animation JSON");
    let numbers = |v: &Value| -> Vec<f64> {
        v.as_array()
            .into_iter()
            .flatten()
            .flat_map(|p| p.as_array().into_iter().flatten().filter_map(Value::as_f64))
            .collect()
    };
    animation["frames"]
        .as_array()
        .expect("frames")
        .iter()
        .map(|f| {
            f["predicted"]
                .as_array()
                .expect("predicted")
                .iter()
                .map(numbers)
                .collect()
        })
        .collect()
}

/// A stamp of an agent's trace file, nanoseconds.
fn ns(v: &Value, key: &str) -> u64 {
    v[key].as_u64().unwrap_or_else(|| panic!("`{key}` in {v}"))
}

/// The stamps of the agents' trace files in `dir` (`docs/runtime.md`):
/// every period in order, entered <= ready <= published, bytes put; every
/// prediction received after its sender published it, once, with bytes,
/// and fewer than its sender put for that period (the position is not
/// subscribed to).
fn check_stamps(dir: &Path, labels: &[&str], periods: usize) {
    let parts: Vec<Value> = labels
        .iter()
        .map(|l| read_json(&dir.join(format!("robot-{l}.json"))))
        .collect();
    let rounds: Vec<&Vec<Value>> = parts
        .iter()
        .map(|p| p["timing"]["rounds"].as_array().expect("timing.rounds"))
        .collect();
    for (label, rs) in labels.iter().zip(&rounds) {
        assert_eq!(rs.len(), periods, "robot {label}");
        for (k, r) in rs.iter().enumerate() {
            assert_eq!(r["period"], k, "robot {label}");
            let (e, y, p) = (
                ns(r, "entered_ns"),
                ns(r, "ready_ns"),
                ns(r, "published_ns"),
            );
            assert!(0 < e && e <= y && y <= p, "robot {label}: {r}");
            assert!(ns(r, "bytes") > 0, "robot {label}: {r}");
        }
    }
    for (label, part) in labels.iter().zip(&parts) {
        let receipts = part["timing"]["receipts"].as_array().expect("receipts");
        assert!(!receipts.is_empty(), "robot {label} received nothing");
        let mut seen = std::collections::BTreeSet::new();
        for r in receipts {
            let (j, k) = (ns(r, "from") as usize, ns(r, "period") as usize);
            assert!(seen.insert((j, k)), "robot {label}: twice {r}");
            let sent = &rounds[j][k];
            assert!(
                ns(r, "received_ns") >= ns(sent, "published_ns"),
                "robot {label}: {r} before {sent}"
            );
            assert!(
                0 < ns(r, "bytes") && ns(r, "bytes") < ns(sent, "bytes"),
                "{r}"
            );
        }
    }
}

/// The deployments of this file run one at a time: each starts three agent
/// processes paced in wall-clock time with deadlines, and several at once on
/// two cores miss those deadlines for want of CPU, which is not what they
/// test (each fault test injects its own).
static ONE_DEPLOYMENT: Mutex<()> = Mutex::new(());

fn one_at_a_time() -> MutexGuard<'static, ()> {
    ONE_DEPLOYMENT
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
}

/// An agent process, killed when dropped, and the file its standard error
/// goes to.
struct Agent(Child, PathBuf);

impl Agent {
    /// What the agent wrote on standard error so far.
    fn stderr(&self) -> String {
        std::fs::read_to_string(&self.1).unwrap_or_default()
    }
}

impl Drop for Agent {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn free_endpoint() -> String {
    let port = TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port");
    format!("tcp/127.0.0.1:{port}")
}

/// The three agents of Section 4.4 on free loopback ports, paced at 40 ms
/// a period, with a 500 ms deadline, their traces into `dir`, their
/// standard error piped.
fn start_agents(dir: &Path) -> Vec<Agent> {
    let endpoints: Vec<String> = (0..3).map(|_| free_endpoint()).collect();
    (0..3).map(|i| start_agent(dir, &endpoints, i)).collect()
}

/// Agent `i` of Section 4.4 as [`start_agents`] starts it, journaling into
/// `dir/robot-L.journal`, its standard error appended to `dir/robot-L.err`.
fn start_agent(dir: &Path, endpoints: &[String], i: usize) -> Agent {
    let label = (i + 1).to_string();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_marmot"));
    cmd.current_dir(root())
        .args([
            "agent",
            THESIS,
            "--robot",
            &label,
            "--listen",
            &endpoints[i],
        ])
        .args(["--pace-ms", "40", "--deadline-ms", "500"])
        .arg("--trace")
        .arg(dir.join(format!("robot-{label}.json")))
        .arg("--checkpoint")
        .arg(dir.join(format!("robot-{label}.journal")));
    for e in &endpoints[..i] {
        cmd.args(["--connect", e]);
    }
    let err = dir.join(format!("robot-{label}.err"));
    let log = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&err)
        .expect("the agent's stderr file");
    let child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(log)
        .spawn()
        .expect("agent starts");
    Agent(child, err)
}

/// Waits (bounded) until agent `agent` reports period `period` or later on
/// standard error; returns the period reported.
fn await_period(agent: &Agent, label: &str, period: usize) -> usize {
    let until = Instant::now() + Duration::from_secs(120);
    let prefix = format!("robot {label}: period ");
    loop {
        let reached = agent
            .stderr()
            .lines()
            .filter_map(|l| {
                l.strip_prefix(&prefix)
                    .and_then(|r| r.split('/').next())
                    .and_then(|k| k.parse::<usize>().ok())
            })
            .find(|&k| k >= period);
        if let Some(k) = reached {
            return k;
        }
        assert!(
            Instant::now() < until,
            "robot {label} did not reach period {period}: {}",
            agent.stderr()
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Waits (bounded) for the agents at `which` to exit successfully.
fn await_exit(agents: &mut [Agent], which: &[usize]) {
    let until = Instant::now() + Duration::from_secs(120);
    for &i in which {
        loop {
            if let Some(status) = agents[i].0.try_wait().expect("try_wait") {
                assert!(
                    status.success(),
                    "robot {} exited with {status}: {}",
                    i + 1,
                    agents[i].stderr()
                );
                break;
            }
            assert!(Instant::now() < until, "robot {} did not finish", i + 1);
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

/// The periods an agent's part lists under `faults.<key>`.
fn periods(part: &Value, key: &str) -> Vec<usize> {
    part["faults"][key]
        .as_array()
        .unwrap_or_else(|| panic!("no faults.{key}: {part}"))
        .iter()
        .filter_map(Value::as_u64)
        .map(|k| k as usize)
        .collect()
}

/// A row of numbers of a trace file's JSON array.
fn row(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("row")
        .iter()
        .filter_map(Value::as_f64)
        .collect()
}

/// Section 4.4 with robot 3 stalled (SIGSTOP) for 1.5 s after it reported
/// period 30, then resumed: robot 2, which reads it, misses the deadline,
/// falls back (counted), reads robot 3 as an obstacle until it catches up;
/// everybody finishes, and robots 2 and 3 never come closer than their
/// radii (1 + 1).
#[test]
fn a_stalled_agent_makes_its_neighbour_fall_back_safely() {
    let _serial = one_at_a_time();
    let dir = scratch("deploy-stall");
    let mut agents = start_agents(&dir);
    let stalled_at = await_period(&agents[2], "3", 30);
    let pid = agents[2].0.id().to_string();
    let signal = |s: &str| {
        let status = Command::new("kill")
            .args([s, &pid])
            .status()
            .expect("kill runs");
        assert!(status.success(), "kill {s} {pid}");
    };
    signal("-STOP");
    std::thread::sleep(Duration::from_millis(1500));
    signal("-CONT");
    await_exit(&mut agents, &[0, 1, 2]);
    let part = |label: &str| read_json(&dir.join(format!("robot-{label}.json")));
    let (two, three) = (part("2"), part("3"));
    let late = periods(&two, "late_periods");
    assert!(!late.is_empty(), "robot 2 met no deadline miss: {two:?}");
    assert!(
        late.iter().all(|&k| k > stalled_at && k <= stalled_at + 3),
        "{late:?}"
    );
    let solves = two["solves"].as_array().expect("solves");
    for &k in &late {
        assert_eq!(solves[k]["fallback"], Value::Bool(true), "period {k}");
        assert_eq!(solves[k]["late"], Value::Bool(true), "period {k}");
    }
    let silenced = two["faults"]["silenced"].as_array().expect("silenced");
    assert!(silenced.iter().any(|s| s[0] == "3"), "{silenced:?}");
    let (a, b) = (
        two["states"].as_array().expect("states"),
        three["states"].as_array().expect("states"),
    );
    assert_eq!((a.len(), b.len()), (1001, 1001));
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        let (x, y) = (row(x), row(y));
        let d = ((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2)).sqrt();
        assert!(d > 2.0, "robots 2 and 3 {d} apart at sample {k}");
    }
}

/// Section 4.4 with robot 2 (the one both others sense) killed after it
/// reported period 30: robots 1 and 3 finish the run, see robot 2 fall
/// silent, and keep clear of where it was; up to the kill their runs are
/// the in-process run.
#[test]
fn killing_an_agent_leaves_the_others_safe() {
    let _serial = one_at_a_time();
    let reference = in_process("deploy-kill-reference");
    let dir = scratch("deploy-kill");
    let mut agents = start_agents(&dir);
    let killed_after = await_period(&agents[1], "2", 30);
    agents[1].0.kill().expect("kill robot 2");
    await_exit(&mut agents, &[0, 2]);
    let robot2 = read_csv(&reference.join("traces/agent-2.csv"));
    for label in ["1", "3"] {
        let part = read_json(&dir.join(format!("robot-{label}.json")));
        let silenced = part["faults"]["silenced"].as_array().expect("silenced");
        assert_eq!(silenced.len(), 1, "robot {label}: {part:?}");
        assert_eq!(silenced[0][0], "2");
        let at = silenced[0][1].as_u64().expect("period") as usize;
        assert!(
            at > 0 && at <= killed_after + 2,
            "silenced at {at}, killed after {killed_after}"
        );
        let states = part["states"].as_array().expect("states");
        assert_eq!(states.len(), 1001, "robot {label} ran every period");
        // Up to the kill, the in-process run.
        let reference = read_csv(&reference.join(format!("traces/agent-{label}.csv")));
        for (k, s) in states.iter().enumerate().take(10 * (at - 1)) {
            let x: Vec<f64> = s
                .as_array()
                .expect("row")
                .iter()
                .filter_map(Value::as_f64)
                .collect();
            assert!(
                (x[0] - reference[k][1]).abs() <= 1e-9 && (x[1] - reference[k][2]).abs() <= 1e-9
            );
        }
        // No collision (body radii 1 + 1) with robot 2 where it was when it
        // fell silent (its nominal position then, columns xbar1, xbar2), at
        // any time after.
        let last = &robot2[10 * at];
        for s in states.iter().skip(10 * at) {
            let x: Vec<f64> = s
                .as_array()
                .expect("row")
                .iter()
                .filter_map(Value::as_f64)
                .collect();
            let d = ((x[0] - last[3]).powi(2) + (x[1] - last[4]).powi(2)).sqrt();
            assert!(d > 2.0, "robot {label} at {x:?} within {d} of robot 2");
        }
        let fallbacks = part["solves"]
            .as_array()
            .expect("solves")
            .iter()
            .filter(|s| s["fallback"] == Value::Bool(true))
            .count();
        let late = part["faults"]["late_periods"]
            .as_array()
            .map_or(0, Vec::len);
        assert!(fallbacks >= late, "every late period is a fallback");
    }
}

/// Section 4.4 with robot 3 killed after it reported period 30 and started
/// again 600 ms later with the same arguments: it resumes from its journal,
/// its plant frozen while it was down, at the period the team is at; robot
/// 2 sees it leave and come back (silenced, then read again); every robot
/// runs every period; robots 2 and 3 never come closer than their radii.
#[test]
fn a_killed_agent_restarted_with_the_same_arguments_rejoins() {
    let _serial = one_at_a_time();
    let dir = scratch("deploy-restart");
    let endpoints: Vec<String> = (0..3).map(|_| free_endpoint()).collect();
    let mut agents: Vec<Agent> = (0..3).map(|i| start_agent(&dir, &endpoints, i)).collect();
    let killed_after = await_period(&agents[2], "3", 30);
    agents[2].0.kill().expect("kill robot 3");
    let _ = agents[2].0.wait();
    std::thread::sleep(Duration::from_millis(600));
    agents[2] = start_agent(&dir, &endpoints, 2);
    await_exit(&mut agents, &[0, 1, 2]);
    let part = |label: &str| read_json(&dir.join(format!("robot-{label}.json")));
    let (two, three) = (part("2"), part("3"));
    let down = periods(&three, "down_periods");
    assert!(down.len() >= 5, "600 ms at 40 ms a period: {down:?}");
    assert!(down.windows(2).all(|w| w[1] == w[0] + 1), "{down:?}");
    let (first, last) = (down[0], *down.last().expect("down"));
    assert!(
        first > killed_after.saturating_sub(2) && first <= killed_after + 2,
        "{down:?}"
    );
    let states = three["states"].as_array().expect("states");
    assert_eq!(states.len(), 1001, "robot 3 accounts for every period");
    // Frozen while down.
    let held = row(&states[10 * first]);
    for s in &states[10 * first..=10 * (last + 1)] {
        assert_eq!(row(s), held);
    }
    // Solving again, on time, every period after the restart.
    let solves = three["solves"].as_array().expect("solves");
    let after = &solves[last + 1..];
    let solved = after
        .iter()
        .filter(|s| s["late"] == Value::Bool(false))
        .count();
    assert!(after.len() >= 10, "restarted too late: {down:?}");
    assert_eq!(
        solved,
        after.len(),
        "robot 3 solved {solved} of the {} periods after its restart",
        after.len()
    );
    // A published trajectory per period, from the journal before the kill
    // and from the new process after it; none while down. Each starts at
    // the period's nominal position (its first output sample).
    let predicted = three["predicted"].as_array().expect("predicted");
    assert_eq!(predicted.len(), 100);
    let nominal = three["nominal"].as_array().expect("nominal");
    for (k, p) in predicted.iter().enumerate() {
        let p = row(p);
        if down.contains(&k) {
            assert!(p.is_empty(), "period {k} down: {p:?}");
            continue;
        }
        assert_eq!(p.len(), 22, "period {k}");
        let x = row(&nominal[10 * k]);
        assert!(
            (p[0] - x[0]).abs() <= 1e-9 && (p[1] - x[1]).abs() <= 1e-9,
            "period {k}: {p:?} starts off the nominal state {x:?}"
        );
    }
    let pairs = |v: &Value, key: &str| -> Vec<(String, u64)> {
        v["faults"][key]
            .as_array()
            .expect(key)
            .iter()
            .map(|p| {
                (
                    p[0].as_str().expect("label").to_string(),
                    p[1].as_u64().expect("k"),
                )
            })
            .collect()
    };
    let (silenced, rejoined) = (pairs(&two, "silenced"), pairs(&two, "rejoined"));
    let gone = silenced
        .iter()
        .find(|(l, _)| l == "3")
        .expect("robot 3 silenced");
    assert!(
        rejoined.iter().any(|(l, k)| l == "3" && k > &gone.1),
        "robot 2 reads robot 3 again: {silenced:?} {rejoined:?}"
    );
    let a = two["states"].as_array().expect("states");
    assert_eq!(a.len(), 1001);
    for (k, (x, y)) in a.iter().zip(states).enumerate() {
        let (x, y) = (row(x), row(y));
        let d = ((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2)).sqrt();
        assert!(d > 2.0, "robots 2 and 3 {d} apart at sample {k}");
    }
}

/// Bad input: exit 2 with the place and the reason, before any network.
#[test]
fn bad_input_is_refused_with_exit_2() {
    let out = marmot(&["agent", THESIS, "--robot", "9"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--robot 9") && stderr(&out).contains("labels: 1, 2, 3"));
    let out = marmot(&["deploy", "scenarios/thesis/ch3-formation.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("ch3-formation.toml") && stderr(&out).contains("tube-nmpc"));
    let out = marmot(&["agent", THESIS, "--robot", "1", "--listen", "bogus"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--listen"), "{}", stderr(&out));
    let out = marmot(&["agent", THESIS, "--robot", "1", "--start-timeout-s", "0.2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("did not appear") && stderr(&out).contains("--start-timeout-s"));
    // Injected faults out of range, for an agent and for a deployment.
    for (flag, value, says) in [
        ("--loss", "1.5", "not in [0, 1]"),
        ("--delay-ms", "abc", "expected A..B"),
        ("--delay-ms", "40..5", "not 0 <= a <= b"),
    ] {
        for args in [
            vec!["agent", THESIS, "--robot", "1", flag, value],
            vec!["deploy", THESIS, flag, value],
        ] {
            let out = marmot(&args);
            assert_eq!(out.status.code(), Some(2), "{args:?}");
            assert!(stderr(&out).contains(says), "{}", stderr(&out));
        }
    }
    // A journal that is not one, located by line.
    let dir = scratch("deploy-bad-journal");
    let journal = dir.join("robot-1.journal");
    std::fs::write(&journal, "{\"next_period\": 1}\nnot json\n").expect("journal");
    let path = journal.to_str().expect("utf-8");
    let out = marmot(&["agent", THESIS, "--robot", "1", "--checkpoint", path]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("line 1"), "{}", stderr(&out));
}

/// `marmot deploy` of Section 4.4 with `args` added, into `dir`; its summary.
fn deploy(dir: &Path, args: &[&str]) -> Value {
    deploy_file(THESIS, dir, args)
}

/// `marmot deploy SCENARIO --out DIR ARGS` (generous deadlines), its summary.
fn deploy_file(scenario: &str, dir: &Path, args: &[&str]) -> Value {
    let mut all = vec![
        "deploy",
        scenario,
        "--out",
        dir.to_str().expect("utf-8"),
        "--timeout-s",
        "300",
        "--deadline-ms",
        "20000",
    ];
    all.extend_from_slice(args);
    let out = marmot(&all);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    read_json(&dir.join("summary.json"))
}

/// The neighbour sets of Section 4.4: `N_1 = N_3 = {2}`, `N_2 = {1, 3}`.
const SENSED: [&[usize]; 3] = [&[1], &[0, 2], &[1]];

/// Section 4.4 deployed with 30 % of the predictions lost (two seeds): the
/// robots, checked on the traces, never come closer than their radii (1 + 1)
/// nor leave the workspace `[-5, 5]²`; each agent counts exactly the losses
/// the seed draws among its neighbours' predictions and reads as many
/// overdue predictions as those losses imply; a run with delays of up to
/// 30 ms added (below the deadline: reordered, waited for) is the same run.
#[test]
fn a_lossy_deployment_keeps_the_robots_apart_and_reports_every_fault() {
    let _serial = one_at_a_time();
    use control::decentralized::{Fate, FaultPlan};
    for seed in [1u64, 2] {
        let dir = scratch(&format!("deploy-lossy-{seed}"));
        let seed_text = seed.to_string();
        let summary = deploy(&dir, &["--loss", "0.3", "--fault-seed", &seed_text]);
        common::schema::assert_matches_schema(&summary);
        let plan = FaultPlan::new(0.3, (0.0, 0.0), seed).expect("plan");
        let traces: Vec<Vec<Vec<f64>>> = ["1", "2", "3"]
            .iter()
            .map(|l| read_csv(&dir.join(format!("traces/agent-{l}.csv"))))
            .collect();
        for s in 0..traces[0].len() {
            for i in 0..3 {
                let x = &traces[i][s];
                assert!(
                    x[1].abs() <= 5.0 && x[2].abs() <= 5.0,
                    "robot {} leaves W",
                    i + 1
                );
                for y in &traces[i + 1..] {
                    let d = ((x[1] - y[s][1]).powi(2) + (x[2] - y[s][2]).powi(2)).sqrt();
                    assert!(d >= 2.0, "seed {seed}: robots {d} apart at row {s}");
                }
            }
        }
        let periods = traces[0].len() / 10;
        let kept = |j: usize, upto: i64| -> i64 {
            (0..=upto)
                .rev()
                .find(|&p| plan.fate(j, p as usize) != Fate::Lost)
                .unwrap_or(-1)
        };
        let agents = summary["deployment"]["agents"].as_array().expect("agents");
        for (i, a) in agents.iter().enumerate() {
            let lost: usize = SENSED[i]
                .iter()
                .map(|&j| {
                    (0..periods)
                        .filter(|&k| plan.fate(j, k) == Fate::Lost)
                        .count()
                })
                .sum();
            assert_eq!(a["lost"], lost, "seed {seed}: {a}");
            let overdue = (0..periods)
                .flat_map(|k| SENSED[i].iter().map(move |&j| (k, j)))
                .filter(|&(k, j)| {
                    let e = if j < i { k as i64 } else { k as i64 - 1 };
                    e >= 0 && kept(j, e) < e
                })
                .count();
            assert_eq!(a["stale_reads"], overdue, "seed {seed}: {a}");
            assert_eq!(a["late_periods"].as_array().map(Vec::len), Some(0), "{a}");
        }
        assert_eq!(summary["deployment"]["injected"]["loss"], 0.3);
        // The report's own check of Problem 4.1's constraints on the traces.
        assert_eq!(summary["passed"], Value::Bool(true), "seed {seed}");
        if seed == 1 {
            let delayed_dir = scratch("deploy-lossy-delayed");
            let delayed = deploy(
                &delayed_dir,
                &["--loss", "0.3", "--fault-seed", "1", "--delay-ms", "0..30"],
            );
            let agents = delayed["deployment"]["agents"].as_array().expect("agents");
            assert!(agents.iter().all(|a| a["delayed"].as_u64() > Some(0)));
            for l in ["1", "2", "3"] {
                let name = format!("traces/agent-{l}.csv");
                let (a, b) = (
                    read_csv(&dir.join(&name)),
                    read_csv(&delayed_dir.join(&name)),
                );
                assert_eq!(a, b, "{name}: the delays changed the run");
            }
        }
    }
}

/// Section 4.4's settings for two robots 4 apart, for 3 s: robot 1 senses
/// robot 2 (radius 5), robot 2 does not sense robot 1 (radius 3).
fn one_way_sensing(dir: &Path) -> String {
    let thesis = std::fs::read_to_string(root().join(THESIS)).expect("the thesis scenario");
    let (head, _) = thesis.split_once("[[agents]]").expect("agents");
    let head = head.replace("duration = 10.0", "duration = 3.0");
    let agents = "[[agents]]\ninitial = [-3.0, 0.0]\ntarget = [-2.5, 1.0]\nsensing = 5.0\n\n\
                  [[agents]]\ninitial = [1.0, 0.0]\ntarget = [1.5, 1.0]\nsensing = 3.0\n";
    write(dir, "one-way.toml", &format!("{head}{agents}"))
}

/// Reordering for real: robot 2 reads nobody, so it waits for nobody and
/// runs ahead of robot 1, and with delays of up to 30 ms its predictions
/// reach robot 1 out of order (in the sequential procedure between mutual
/// neighbours a robot cannot publish `k + 1` before its reader has read
/// `k`, so Section 4.4's team never reorders). Robot 1 counts them and still
/// reads exactly period `k − 1` of robot 2: every trace is the run without
/// delays, and the run keeps its constraints.
#[test]
fn predictions_reordered_on_the_way_are_counted_and_change_nothing() {
    let _serial = one_at_a_time();
    let dir = scratch("deploy-reordered");
    let scenario = one_way_sensing(&dir);
    let (plain, delayed) = (dir.join("plain"), dir.join("delayed"));
    deploy_file(&scenario, &plain, &[]);
    let summary = deploy_file(
        &scenario,
        &delayed,
        &["--delay-ms", "0..30", "--fault-seed", "3"],
    );
    let agents = summary["deployment"]["agents"].as_array().expect("agents");
    assert!(agents[0]["reordered"].as_u64() > Some(0), "{}", agents[0]);
    assert_eq!(agents[1]["reordered"], 0, "robot 2 reads nobody");
    assert_eq!(agents[0]["stale_reads"], 0, "{}", agents[0]);
    assert_eq!(summary["passed"], Value::Bool(true));
    for l in ["1", "2"] {
        let name = format!("traces/agent-{l}.csv");
        assert_eq!(
            read_csv(&plain.join(&name)),
            read_csv(&delayed.join(&name)),
            "{name}: the reordering changed the run"
        );
    }
}
