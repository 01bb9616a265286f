//! A differential test of the whole CLI (issue 12): random valid scenarios of
//! each kind (`monitor`, `timed-plan`, `formation`, `tube-nmpc`,
//! `coupled-abstraction`), drawn by a small seeded generator from the files in
//! `scenarios/` with their numbers varied within valid ranges, each run twice
//! with `marmot run FILE --format json`: same file, same answer (the JSON
//! equal once the wall-clock fields are removed, the exit code equal). Then
//! slightly broken copies of them (a required key removed, a value out of
//! range, an unknown key): each must exit with code 2, no panic, a message
//! `error: FILE:LINE:COL: ...` (or `error: FILE: ...` where no position
//! applies, as for a removed key), within [`TIMEOUT`].
//!
//! Every run is kept small (a few agents, short horizons) so that the whole
//! target stays within about a minute in debug.

mod common;

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{root, scratch, write};
use serde_json::Value;

/// The longest any run may take before the test kills it and fails.
const TIMEOUT: Duration = Duration::from_secs(20);

/// Fields that hold wall-clock times (seconds or milliseconds of this run),
/// removed before two runs are compared: `wall_time_s` (formation,
/// tube-nmpc), `solver.{median,p95,max}_ms` (tube-nmpc), `stats.time_s`
/// (timed-plan), `wall_seconds`, `synthesis.seconds_*` and
/// `product.table[].seconds` (coupled-abstraction).
const TIMING_FIELDS: &[&str] = &[
    "wall_time_s",
    "median_ms",
    "p95_ms",
    "max_ms",
    "time_s",
    "wall_seconds",
    "seconds_selection",
    "seconds_centralized",
    "seconds",
    "time_ms",
    "timing",
    "p99_ms",
    "max_under_h_over_10",
];

/// SplitMix64: a small, seeded, portable generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `lo..=hi`.
    fn int(&mut self, lo: u64, hi: u64) -> u64 {
        lo + self.next() % (hi - lo + 1)
    }

    /// Uniform in `[lo, hi]`, rounded to two decimals (so the file shows it exactly).
    fn real(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        ((lo + u * (hi - lo)) * 100.0).round() / 100.0
    }

    /// `k / 2` for `k` in `lo..=hi`, written as a TOML float.
    fn half(&mut self, lo: u64, hi: u64) -> String {
        format!("{:.1}", self.int(lo, hi) as f64 / 2.0)
    }
}

/// The outcome of one run of `marmot`.
struct Run {
    /// `None` when it was killed after the timeout.
    code: Option<i32>,
    timed_out: bool,
    stdout: String,
    stderr: String,
    elapsed: Duration,
}

/// Runs `marmot ARGS` from the repository root; kills it and fails after [`TIMEOUT`].
fn run(args: &[&str]) -> Run {
    let r = run_within(args, TIMEOUT);
    assert!(
        !r.timed_out,
        "marmot {args:?} did not finish within {TIMEOUT:?}; killed"
    );
    r
}

/// Runs `marmot ARGS` from the repository root; kills it after `timeout`.
fn run_within(args: &[&str], timeout: Duration) -> Run {
    let started = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_marmot"))
        .args(args)
        .current_dir(root())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("marmot starts");
    // Read both pipes on threads, so that a full pipe never blocks the child.
    let mut out = child.stdout.take().expect("stdout");
    let mut err = child.stderr.take().expect("stderr");
    let out = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = out.read_to_string(&mut s);
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    let (code, timed_out) = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break (status.code(), false);
        }
        if started.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            break (None, true);
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    Run {
        code,
        timed_out,
        stdout: out.join().expect("stdout thread"),
        stderr: err.join().expect("stderr thread"),
        elapsed: started.elapsed(),
    }
}

