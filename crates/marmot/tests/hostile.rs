//! Hostile input (issue 12): each class of bad number, non-finite model,
//! unbounded size and runaway work refused with exit 2, a message located
//! in the file (`file:line:col`) that names the key or limit, and in bounded
//! time; never a panic.

mod common;

use std::time::{Duration, Instant};

use common::{marmot, scratch, stderr, stdout, write};

fn text(path: &str) -> String {
    std::fs::read_to_string(common::root().join(path)).expect("scenario")
}

/// `path`'s text with `from` replaced by `to` (which must occur), written to a scratch file.
fn variant(name: &str, path: &str, from: &str, to: &str) -> String {
    let t = text(path);
    assert!(t.contains(from), "{from}");
    write(
        &scratch(&format!("hostile-{name}")),
        "scenario.toml",
        &t.replacen(from, to, 1),
    )
}

/// `path`'s text with each `(from, to)` applied once in turn (each `from` must occur).
fn variants(name: &str, path: &str, edits: &[(&str, &str)]) -> String {
    let t = edits.iter().fold(text(path), |t, (from, to)| {
        assert!(t.contains(from), "{from}");
        t.replacen(from, to, 1)
    });
    write(&scratch(&format!("hostile-{name}")), "scenario.toml", &t)
}

/// A limit `key` of `path`: exceeding it (the edits `over`) is refused
/// naming `key` and its `default`; with the key raised in the file (the
/// edits `over`, then `raise`, which also plants a deliberate error checked
/// after the limit) the run passes the limit and stops at that later error,
/// whose message contains `later`, so that the test stays short.
struct Limit<'a> {
    path: &'a str,
    key: &'a str,
    default: &'a str,
    over: &'a [(&'a str, &'a str)],
    raise: &'a [(&'a str, &'a str)],
    later: &'a str,
}

impl Limit<'_> {
    fn check(&self) {
        let name = self.key.replace('.', "-");
        let f = variants(&format!("{name}-over"), self.path, self.over);
        refused(&f, 20, &[self.key, &format!("default {}", self.default)]);
        let edits = [self.over, self.raise].concat();
        let f = variants(&format!("{name}-raised"), self.path, &edits);
        let err = refused(&f, 20, &[self.later]);
        assert!(!err.contains(self.key), "{err}");
    }
}

/// Runs `marmot run FILE` expecting exit 2 within `secs`, a message located
/// at a line and column of FILE, containing every one of `needles`.
fn refused(file: &str, secs: u64, needles: &[&str]) -> String {
    let started = Instant::now();
    let o = marmot(&["run", file]);
    let elapsed = started.elapsed();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{file}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.split(&format!("{file}:"))
            .skip(1)
            .any(|r| r.chars().next().is_some_and(|c| c.is_ascii_digit())),
        "not located: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "missing `{n}` in: {err}");
    }
    assert!(elapsed < Duration::from_secs(secs), "took {elapsed:?}");
    err
}

const TUBE: &str = "scenarios/thesis/ch4-tube-nmpc.toml";
const F1: &str = "\"(0.1 - 0.1*exp(-x2))/(1 + exp(-x2)) + 0.25*x1^2 + 2*u1\"";

#[test]
fn tube_nmpc_model_dividing_by_zero_names_the_expression_and_the_point() {
    let f = variant("nan", TUBE, F1, "\"1/(x1 - x1) + 2*u1\"");
    let err = refused(
        &f,
        60,
        &[
            "not finite",
            "1/(x1 - x1) + 2*u1",
            "x = [0.1206, 1.1155]",
            ":18:",
        ],
    );
    assert!(err.contains("agent 1"), "{err}");
}

#[test]
fn tube_nmpc_model_overflowing_is_refused_not_a_panic() {
    let f = variant("inf", TUBE, F1, "\"exp(1000)*x1 + 2*u1\"");
    refused(&f, 60, &["not finite", "exp(1000)*x1 + 2*u1"]);
}

