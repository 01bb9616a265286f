//! The figures `--out DIR` receives: the monitor kind's timelines, one per
//! word or run checked, `marmot check`'s `word.svg`, and the tube-nmpc
//! workspace map at one scale on both axes.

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

/// The `points` of every `<polyline>` of `svg` with at least `min` points.
fn polylines(svg: &str, min: usize) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|p| p.split("points=\"").nth(1)?.split('"').next())
        .map(|points| {
            points
                .split_whitespace()
                .filter_map(|xy| {
                    let (x, y) = xy.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect::<Vec<(f64, f64)>>()
        })
        .filter(|p| p.len() >= min)
        .collect()
}

#[test]
fn the_tube_nmpc_workspace_draws_bodies_as_circles() {
    // Fig. 4.8: the ball of each agent's body at start and target, drawn as
    // closed polylines; at one scale on both axes they are as wide as high.
    let (_, out) = run_into("figures-ch4", "scenarios/thesis/ch4-tube-nmpc.toml");
    let text = svg(&out.join("figures/fig4.8-workspace.svg"));
    let circles: Vec<_> = polylines(&text, 40)
        .into_iter()
        .filter(|p| p.first() == p.last())
        .collect();
    assert_eq!(circles.len(), 6, "start and target of three agents");
    for c in &circles {
        let extent = |f: fn(&(f64, f64)) -> f64| {
            let v = c.iter().map(f);
            v.clone().fold(f64::NEG_INFINITY, f64::max) - v.fold(f64::INFINITY, f64::min)
        };
        let (w, h) = (extent(|p| p.0), extent(|p| p.1));
        assert!(w > 20.0 && (w - h).abs() <= 2.0, "{w} × {h} px");
    }
    // One colour per agent: its path, its start and target share it.
    let colours: std::collections::BTreeSet<&str> = text
        .split("<polyline")
        .skip(1)
        .filter_map(|p| p.split("stroke=\"").nth(1)?.split('"').next())
        .filter(|c| *c != "#000000" && *c != "#C8C8C8")
        .collect();
    assert_eq!(colours.len(), 3, "{colours:?}");
}
