//! `marmot translate`: the automaton as JSON, DOT and TChecker input, its
//! size on standard error, and located errors for bad formulas.

mod common;

use common::{bad, json, marmot, scratch, stderr, stdout};

#[test]
fn json_automaton_has_locations_edges_and_clocks() {
    let o = marmot(&[
        "translate",
        "--formula",
        "G (red -> G[0,2] !red)",
        "--semantics",
        "strict",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let a = json(&o);
    let locations = a["locations"].as_array().expect("locations");
    assert!(!locations.is_empty());
    assert_eq!(locations.iter().filter(|l| l["initial"] == true).count(), 1);
    assert!(!a["edges"].as_array().expect("edges").is_empty());
    assert_eq!(a["atoms"], serde_json::json!(["red"]));
    let err = stderr(&o);
    for word in ["locations", "edges", "clocks", "largest constant 2"] {
        assert!(err.contains(word), "{err}");
    }
}

#[test]
fn json_format_wraps_stats_and_automaton() {
    let o = marmot(&["translate", "-f", "F[10,25] mission13", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = json(&o);
    assert_eq!(s["formula"], "F[10,25] mission13");
    assert_eq!(s["stats"]["largest_constant"], "25");
    assert_eq!(
        s["stats"]["locations"],
        s["automaton"]["locations"]
            .as_array()
            .expect("locations")
            .len()
    );
}

#[test]
fn dot_is_a_digraph() {
    let o = marmot(&["translate", "-f", "G F[0,10] green", "--to", "dot"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let dot = stdout(&o);
    assert!(dot.starts_with("digraph tba {"), "{dot}");
    assert!(dot.trim_end().ends_with('}'));
    assert!(dot.contains("->"));
}

/// The `.tck` file's verdict by the independent zone-graph checker
/// `tck-zone`, which parses TChecker's format and rejects what it does not
/// define (docs/tck-zone.md).
fn tck_verdict(text: &str) -> tck_zone::Verdict {
    let labels = ["accepting".to_string(), "div".to_string()];
    tck_zone::check(text, &labels, 200_000)
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
        .verdict
}

#[test]
fn tck_export_is_checked_non_empty_or_empty_as_the_formula_is_satisfiable() {
    for f in ["G F[0,10] green", "F[1,inf) p", "G[0,120] !obs"] {
        let o = marmot(&["translate", "-f", f, "--to", "tck"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let tck = stdout(&o);
        assert_eq!(tck_verdict(&tck), tck_zone::Verdict::NonEmpty, "{f}");
        assert!(
            tck.contains("{labels:accepting}"),
            "{f}: no accepting location"
        );
    }
    for f in ["F[0,1] p && G !p", "G F[0,10] green && F[3,inf) G !green"] {
        let o = marmot(&["translate", "-f", f, "--to", "tck"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert_eq!(tck_verdict(&stdout(&o)), tck_zone::Verdict::Empty, "{f}");
    }
}

/// Every label of the documented check command (`-l accepting,div`) is
/// declared in the file, also for automata without accepting locations:
/// TChecker refuses unknown labels. Fails today: `mitl::tba::tck::to_tck`
/// writes `labels:accepting` only on accepting locations, and the
/// degeneralized automaton of `G F p && F G !p` has none (crates/mitl/src/tba
/// is outside this branch's boundaries; reported for a fix there, e.g. an
/// edgeless location `location:tba:unreached{labels:accepting}` when the set
/// is empty).
#[test]
fn tck_export_declares_every_label_of_its_check_command() {
    for f in [
        "G F p && F G !p",
        "F[0,1] p && G !p",
        "p && !p",
        "G F[0,10] green",
    ] {
        let o = marmot(&["translate", "-f", f, "--to", "tck"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let system = tck_zone::parse(&stdout(&o)).expect("parses");
        for label in ["accepting", "div"] {
            assert!(
                system
                    .processes
                    .iter()
                    .flat_map(|p| &p.locations)
                    .any(|l| l.labels.iter().any(|x| x == label)),
                "{f}: label `{label}` is declared by no location"
            );
        }
    }
}

#[test]
fn out_dir_holds_summary_and_automaton() {
    let dir = scratch("translate-out");
    let out = dir.join("obs");
    let o = marmot(&[
        "translate",
        "-f",
        "G[0,120] !obs",
        "--to",
        "tck",
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("JSON");
    assert_eq!(summary["stats"]["largest_constant"], "120");
    let tck = std::fs::read_to_string(out.join("automaton.tck")).expect("automaton");
    assert_eq!(tck_verdict(&tck), tck_zone::Verdict::NonEmpty);
}

#[test]
fn bad_formula_exits_2_with_a_located_message() {
    let err = bad(&["translate", "--formula", "F[2,1] p"]);
    assert!(err.contains("--formula"), "{err}");
    assert!(err.contains('^'), "{err}");
    let err = bad(&["translate", "--formula", "p U"]);
    assert!(err.contains('^'), "{err}");
}