#[test]
fn tube_nmpc_horizon_one_runs() {
    let f = variant("h1", TUBE, "horizon = 10", "horizon = 1");
    let f2 = f.replace("scenario.toml", "short.toml");
    std::fs::write(
        &f2,
        std::fs::read_to_string(&f).expect("the scenario").replacen(
            "duration = 10.0",
            "duration = 1.0",
            1,
        ),
    )
    .expect("written");
    let o = marmot(&["run", &f2]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"));
}

#[test]
fn tube_nmpc_limits_name_their_keys() {
    let f = variant("horizon", TUBE, "horizon = 10", "horizon = 4000000000");
    refused(&f, 10, &["simulation.max_horizon", "10000"]);
    let f = variant("duration", TUBE, "duration = 10.0", "duration = 1e12");
    refused(&f, 10, &["simulation.max_periods", "100000"]);
    let f = variant(
        "outputs",
        TUBE,
        "outputs_per_period = 10",
        "outputs_per_period = 10000000",
    );
    refused(&f, 10, &["simulation.max_trace_mb", "MiB"]);
    // A limit raised in the file is honoured (the run then fails later for its own reason or runs).
    let f = variant(
        "raised",
        TUBE,
        "horizon = 10",
        "horizon = 20000\nmax_horizon = 10",
    );
    refused(&f, 10, &["limit of 10 "]);
}

#[test]
fn tube_nmpc_numbers_are_range_checked_where_read() {
    for (from, to, key) in [
        ("sensing = 5.0", "sensing = -5.0", "team.sensing"),
        (
            "body_radius = 1.0",
            "body_radius = -1.0",
            "team.body_radius",
        ),
        (
            "disturbance_bound = 0.3",
            "disturbance_bound = nan",
            "tube.disturbance_bound",
        ),
        ("gain = 3.5", "gain = -3.5", "tube.gain"),
        (
            "outputs_per_period = 10",
            "outputs_per_period = 10\nrtol = -1e-9",
            "simulation.rtol",
        ),
        (
            "target = [2.0, 0.0]",
            "target = [2.0, inf]",
            "agents[2].target[2]",
        ),
    ] {
        let f = variant(&format!("range-{key}"), TUBE, from, to);
        refused(&f, 30, &[key]);
    }
}

#[test]
fn tube_nmpc_target_outside_the_state_set_is_a_warning_naming_the_consequence() {
    let f = variant("target", TUBE, "target = [2.0, 0.0]", "target = [9.0, 0.0]");
    let f2 = f.replace("scenario.toml", "short.toml");
    std::fs::write(
        &f2,
        std::fs::read_to_string(&f).expect("the scenario").replacen(
            "duration = 10.0",
            "duration = 0.5",
            1,
        ),
    )
    .expect("written");
    let o = marmot(&["run", &f2]);
    let err = stderr(&o);
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.contains("warning: the targets of agents 2 lie outside the state set"),
        "{err}"
    );
    assert!(!stdout(&o).contains("warning"), "{}", stdout(&o));
    // The data note with the details is a warning too, not a line of the
    // text summary.
    assert!(
        err.contains("warning: agent 2: the target") && err.contains("lies outside the state set"),
        "{err}"
    );
    assert!(!stdout(&o).contains("note:"), "{}", stdout(&o));
}

const COUPLED: &str = "scenarios/thesis/ch6-five-agents.toml";

#[test]
fn coupled_region_outside_the_region_of_interest_is_refused_at_the_region() {
    let f = variant(
        "outside",
        COUPLED,
        "lo = [-1.4, 4.2]\nhi = [-0.4, 5.2]",
        "lo = [-1.4, 40.2]\nhi = [-0.4, 50.2]",
    );
    refused(
        &f,
        10,
        &[
            "region `light green` reaches outside the region of interest",
            ":56:",
        ],
    );
}

#[test]
fn coupled_overflowing_constants_are_refused() {
    for v in ["1e200", "1e300", "inf"] {
        let f = variant(
            &format!("vmax-{v}"),
            COUPLED,
            "\nv_max = 1e4",
            &format!("\nv_max = {v}"),
        );
        let err = refused(&f, 10, &["abstraction:"]);
        assert!(
            err.contains("not finite") || err.contains("positive finite"),
            "{err}"
        );
    }
}

