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

/// Every line of a `.tck` file is a comment or one of the declarations the
/// TChecker file format defines (as documented in `mitl::tba::tck`), with
/// identifiers, integer constants and the attribute syntax `{key:value : …}`.
fn check_tck_syntax(text: &str) {
    let ident = |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    let mut declared = std::collections::HashSet::new();
    let mut processes = std::collections::HashSet::new();
    for line in text.lines() {
        if line.starts_with('#') || line.is_empty() {
            continue;
        }
        let (head, attrs) = match line.find('{') {
            Some(i) => {
                assert!(line.ends_with('}'), "unclosed attributes: {line}");
                (&line[..i], &line[i + 1..line.len() - 1])
            }
            None => (line, ""),
        };
        for attr in attrs.split(" : ").filter(|a| !a.is_empty()) {
            let (key, value) = attr
                .split_once(':')
                .unwrap_or_else(|| panic!("attribute without `:`: {line}"));
            match key {
                "initial" => assert_eq!(value, "", "{line}"),
                "labels" => assert!(value.split(',').all(ident), "{line}"),
                "provided" => {
                    for c in value.split("&&") {
                        let op = ["<=", ">=", "<", ">"]
                            .into_iter()
                            .find(|op| c.contains(op))
                            .unwrap_or_else(|| panic!("no comparison: {line}"));
                        let (clock, k) = c.split_once(op).expect("split");
                        assert!(
                            declared.contains(&format!("clock:{clock}")),
                            "undeclared clock {clock}: {line}"
                        );
                        assert!(k.parse::<i64>().is_ok(), "constant not an integer: {line}");
                    }
                }
                "do" => {
                    for r in value.split(';') {
                        let (clock, v) = r
                            .split_once('=')
                            .unwrap_or_else(|| panic!("bad reset: {line}"));
                        assert!(
                            declared.contains(&format!("clock:{clock}")) && v == "0",
                            "{line}"
                        );
                    }
                }
                _ => panic!("unknown attribute `{key}`: {line}"),
            }
        }
        let parts: Vec<&str> = head.split(':').collect();
        match parts.as_slice() {
            ["system", name] | ["event", name] => {
                assert!(ident(name), "{line}");
                declared.insert(format!("{}:{name}", parts[0]));
            }
            ["clock", "1", name] => {
                assert!(ident(name), "{line}");
                declared.insert(format!("clock:{name}"));
            }
            ["process", name] => {
                assert!(ident(name), "{line}");
                processes.insert(name.to_string());
            }
            ["location", p, name] => {
                assert!(processes.contains(*p) && ident(name), "{line}");
                declared.insert(format!("location:{p}:{name}"));
            }
            ["edge", p, from, to, event] => {
                for l in [from, to] {
                    assert!(
                        declared.contains(&format!("location:{p}:{l}")),
                        "undeclared location {l}: {line}"
                    );
                }
                assert!(
                    declared.contains(&format!("event:{event}")),
                    "undeclared event: {line}"
                );
            }
            _ => panic!("not a TChecker declaration: {line}"),
        }
    }
    assert!(text.lines().any(|l| l.starts_with("system:")));
}

#[test]
fn tck_is_well_formed_with_divergence_and_acceptance() {
    for f in ["G F[0,10] green", "F[1,inf) p", "G[0,120] !obs"] {
        let o = marmot(&["translate", "-f", f, "--to", "tck"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let tck = stdout(&o);
        check_tck_syntax(&tck);
        assert!(tck.contains("location:div:div1{labels:div}"), "{tck}");
        assert!(
            tck.contains("edge:div:div0:div1:div_tick{provided:div_z>="),
            "{tck}"
        );
        assert!(
            tck.contains("{labels:accepting}"),
            "{f}: no accepting location"
        );
        assert!(tck.contains("location:tba:tba_init{initial:}"));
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
    check_tck_syntax(&tck);
}

#[test]
fn bad_formula_exits_2_with_a_located_message() {
    let err = bad(&["translate", "--formula", "F[2,1] p"]);
    assert!(err.contains("--formula"), "{err}");
    assert!(err.contains('^'), "{err}");
    let err = bad(&["translate", "--formula", "p U"]);
    assert!(err.contains('^'), "{err}");
}
