//! The `marmot` binary as a user runs it: exit codes, outputs, and error
//! messages that name the place and the reason.

mod common;

use common::{bad, json, marmot, marmot_with_input, root, scratch, stderr, stdout, write};

#[test]
fn default_scenario_runs_and_meets_the_thesis_verdicts() {
    let o = marmot(&["run"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("all checks passed"), "{}", stdout(&o));
    let o = marmot(&["run", "scenarios/thesis/ex5.1-collective-words.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("all as expected"), "{}", stdout(&o));
}

#[test]
fn thesis_scenarios_give_the_stated_verdicts() {
    for file in ["ex2.1-wts-runs.toml", "ex5.1-collective-words.toml"] {
        let path = format!("scenarios/thesis/{file}");
        let o = marmot(&["run", &path, "--format", "json"]);
        assert_eq!(o.status.code(), Some(0), "{file}: {}", stderr(&o));
        let s = json(&o);
        assert_eq!(s["counts"]["unexpected"], 0, "{file}");
        for check in s["checks"].as_array().expect("checks") {
            assert_ne!(check["as_expected"], false, "{file}: {check}");
        }
    }
}

#[test]
fn example_5_1_phi2_prime_holds_only_in_strict_semantics() {
    let o = marmot(&[
        "run",
        "scenarios/thesis/ex5.1-collective-words.toml",
        "--format",
        "json",
    ]);
    let s = json(&o);
    let verdicts: Vec<(String, String)> = s["checks"]
        .as_array()
        .expect("checks")
        .iter()
        .filter(|c| c["name"] == "phi2' on w2")
        .map(|c| {
            (
                c["semantics"].as_str().unwrap_or("").to_string(),
                c["verdict"].as_str().unwrap_or("").to_string(),
            )
        })
        .collect();
    assert_eq!(
        verdicts,
        [
            ("weak".to_string(), "violated".to_string()),
            ("strict".to_string(), "satisfied".to_string())
        ]
    );
}

#[test]
fn out_dir_holds_the_summary() {
    let dir = scratch("out_dir");
    let out = dir.join("results");
    let o = marmot(&[
        "run",
        "scenarios/thesis/ex2.1-wts-runs.toml",
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("JSON");
    assert_eq!(summary["kind"], "monitor");
    assert_eq!(summary["counts"]["verdicts"], 6);
}

#[test]
fn semantics_override_applies_to_every_check() {
    let o = marmot(&[
        "run",
        "scenarios/thesis/ex5.1-collective-words.toml",
        "--semantics",
        "weak",
        "--format",
        "json",
    ]);
    let s = json(&o);
    let checks = s["checks"].as_array().expect("checks");
    assert_eq!(checks.len(), 5);
    assert!(checks.iter().all(|c| c["semantics"] == "weak"));
}

const W2: &str = r#"{"prefix": [{"time": 0}], "cycle": [{"time": 2}, {"props": ["red"], "time": "5/2"}], "period": 2.5}"#;

#[test]
fn check_exit_codes_follow_the_verdict() {
    let dir = scratch("check_exit");
    let w2 = write(&dir, "w2.json", W2);
    let f = "G (red -> G[0,2] !red)";
    let weak = marmot(&["check", "--formula", f, "--word", &w2]);
    assert_eq!(weak.status.code(), Some(1), "{}", stderr(&weak));
    assert!(stdout(&weak).starts_with("violated"));
    let strict = marmot(&[
        "check",
        "--formula",
        f,
        "--word",
        &w2,
        "--semantics",
        "strict",
        "--format",
        "json",
    ]);
    assert_eq!(strict.status.code(), Some(0));
    assert_eq!(json(&strict)["verdict"], "satisfied");
    let finite = write(
        &dir,
        "trace.json",
        r#"{"prefix": [{"props": ["p"], "time": 0}]}"#,
    );
    let o = marmot(&["check", "--formula", "G[0,10] p", "--word", &finite]);
    assert_eq!(o.status.code(), Some(3), "{}", stdout(&o));
    assert!(stdout(&o).starts_with("inconclusive"));
}

#[test]
fn check_reads_words_in_toml_and_from_stdin() {
    let dir = scratch("check_toml");
    let w = write(
        &dir,
        "w.toml",
        "cycle = [{ props = [\"green\"], time = 0 }, { time = 1 }]\nperiod = 3\n",
    );
    let o = marmot(&["check", "-f", "F[2,5] green", "--word", &w]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = marmot_with_input(&["check", "-f", "F[2,5] red", "--word", "-"], Some(W2));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn check_runs_of_a_wts_named_or_inline() {
    let dir = scratch("check_wts");
    let wts = write(
        &dir,
        "t.toml",
        r#"initial = ["s0"]
states = { s0 = ["green"], s1 = [], s2 = [] }
transitions = [
    { from = "s0", to = "s1", weight = 1.0 },
    { from = "s1", to = "s2", weight = 1.5 },
    { from = "s1", to = "s0", weight = 2.0 },
    { from = "s2", to = "s1", weight = 0.5 },
]
runs.r1 = { cycle = ["s0", "s1"] }
"#,
    );
    let o = marmot(&["check", "-f", "F[2,5] green", "--wts", &wts, "--run", "r1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = marmot(&[
        "check",
        "-f",
        "G[0,5] green",
        "--wts",
        &wts,
        "--run",
        "(s0 s1 s2 s1)",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let o = marmot(&["check", "-f", "true", "--wts", &wts, "--run", "s0 (s2)"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("no transition s0 -> s2"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn batch_answers_every_line_in_order() {
    let lines = [
        format!(r#"{{"formula": "G (red -> G[0,2] !red)", "word": {W2}}}"#),
        format!(r#"{{"formula": "G (red -> G[0,2] !red)", "word": {W2}, "semantics": "strict"}}"#),
        String::new(),
        format!(r#"{{"formula": "G (red -> ", "word": {W2}}}"#),
        r#"{"formula": "p", "word": {"prefix": []}}"#.to_string(),
        "not json".to_string(),
        r#"{"formula": "p", "word": {"prefix": [{"props": ["p"], "time": 0}]}}"#.to_string(),
    ]
    .join("\n");
    let o = marmot_with_input(&["check", "--batch", "-"], Some(&lines));
    assert_eq!(o.status.code(), Some(2), "bad lines: {}", stderr(&o));
    let out: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).expect("JSON line"))
        .collect();
    assert_eq!(out.len(), 6);
    assert_eq!(out[0]["verdict"], "violated");
    assert_eq!(out[1]["verdict"], "satisfied");
    assert!(out[2]["error"]
        .as_str()
        .is_some_and(|e| e.starts_with("line 4: formula")));
    assert!(out[3]["error"]
        .as_str()
        .is_some_and(|e| e.contains("at least one letter")));
    assert!(out[4]["error"].is_string());
    assert_eq!(out[5]["verdict"], "satisfied");
}

const SAT: &str = r#""formula": "F p", "word": {"prefix": [{"props": ["p"], "time": 0}]}"#;
const VIOLATED: &str =
    r#""formula": "G p", "word": {"prefix": [{"time": 0}], "cycle": [{"time": 1}], "period": 1}"#;
const OPEN: &str = r#""formula": "F[5,6] p", "word": {"prefix": [{"time": 0}]}"#;

#[test]
fn batch_exits_with_the_worst_answer_of_its_lines() {
    let cases = [
        (vec![SAT, SAT], 0),
        (vec![SAT, OPEN], 3),
        (vec![OPEN, VIOLATED, SAT], 1),
        (
            vec![VIOLATED, r#""formula": "(", "word": {"prefix": []}"#],
            2,
        ),
    ];
    for (lines, code) in cases {
        let input: Vec<String> = lines.iter().map(|l| format!("{{{l}}}")).collect();
        let o = marmot_with_input(&["check", "--batch", "-"], Some(&input.join("\n")));
        assert_eq!(o.status.code(), Some(code), "{lines:?}: {}", stdout(&o));
        assert_eq!(stdout(&o).lines().count(), lines.len());
    }
}

#[test]
fn batch_echoes_each_line_id_in_json_and_in_text() {
    let input = [
        format!(r#"{{"id": "run-7", {SAT}}}"#),
        format!(r#"{{{VIOLATED}, "id": 42}}"#),
        format!(r#"{{{OPEN}}}"#),
        r#"{"id": "broken", "formula": "p"}"#.to_string(),
    ]
    .join("\n");
    let o = marmot_with_input(&["check", "--batch", "-"], Some(&input));
    let out: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).expect("JSON line"))
        .collect();
    assert_eq!(
        out[0],
        serde_json::json!({"id": "run-7", "verdict": "satisfied"})
    );
    assert_eq!(out[1], serde_json::json!({"id": 42, "verdict": "violated"}));
    assert_eq!(out[2], serde_json::json!({"verdict": "inconclusive"}));
    assert_eq!(out[3]["id"], "broken");
    assert!(
        out[3]["error"]
            .as_str()
            .is_some_and(|e| e.starts_with("line 4: missing field `word`")),
        "{}",
        out[3]
    );
    let o = marmot_with_input(&["check", "--batch", "-", "--format", "text"], Some(&input));
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[..3],
        ["run-7: satisfied", "42: violated", "line 3: inconclusive"]
    );
    assert!(
        lines[3].starts_with("broken: error: line 4: missing field `word`"),
        "{text}"
    );
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn formula_command_prints_canonical_and_nnf() {
    let o = marmot(&["formula", "□ (p → ◇[0,5] q)", "--nnf", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = json(&o);
    assert_eq!(s["formula"], "G (p -> F[0,5] q)");
    assert_eq!(s["nnf"], "G (!p || F[0,5] q)");
}

#[test]
fn scenario_errors_name_file_line_and_column() {
    let dir = scratch("scenario_errors");
    let base = "kind = \"monitor\"\n[words.w]\nprefix = [{ time = 0 }]\n";
    let unknown_key = write(
        &dir,
        "unknown_key.toml",
        &format!("{base}[[checks]]\nformula = \"p\"\nword = \"w\"\nexpct = \"satisfied\"\n"),
    );
    let e = bad(&["run", &unknown_key]);
    assert!(
        e.contains("unknown_key.toml:7:1: unknown field `expct`"),
        "{e}"
    );

    let bad_formula = write(
        &dir,
        "bad_formula.toml",
        &format!("{base}[[checks]]\nformula = \"G [2,2] p\"\nword = \"w\"\n"),
    );
    let e = bad(&["run", &bad_formula]);
    assert!(
        e.contains("bad_formula.toml:5:14: formula of check 1:"),
        "{e}"
    );
    assert!(e.contains("punctual"), "{e}");

    let bad_word = write(
        &dir,
        "bad_word.toml",
        "kind = \"monitor\"\n[words.w]\nprefix = [{ time = 1 }, { time = 1 }]\n[[checks]]\nformula = \"p\"\nword = \"w\"\n",
    );
    let e = bad(&["run", &bad_word]);
    // Located at the word's table, `[words.w]`.
    assert!(
        e.contains("bad_word.toml:2:1: prefix letter 1: time 1 is not after"),
        "{e}"
    );

    let unknown_kind = write(&dir, "kind.toml", "kind = \"teleport\"\n");
    let e = bad(&["run", &unknown_kind]);
    assert!(
        e.contains("kind.toml:1:8: unknown scenario kind `teleport`"),
        "{e}"
    );

    let no_kind = write(&dir, "nokind.toml", "name = \"x\"\n");
    assert!(bad(&["run", &no_kind]).contains("missing `kind"));

    let missing_word = write(
        &dir,
        "missing.toml",
        &format!("{base}[[checks]]\nformula = \"p\"\nword = \"v\"\n"),
    );
    assert!(bad(&["run", &missing_word]).contains("no word `v`"));

    let word_file = write(
        &dir,
        "relative.toml",
        "kind = \"monitor\"\nwords.w = \"sub/w.json\"\n[[checks]]\nformula = \"p\"\nword = \"w\"\nexpect = \"satisfied\"\n",
    );
    std::fs::create_dir_all(dir.join("sub")).expect("subdir");
    write(
        &dir.join("sub"),
        "w.json",
        r#"{"prefix": [{"props": ["p"], "time": 0}]}"#,
    );
    let o = marmot(&["run", &word_file]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "relative paths resolve against the file: {}",
        stderr(&o)
    );

    write(&dir.join("sub"), "w.json", "{\"prefix\": [{\"time\": 0,}]}");
    let e = bad(&["run", &word_file]);
    assert!(e.contains("sub/w.json:1:"), "{e}");
}

#[test]
fn command_line_errors_are_usage_errors() {
    let e = bad(&["check", "--formula", "p U", "--word", "x.json"]);
    assert!(e.contains("--formula"), "{e}");
    bad(&["check", "--formula", "p"]);
    bad(&["run", "does/not/exist.toml"]);
    bad(&["frobnicate"]);
    let dir = scratch("garbage");
    let garbage = dir.join("garbage.toml");
    std::fs::write(&garbage, [0xffu8, 0x00, 0x13, b'[', b'[']).expect("write");
    bad(&["run", garbage.to_str().expect("utf-8")]);
}

#[test]
fn exploding_normal_forms_are_refused() {
    let chain = (0..40)
        .map(|i| format!("p{i}"))
        .collect::<Vec<_>>()
        .join(" <-> ");
    let e = bad(&["formula", &chain, "--nnf"]);
    assert!(e.contains("negation normal form would have"), "{e}");
    assert!(e.contains("--max-nnf-nodes raises it"), "{e}");
    let small = "(p <-> q) <-> r";
    let e = bad(&["formula", small, "--nnf", "--max-nnf-nodes", "5"]);
    assert!(e.contains("the limit is 5"), "{e}");
    let o = marmot(&["formula", small, "--nnf", "--max-nnf-nodes", "100"]);
    assert_eq!(o.status.code(), Some(0), "raised");
    let o = marmot(&["formula", &chain]);
    assert_eq!(o.status.code(), Some(0), "without --nnf the chain is fine");
}

#[test]
fn the_collective_word_has_a_position_limit() {
    let words = root().join("examples/plan-words.json");
    let words = words.to_str().expect("utf-8");
    let e = bad(&["collective", "--words", words, "--max-positions", "2"]);
    assert!(e.contains("more than 2 positions"), "{e}");
    assert!(e.contains("--max-positions raises the limit"), "{e}");
    let o = marmot(&["collective", "--words", words]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn batch_writes_no_output_directory() {
    let e = bad(&["check", "--batch", "-", "--out", "somewhere"]);
    assert!(e.contains("cannot be used with"), "{e}");
}

#[test]
fn a_reader_closing_the_pipe_early_is_not_an_error() {
    let dir = scratch("closed_pipe");
    let line = r#"{"formula": "p", "word": {"prefix": [{"props": ["p"], "time": 0}]}}"#;
    let input = write(&dir, "lines.jsonl", &format!("{line}\n").repeat(20_000));
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_marmot"))
        .args(["check", "--batch", &input])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("marmot starts");
    drop(child.stdout.take());
    let o = child.wait_with_output().expect("marmot finishes");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"));
}