#[test]
fn coupled_successors_are_counted_before_they_are_enumerated() {
    // v_max = 1e5 with its admissible δt: balls of many cells, so one tuple
    // has far more successors than the limit. The exploration stops at once.
    let f = variant("successors", COUPLED, "\nv_max = 1e4", "\nv_max = 1e5");
    let f = {
        let t = std::fs::read_to_string(&f)
            .expect("the scenario")
            .replacen("\ndt = 1e-4", "", 1);
        let p = f.replace("scenario.toml", "no-dt.toml");
        std::fs::write(&p, t).expect("written");
        p
    };
    let started = Instant::now();
    let o = marmot(&["run", &f, "--max-states", "2000", "--format", "json"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("state limit of 2000"), "{err}");
    assert!(
        started.elapsed() < Duration::from_secs(60),
        "{:?}",
        started.elapsed()
    );
}

#[test]
fn coupled_large_v_max_ends_in_seconds_at_the_transition_limit() {
    // v_max = 1e5 and its largest δt: one step reaches most of the 5440
    // cells, so the selection searches are refused before they expand
    // millions of states with thousands of transitions each.
    let f = variants(
        "v-max",
        COUPLED,
        &[("\nv_max = 1e4", "\nv_max = 1e5"), ("\ndt = 1e-4", "")],
    );
    refused(&f, 90, &["synthesis.max_transitions", "transitions"]);
    let f = variants(
        "v-max-lowered",
        COUPLED,
        &[(
            "product_steps = 15",
            "product_steps = 15\nmax_transitions = 1000",
        )],
    );
    // A debug build on a loaded machine took 34 s here: the bound is the
    // unbounded run's minutes, not a timing.
    refused(
        &f,
        90,
        &["more than 1000 transitions", "synthesis.max_transitions"],
    );
}

#[test]
fn coupled_synthesis_counts_have_limits() {
    let f = variant(
        "steps",
        COUPLED,
        "product_steps = 15",
        "product_steps = 1000000000",
    );
    refused(&f, 10, &["synthesis.product_steps", "limit of 10000"]);
}

const FORMATION: &str = "scenarios/thesis/ch3-formation.toml";

#[test]
fn formation_radii_and_distances_are_range_checked() {
    for (from, to, key) in [
        ("radius = 0.5", "radius = -0.5", "team.radius"),
        ("sensing = 4.0", "sensing = -4.0", "team.sensing"),
        ("d_col = 1.0", "d_col = -1.0", "formation.d_col"),
        ("d_con = 4.0", "d_con = inf", "formation.d_con"),
        ("gravity = 9.81", "gravity = nan", "plant.gravity"),
    ] {
        let f = variant(&format!("formation-{key}"), FORMATION, from, to);
        refused(&f, 30, &[key]);
    }
    let f = variant(
        "formation-samples",
        FORMATION,
        "duration = 10.0",
        "duration = 1e300",
    );
    refused(&f, 10, &["exceeds the limit of 1e7"]);
}

#[test]
fn translation_of_a_narrow_interval_under_mixed_polarity_ends_within_its_budget() {
    let started = Instant::now();
    let o = marmot(&["translate", "--formula", "F[0,1]((p U[10,10.5] q) <-> r)"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("too narrow for its nesting"), "{err}");
    assert!(
        started.elapsed() < Duration::from_secs(120),
        "{:?}",
        started.elapsed()
    );
}

const NAVIGATION: &str = "scenarios/thesis/ch7-nexus.toml";
const OUTSIDE_EDIT: (&str, &str) = ("position = [-2, 4]", "position = [-20, 4]");
const OUTSIDE: &str = "outside the region of interest";

#[test]
fn coupled_limits_are_keys() {
    // ceil(12 sqrt 2 / 0.25) x ceil(14 sqrt 2 / 0.25) = 68 x 80 = 5440 grid cells.
    let over = [("\nd_max = 0.25", "\nd_max = 0.25\nmax_grid_cells = 5439")];
    let f = variants("grid", COUPLED, &over);
    refused(&f, 20, &["5440 cells", "limit of 5439"]);
    Limit {
        path: COUPLED,
        key: "abstraction.max_grid_cells",
        default: "10000000",
        over: &over,
        raise: &[
            ("max_grid_cells = 5439", "max_grid_cells = 5440"),
            OUTSIDE_EDIT,
        ],
        later: OUTSIDE,
    }
    .check();
    for (key, from, to) in [
        (
            "product_steps",
            "product_steps = 15",
            "product_steps = 20000",
        ),
        ("selections", "selections = 10", "selections = 20000"),
        (
            "samples_per_step",
            "samples_per_step = 8",
            "samples_per_step = 20000",
        ),
    ] {
        let raised = format!("{to}\nmax_{key} = 20000");
        Limit {
            path: COUPLED,
            key: &format!("synthesis.max_{key}"),
            default: "10000",
            over: &[(from, to)],
            raise: &[(to, &raised), OUTSIDE_EDIT],
            later: OUTSIDE,
        }
        .check();
    }
}

#[test]
fn formation_limits_are_keys() {
    Limit {
        path: "scenarios/formation-random-10.toml",
        key: "random_team.max_agents",
        default: "10000",
        over: &[("agents = 10", "agents = 20000")],
        raise: &[
            ("agents = 20000", "agents = 20000\nmax_agents = 20000"),
            ("sensing = 4.0", "sensing = 0.5"),
        ],
        later: "2*radius + 2*gap < sensing",
    }
    .check();
    Limit {
        path: FORMATION,
        key: "simulation.max_samples",
        default: "1e7",
        over: &[("duration = 10.0", "duration = 1e8")],
        raise: &[
            ("duration = 1e8", "duration = 1e8\nmax_samples = 1e10"),
            ("rtol = 1e-6", "rtol = -1"),
        ],
        later: "simulation.rtol must be positive",
    }
    .check();
}

/// `[name]` with `body`, before the `[thesis]` table of the Ch. 7 file.
fn table(name: &str, body: &str) -> (&'static str, String) {
    ("\n[thesis]", format!("\n[{name}]\n{body}\n\n[thesis]"))
}

#[test]
fn navigation_limits_are_keys() {
    let unknown_start = ("start = \"R1\"", "start = \"R9\"");
    Limit {
        path: NAVIGATION,
        key: "classes.max_horizon",
        default: "1000",
        over: &[("horizon = 20", "horizon = 2000")],
        raise: &[
            ("horizon = 2000", "horizon = 2000\nmax_horizon = 2000"),
            unknown_start,
        ],
        later: "R9",
    }
    .check();
    Limit {
        path: NAVIGATION,
        key: "classes.max_substeps",
        default: "100",
        over: &[("substeps = 2", "substeps = 200")],
        raise: &[
            ("substeps = 200", "substeps = 200\nmax_substeps = 200"),
            unknown_start,
        ],
        later: "R9",
    }
    .check();
    let (at, transitions) = table("transitions", "time_limit = 7200");
    let (_, execution) = table("execution", "samples_per_period = 0");
    Limit {
        path: NAVIGATION,
        key: "transitions.max_time_limit",
        default: "3600",
        over: &[(at, &transitions)],
        raise: &[
            (
                "time_limit = 7200",
                "time_limit = 7200\nmax_time_limit = 7200",
            ),
            (at, &execution),
        ],
        later: "samples_per_period = 0",
    }
    .check();
    let (_, duration) = table("execution", "duration = 7200");
    Limit {
        path: NAVIGATION,
        key: "execution.max_duration",
        default: "3600",
        over: &[(at, &duration)],
        raise: &[(
            "duration = 7200",
            "duration = 7200\nmax_duration = 7200\nmargin = -1",
        )],
        later: "margin = -1",
    }
    .check();
    let (_, samples) = table("execution", "samples_per_period = 200");
    Limit {
        path: NAVIGATION,
        key: "execution.max_samples_per_period",
        default: "100",
        over: &[(at, &samples)],
        raise: &[(
            "samples_per_period = 200",
            "samples_per_period = 200\nmax_samples_per_period = 200\nmargin = -1",
        )],
        later: "margin = -1",
    }
    .check();
    // 1 class x 20 ordered pairs x 1500 periods = 30000 solves.
    let (_, work) = table("transitions", "max_work = 29999");
    let f = variants("work", NAVIGATION, &[(at, &work)]);
    refused(&f, 20, &["30000 solves", "transitions.max_work raises it"]);
    let (_, rounds) = table("planning", "replan_rounds = 30");
    let f = variants("replan", NAVIGATION, &[(at, &rounds)]);
    refused(&f, 20, &["planning.max_replan_rounds", "default 20"]);
    let (_, lowered) = table("planning", "replan_rounds = 3\nmax_replan_rounds = 2");
    let f = variants("replan-lowered", NAVIGATION, &[(at, &lowered)]);
    refused(&f, 20, &["at most 2 (planning.max_replan_rounds"]);
}

#[test]
fn navigation_random_team_sizes_have_limits() {
    const RANDOM: &str = "scenarios/navigation-random-10.toml";
    // 10^8 robots once aborted on a 28 GB allocation.
    let f = variant(
        "random-robots",
        RANDOM,
        "\nrobots = 10",
        "\nrobots = 100000000",
    );
    refused(&f, 20, &["random.max_robots", "default 10000"]);
    let f = variant("random-rois", RANDOM, "\nrois = 10", "\nrois = 100000000");
    refused(&f, 20, &["random.max_rois", "default 10000"]);
    let f = variant(
        "random-robots-lowered",
        RANDOM,
        "\nrobots = 10",
        "\nrobots = 10\nmax_robots = 9",
    );
    refused(&f, 20, &["limit of 9 (random.max_robots"]);
}

/// A finite bound whose square overflows once failed at the first solve,
/// without a location; it is refused at the class.
#[test]
fn navigation_input_bound_overflowing_the_cost_is_refused_at_its_class() {
    let f = variant(
        "huge-bound",
        NAVIGATION,
        "input = { bound = 0.15 }",
        "input = { bound = 1e300 }",
    );
    refused(
        &f,
        20,
        &["class nexus", "input bound", "(7.8a)", "too large"],
    );
}