/// `v` without the [`TIMING_FIELDS`], at any depth.
fn without_timings(v: &Value) -> Value {
    match v {
        Value::Object(m) => Value::Object(
            m.iter()
                .filter(|(k, _)| !TIMING_FIELDS.contains(&k.as_str()))
                .map(|(k, v)| (k.clone(), without_timings(v)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.iter().map(without_timings).collect()),
        other => other.clone(),
    }
}

/// Runs the valid `file` twice: exit 0 or 1 (an answer), JSON on stdout, and
/// the same answer both times.
fn run_twice(file: &str) {
    let first = run(&["run", file, "--format", "json"]);
    let second = run(&["run", file, "--format", "json"]);
    let text = std::fs::read_to_string(file).expect("scenario");
    for r in [&first, &second] {
        assert!(
            matches!(r.code, Some(0 | 1)),
            "{file}: exit {:?} on a valid scenario:\n{}\n{text}",
            r.code,
            r.stderr
        );
    }
    let json = |r: &Run| -> Value {
        serde_json::from_str(&r.stdout)
            .unwrap_or_else(|e| panic!("{file}: stdout is not JSON ({e}):\n{}", r.stdout))
    };
    assert_eq!(first.code, second.code, "{file}: exit codes differ");
    assert_eq!(
        without_timings(&json(&first)),
        without_timings(&json(&second)),
        "{file}: two runs of the same file differ\n{text}"
    );
    eprintln!(
        "{file}: exit {:?}, {:.2} s and {:.2} s",
        first.code,
        first.elapsed.as_secs_f64(),
        second.elapsed.as_secs_f64()
    );
}

/// A broken copy of a valid file.
struct Mutation {
    /// What was broken, e.g. `remove d_des` or `radius = -1.0`.
    what: String,
    text: String,
    /// Whether the message must carry `LINE:COL` (the key is in the file).
    positioned: bool,
}

/// `text` with the first line that sets `key` (`key = ...`) removed.
fn remove(text: &str, key: &str) -> Mutation {
    let prefix = format!("{key} = ");
    let lines: Vec<&str> = text.lines().collect();
    let i = lines
        .iter()
        .position(|l| l.trim_start().starts_with(&prefix))
        .unwrap_or_else(|| panic!("no `{key}` to remove in\n{text}"));
    let mut kept = lines.clone();
    kept.remove(i);
    Mutation {
        what: format!("remove {key}"),
        text: kept.join("\n") + "\n",
        positioned: false,
    }
}

/// `text` with the first value of `key` set to `value`: a whole line
/// `key = ...`, or an entry `key = v` of an inline table or array.
fn set(text: &str, key: &str, value: &str) -> Mutation {
    let prefix = format!("{key} = ");
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let whole = lines
        .iter()
        .position(|l| l.trim_start().starts_with(&prefix));
    let inline = lines.iter().position(|l| l.contains(&format!(" {prefix}")));
    match (whole, inline) {
        (Some(i), _) => {
            let indent = lines[i].len() - lines[i].trim_start().len();
            lines[i] = format!("{}{prefix}{value}", &lines[i][..indent]);
        }
        (None, Some(i)) => {
            let line = &lines[i];
            let start = line.find(&format!(" {prefix}")).expect("found") + 1 + prefix.len();
            let end = line[start..]
                .find([',', '}'])
                .map_or(line.len(), |e| start + e);
            let end = if line[start..end].ends_with(' ') {
                end - 1
            } else {
                end
            };
            lines[i] = format!("{}{value}{}", &line[..start], &line[end..]);
        }
        _ => panic!("no `{key}` to set in\n{text}"),
    }
    Mutation {
        what: format!("{key} = {value}"),
        text: lines.join("\n") + "\n",
        positioned: true,
    }
}

/// `text` with `line` inserted after the first line equal to `after`
/// (`None`: after the first line, the `kind`).
fn insert(text: &str, after: Option<&str>, line: &str) -> Mutation {
    let mut lines: Vec<&str> = text.lines().collect();
    let i = match after {
        None => 0,
        Some(a) => lines
            .iter()
            .position(|l| l.trim() == a)
            .unwrap_or_else(|| panic!("no `{a}` in\n{text}")),
    };
    lines.insert(i + 1, line);
    Mutation {
        what: format!("insert `{line}` after {}", after.unwrap_or("kind")),
        text: lines.join("\n") + "\n",
        positioned: true,
    }
}

/// A way to break a valid file: remove a key's line, set a key's value,
/// or insert a line after another (`None`: after the `kind`).
enum Edit {
    Remove(&'static str),
    Set(&'static str, &'static str),
    Insert(Option<&'static str>, &'static str),
}

impl Edit {
    fn apply(&self, text: &str) -> Mutation {
        match *self {
            Edit::Remove(key) => remove(text, key),
            Edit::Set(key, value) => set(text, key, value),
            Edit::Insert(after, line) => insert(text, after, line),
        }
    }
}

/// A broken copy known to fail the check today, in code outside this
/// branch's boundaries: `(kind, mutation, what it does)`. Listed here and in
/// the report, not silently skipped: the test still runs them (killed after
/// [`KNOWN_TIMEOUT`]) and prints what it observed, and says when one is fixed.
///
/// None is known today; the list stays for the next one found.
const KNOWN: &[(&str, &str, &str)] = &[];

/// The timeout of the [`KNOWN`] cases, shorter so that known hangs cost little.
const KNOWN_TIMEOUT: Duration = Duration::from_secs(3);

/// Runs each mutation of `valid` (written to `dir` as `name-<i>.toml`) and
/// checks exit 2, no panic, a located message, within [`TIMEOUT`].
fn check_broken(dir: &Path, kind: &str, mutations: Vec<Mutation>) {
    let mut failures = Vec::new();
    for (i, m) in mutations.iter().enumerate() {
        let file = write(dir, &format!("broken-{i}.toml"), &m.text);
        let known = KNOWN
            .iter()
            .find(|(k, what, _)| *k == kind && *what == m.what);
        let timeout = if known.is_some() {
            KNOWN_TIMEOUT
        } else {
            TIMEOUT
        };
        let r = run_within(&["run", &file, "--format", "json"], timeout);
        let first = r.stderr.lines().next().unwrap_or("");
        let located = match first.strip_prefix(&format!("error: {file}:")) {
            None => false,
            Some(rest) => {
                let mut parts = rest.splitn(3, ':');
                let positioned = matches!(
                    (parts.next(), parts.next(), parts.next()),
                    (Some(l), Some(c), Some(_))
                        if l.parse::<usize>().is_ok() && c.parse::<usize>().is_ok()
                );
                positioned || (!m.positioned && rest.starts_with(' '))
            }
        };
        let panicked = r.code == Some(101) || r.stderr.contains("panicked");
        let ok = r.code == Some(2) && !panicked && located;
        let observed = format!(
            "{} in {:.2} s, stderr: {}",
            if r.timed_out {
                "killed (timeout)".to_string()
            } else {
                format!("exit {:?}", r.code)
            },
            r.elapsed.as_secs_f64(),
            r.stderr.lines().take(3).collect::<Vec<_>>().join(" | ")
        );
        match (ok, known) {
            (true, None) => {}
            (true, Some(_)) => eprintln!("{kind}: {}: fixed, remove it from KNOWN", m.what),
            (false, Some((_, _, why))) => {
                eprintln!("{kind}: {}: KNOWN ({why}); observed {observed}", m.what);
            }
            (false, None) => failures.push(format!(
                "{kind}: {} (positioned: {}): {observed}",
                m.what, m.positioned
            )),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn monitor(rng: &mut Rng, n: u64) -> String {
    let a = rng.int(0, 4);
    let b = a + rng.int(1, 4);
    format!(
        r#"kind = "monitor"
name = "differential monitor {n}"
semantics = "both"

[wts.T]
initial = ["s0"]
states = {{ s0 = ["green"], s1 = [], s2 = [] }}
transitions = [
    {{ from = "s0", to = "s1", weight = {} }},
    {{ from = "s1", to = "s2", weight = {} }},
    {{ from = "s1", to = "s0", weight = {} }},
    {{ from = "s2", to = "s1", weight = {} }},
]
runs.r1 = {{ cycle = ["s0", "s1"] }}
runs.r2 = {{ cycle = ["s0", "s1", "s2", "s1"] }}

[[checks]]
name = "eventually"
formula = "F[{a},{b}] green"
wts = "T"
run = "r1"

[[checks]]
name = "always"
formula = "G[0,{}] green"
wts = "T"
run = "r2"
"#,
        rng.half(1, 6),
        rng.half(1, 6),
        rng.half(1, 6),
        rng.half(1, 6),
        rng.int(1, 6)
    )
}

fn timed_plan(rng: &mut Rng, n: u64) -> String {
    let team = if rng.int(0, 1) == 1 {
        format!("team = \"G F[0,{}] (green && red)\"\n", rng.int(6, 12))
    } else {
        String::new()
    };
    let w = |rng: &mut Rng| rng.half(1, 5);
    format!(
        r#"kind = "timed-plan"
name = "differential timed-plan {n}"
semantics = "strict"
{team}
[[agents]]
name = "agent1"
formula = "G F[0,{}] green"
initial = ["pi1"]
states = [{{ name = "pi1", labels = ["green"] }}, {{ name = "pi2" }}, {{ name = "pi3" }}]
transitions = [
    {{ from = "pi1", to = "pi2", weight = {} }},
    {{ from = "pi2", to = "pi3", weight = {} }},
    {{ from = "pi3", to = "pi2", weight = {} }},
    {{ from = "pi2", to = "pi1", weight = {} }},
]

[[agents]]
name = "agent2"
formula = "G (red -> G[0,{}] !red)"
initial = ["pi1"]
states = [{{ name = "pi1" }}, {{ name = "pi2" }}, {{ name = "pi3", labels = ["red"] }}]
transitions = [
    {{ from = "pi1", to = "pi2", weight = {} }},
    {{ from = "pi2", to = "pi3", weight = {} }},
    {{ from = "pi3", to = "pi2", weight = {} }},
]
"#,
        rng.int(10, 16),
        w(rng),
        w(rng),
        w(rng),
        w(rng),
        rng.int(1, 2),
        w(rng),
        w(rng),
        w(rng),
    )
}

fn formation(rng: &mut Rng, n: u64) -> String {
    format!(
        r#"kind = "formation"
name = "differential formation {n}"

[simulation]
duration = {}
output_rate = 10.0
rtol = 1e-6
atol = 1e-8

[plant]
seed = {}
mass = [0.1, 1.0]
inertia = [0.1, 1.0]
amplitude = [0.0, 1.0]
frequency = [0.0, 1.0]
a1 = [0.0, 1.0]
a2 = [0.0, 1.0]

[random_team]
agents = {}
seed = {}
radius = 0.5
sensing = 4.0
gap = 0.1
q_max = 0.3

[formation]
d_des = {}
q_des = ["pi/12", 0, "-pi/8"]

[performance]
rho_p_inf = 0.1
l_p = 1.0
rho_q0 = "pi/2"
rho_q_inf = 0.1
l_q = 1.0

[velocity]
rho0 = {{ times = 2.0, plus = 0.5 }}
rho_inf = 0.1
l = 1.0

[control]
gamma = {}
"#,
        rng.half(1, 2),
        rng.int(0, 1000),
        rng.int(2, 4),
        rng.int(0, 1000),
        rng.real(2.0, 3.0),
        rng.real(3.0, 6.0),
    )
}

fn tube_nmpc(rng: &mut Rng, n: u64) -> String {
    let base = std::fs::read_to_string(root().join("scenarios/thesis/ch4-tube-nmpc.toml"))
        .expect("ch4-tube-nmpc.toml");
    let body = &base[base.find("\n[simulation]").expect("[simulation]")..];
    let body = &body[..body.find("\n[[agents]]").expect("[[agents]]")];
    let body = body
        .replace(
            "duration = 10.0",
            &format!("duration = {:.1}", rng.int(4, 8) as f64 / 10.0),
        )
        .replace("horizon = 10", &format!("horizon = {}", rng.int(3, 6)))
        .replace("gain = 3.5", &format!("gain = {}", rng.real(3.0, 4.0)));
    let mut s = format!("kind = \"tube-nmpc\"\nname = \"differential tube-nmpc {n}\"\n{body}\n");
    let agents = rng.int(1, 3);
    for (initial, target) in [
        ([-3.0, 2.9], [0.1206, 1.1155]),
        ([-2.5, -0.2], [2.0, 0.0]),
        ([-2.9, -4.0], [0.9, -2.8]),
    ]
    .iter()
    .take(agents as usize)
    {
        s.push_str(&format!(
            "\n[[agents]]\ninitial = [{}, {}]\ntarget = [{}, {}]\n",
            initial[0] + rng.real(-0.2, 0.2),
            initial[1] + rng.real(-0.2, 0.2),
            target[0],
            target[1]
        ));
    }
    s
}

fn coupled(rng: &mut Rng, n: u64) -> String {
    let (x, y) = (rng.real(0.3, 0.8), rng.real(0.3, 0.8));
    format!(
        r#"kind = "coupled-abstraction"
name = "differential coupled-abstraction {n}"
semantics = "weak"

[graph]
edges = [[1, 2]]

[abstraction]
v_max = 1e4
r_bar_margin = 0.01
lambda = 0.1
d_max = 0.5
dt = {}
lo = [-2, -2]
hi = [2, 2]

[synthesis]
selections = {}
seed = {}
max_states = 200000
product_steps = 3
max_product_states = 20000
samples_per_step = 2

[[regions]]
name = "goal"
lo = [{x}, {y}]
hi = [{}, {}]
services = {{ 1 = ["goal1"], 2 = ["goal2"] }}

[[agents]]
position = [-1, -1]
formula = "F[0,{}] goal1"

[[agents]]
position = [-1, 1]
formula = "F[0,0.05] goal2"
"#,
        rng.real(0.01, 0.02),
        rng.int(1, 3),
        rng.int(0, 10_000),
        x + 1.0,
        y + 1.0,
        rng.real(0.03, 0.06),
    )
}

/// `count` valid files of one kind, each run twice, then the mutations of the first.
fn navigation(rng: &mut Rng, n: u64) -> String {
    format!(
        r#"kind = "navigation"
name = "differential navigation {n}"
[workspace]
lower = [-3, -3]
upper = [3, 3]
[[classes]]
name = "fast"
model = {{ builtin = "omnidirectional" }}
position = [1, 2]
radius = 0.2
input = {{ bound = {bound} }}
sampling = 0.1
horizon = {horizon}
q = 1
r = 0.5
integral = true
[random]
seed = {seed}
robots = {robots}
rois = 4
roi_radius = [0.45, 0.6]
gap = 0.3
sensing = 1.5
visits = 1
horizon = 30
unsafe_rois = 1
"#,
        bound = rng.real(0.4, 0.6),
        horizon = rng.int(8, 12),
        seed = rng.int(1, 1000),
        robots = rng.int(1, 3),
    )
}

use Edit::{Insert, Remove, Set};

fn differential(
    kind: &str,
    seed: u64,
    count: u64,
    generate: fn(&mut Rng, u64) -> String,
    edits: &[Edit],
) {
    let dir = scratch(&format!("differential-{kind}"));
    let mut rng = Rng(seed);
    let mut first = None;
    for n in 0..count {
        let text = generate(&mut rng, n);
        let file = write(&dir, &format!("valid-{n}.toml"), &text);
        run_twice(&file);
        first.get_or_insert(text);
    }
    let valid = first.expect("count > 0");
    let broken = edits
        .iter()
        .chain([&Edit::Insert(None, "bogus_key = 1")])
        .map(|e| e.apply(&valid))
        .collect();
    check_broken(&dir, kind, broken);
}

#[test]
fn monitor_scenarios() {
    differential(
        "monitor",
        1,
        4,
        monitor,
        &[
            Remove("formula"),
            Remove("initial"),
            Set("weight", "-1.0"),
            Set("weight", "nan"),
            Set("weight", "0.0"),
            Set("formula", "\"F[3,1] green\""),
            Set("semantics", "\"sometimes\""),
            Insert(Some("[wts.T]"), "colour = \"red\""),
            Insert(Some("[[checks]]"), "expected = \"satisfied\""),
        ],
    );
}

#[test]
fn timed_plan_scenarios() {
    differential(
        "timed-plan",
        2,
        4,
        timed_plan,
        &[
            Remove("formula"),
            Remove("initial"),
            Set("weight", "-1.0"),
            Set("weight", "nan"),
            Set("weight", "0.0"),
            Set("weight", "1e300"),
            Set("formula", "\"G F[0,1e300] green\""),
            Insert(Some("[[agents]]"), "colour = \"red\""),
            Set("semantics", "\"both\""),
            Insert(Some("kind = \"timed-plan\""), "beta = -1"),
            Insert(Some("kind = \"timed-plan\""), "max_states = 0"),
        ],
    );
}

#[test]
fn formation_scenarios() {
    differential(
        "formation",
        3,
        3,
        formation,
        &[
            Remove("d_des"),
            Remove("gamma"),
            Set("radius", "-0.5"),
            Set("sensing", "nan"),
            Set("duration", "0.0"),
            Set("duration", "-1.0"),
            Set("duration", "1e12"),
            Set("output_rate", "0.0"),
            Set("agents", "0"),
            Set("gamma", "nan"),
            Insert(Some("[control]"), "kappa = 1.0"),
        ],
    );
}

#[test]
fn tube_nmpc_scenarios() {
    differential(
        "tube-nmpc",
        4,
        3,
        tube_nmpc,
        &[
            Remove("sampling"),
            Remove("target"),
            Set("sampling", "0.0"),
            Set("sampling", "-0.1"),
            Set("sampling", "nan"),
            Set("horizon", "1000000000"),
            Set("duration", "1e12"),
            Set("body_radius", "-1.0"),
            Set("sensing", "nan"),
            Set("disturbance_bound", "-0.3"),
            Insert(Some("[tube]"), "tube_width = 0.3"),
        ],
    );
}

#[test]
fn coupled_abstraction_scenarios() {
    differential(
        "coupled-abstraction",
        5,
        3,
        coupled,
        &[
            Remove("d_max"),
            Remove("formula"),
            Set("d_max", "-0.5"),
            Set("d_max", "nan"),
            Set("dt", "0.0"),
            Set("dt", "-1e-4"),
            Set("lambda", "nan"),
            Set("v_max", "-1e4"),
            Set("samples_per_step", "0"),
            Insert(Some("[abstraction]"), "radius = 0.3"),
        ],
    );
}

#[test]
fn navigation_scenarios() {
    differential(
        "navigation",
        6,
        3,
        navigation,
        &[
            Remove("radius"),
            Remove("sampling"),
            Set("radius", "-0.2"),
            Set("radius", "nan"),
            Set("sampling", "0"),
            Set("horizon", "1000000000"),
            Set("sensing", "-1.0"),
            Set("rois", "100000"),
            Set("roi_radius", "[0.6, 0.45]"),
            Insert(Some("[random]"), "colour = \"red\""),
        ],
    );
}
