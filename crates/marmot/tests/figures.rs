//! The figures `--out DIR` receives: the monitor kind's timelines, one per
//! word or run checked, and `marmot check`'s `word.svg`.

mod common;

use std::path::Path;

use common::{marmot, run_into, scratch, stderr};

fn svg(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(text.starts_with("<svg"), "{}", path.display());
    assert!(text.trim_end().ends_with("</svg>"), "{}", path.display());
    assert!(!text.contains("NaN"), "{}", path.display());
    text
}

#[test]
fn monitor_scenario_writes_a_timeline_per_word() {
    let (_, out) = run_into(
        "figures-ex5.1",
        "scenarios/thesis/ex5.1-collective-words.toml",
    );
    assert!(out.join("summary.json").is_file());
    let w1 = svg(&out.join("figures/word-w1.svg"));
    assert!(
        w1.contains("word w1") && w1.contains("continues periodically") && w1.contains("green")
    );
    let w2 = svg(&out.join("figures/word-w2.svg"));
    assert!(
        w2.contains("red") && !w2.contains("green"),
        "only the atoms checked on w2"
    );
    let wg = svg(&out.join("figures/word-wG.svg"));
    assert!(wg.contains("green") && wg.contains("red"));
    let figures = std::fs::read_dir(out.join("figures"))
        .expect("figures/")
        .count();
    assert_eq!(figures, 3, "one per word checked");
}

#[test]
fn wts_runs_get_their_timelines_too() {
    let (_, out) = run_into("figures-ex2.1", "scenarios/thesis/ex2.1-wts-runs.toml");
    let names: Vec<String> = std::fs::read_dir(out.join("figures"))
        .expect("figures/")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        !names.is_empty()
            && names
                .iter()
                .all(|n| n.starts_with("run-") && n.ends_with(".svg")),
        "{names:?}"
    );
}

#[test]
fn check_writes_the_word_timeline() {
    let out = scratch("figures-check");
    let out_arg = out.display().to_string();
    std::fs::create_dir_all(&out).expect("scratch");
    let word = out.join("w.json");
    std::fs::write(
        &word,
        r#"{"prefix": [{"props": ["a"], "time": 0}, {"props": ["b"], "time": 1.5}, {"time": 3}]}"#,
    )
    .expect("word");
    let word_arg = word.display().to_string();
    let o = marmot(&[
        "check",
        "--formula",
        "a U[0,2] b",
        "--word",
        &word_arg,
        "--out",
        &out_arg,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = svg(&out.join("word.svg"));
    assert!(
        text.contains("a U[0,2] b") && text.contains("finite word"),
        "{text}"
    );
}
