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

#[test]
fn every_plane_figure_has_one_scale_on_both_axes() {
    // The maps of the kinds that move in the plane: Chapter 4's tubes and
    // workspace, Chapter 6's cells, reachable set and runs, Section 7.4's
    // workspaces. Each axis's scale is read off its tick labels (the data
    // value written at a pixel position), not from the code that drew it.
    let runs = [
        (
            "scale-ch4",
            "scenarios/thesis/ch4-tube-nmpc.toml",
            &[
                "figures/fig4.8-workspace.svg",
                "figures/fig4.3-tube-agent-1.svg",
                "figures/fig4.3-tube-agent-2.svg",
                "figures/fig4.3-tube-agent-3.svg",
            ][..],
        ),
        (
            "scale-ch6",
            "scenarios/thesis/ch6-five-agents.toml",
            &[
                "figures/cells.svg",
                "figures/reachable.svg",
                "figures/runs.svg",
            ][..],
        ),
        (
            "scale-ch7",
            "scenarios/thesis/ch7-nexus.toml",
            &[
                "workspace.svg",
                "workspace-robot1.svg",
                "workspace-robot2.svg",
                "workspace-robot3.svg",
            ][..],
        ),
    ];
    for (name, scenario, planes) in runs {
        let (_, out) = run_into(name, scenario);
        // Every figure with axes named x and y is one of the maps listed.
        for path in svgs_under(&out) {
            let text = svg(&path);
            let rel = path
                .strip_prefix(&out)
                .expect("under out")
                .display()
                .to_string();
            let titled = |t: &str| texts(&text).iter().any(|l| l.content == t);
            if titled("x") && titled("y") {
                assert!(
                    planes.contains(&rel.as_str()),
                    "{scenario}: {rel} is a map not listed"
                );
            }
        }
        for plane in planes {
            let text = svg(&out.join(plane));
            let (sx, sy, span) = scales(&text);
            let what = format!("{scenario}: {plane}");
            assert!(sy < 0.0, "{what}: y grows upwards ({sy} px per unit)");
            let tolerance = 2.0 / span;
            assert!(
                (sx - sy.abs()).abs() <= tolerance * sx,
                "{what}: {sx:.3} px per unit on x, {:.3} on y",
                sy.abs()
            );
        }
    }
}

/// A `<text>` element: its anchor point, anchor, rotation, content.
struct Label {
    x: f64,
    y: f64,
    anchor: String,
    rotated: bool,
    content: String,
}

fn texts(svg: &str) -> Vec<Label> {
    svg.split("<text ")
        .skip(1)
        .filter_map(|t| {
            let (attributes, rest) = t.split_once('>')?;
            let content = rest.split("</text>").next()?.trim().to_string();
            let attribute = |name: &str| {
                attributes
                    .split(&format!(" {name}=\""))
                    .nth(1)
                    .or_else(|| attributes.strip_prefix(&format!("{name}=\"")))
                    .and_then(|v| v.split('"').next())
                    .map(String::from)
            };
            Some(Label {
                x: attribute("x")?.parse().ok()?,
                y: attribute("y")?.parse().ok()?,
                anchor: attribute("text-anchor").unwrap_or_default(),
                rotated: attribute("transform").is_some(),
                content,
            })
        })
        .collect()
}

/// Pixels per data unit along x and along y (negative: up), from the
/// outermost tick labels of the bottom row (centred numbers) and of the left
/// column (right-aligned numbers), and the smaller span in pixels between
/// them. The ticks must lie inside the view box.
fn scales(svg: &str) -> (f64, f64, f64) {
    let view: Vec<f64> = svg
        .split("viewBox=\"")
        .nth(1)
        .and_then(|v| v.split('"').next())
        .expect("a view box")
        .split_whitespace()
        .map(|v| v.parse().expect("number"))
        .collect();
    let labels = texts(svg);
    let numbers = |anchor: &str| -> Vec<(&Label, f64)> {
        labels
            .iter()
            .filter(|l| l.anchor == anchor && !l.rotated)
            .filter_map(|l| Some((l, l.content.parse::<f64>().ok()?)))
            .collect()
    };
    let bottom = numbers("middle")
        .iter()
        .map(|(l, _)| l.y)
        .fold(f64::NEG_INFINITY, f64::max);
    let left = numbers("end")
        .iter()
        .map(|(l, _)| l.x)
        .fold(f64::INFINITY, f64::min);
    let x_ticks: Vec<(f64, f64)> = numbers("middle")
        .into_iter()
        .filter(|(l, _)| l.y == bottom)
        .map(|(l, v)| (l.x, v))
        .collect();
    let y_ticks: Vec<(f64, f64)> = numbers("end")
        .into_iter()
        .filter(|(l, _)| l.x == left)
        .map(|(l, v)| (l.y, v))
        .collect();
    let slope = |ticks: &[(f64, f64)], axis: &str| {
        assert!(ticks.len() >= 2, "{axis}: {} tick labels", ticks.len());
        let (lo, hi) = (
            ticks
                .iter()
                .copied()
                .fold((f64::INFINITY, f64::INFINITY), |a, t| {
                    if t.1 < a.1 {
                        t
                    } else {
                        a
                    }
                }),
            ticks
                .iter()
                .copied()
                .fold((f64::NEG_INFINITY, f64::NEG_INFINITY), |a, t| {
                    if t.1 > a.1 {
                        t
                    } else {
                        a
                    }
                }),
        );
        for &(px, _) in ticks {
            let inside = if axis == "x" {
                view[0] <= px && px <= view[0] + view[2]
            } else {
                view[1] <= px && px <= view[1] + view[3]
            };
            assert!(inside, "{axis} tick at {px} outside the view box {view:?}");
        }
        ((hi.0 - lo.0) / (hi.1 - lo.1), (hi.0 - lo.0).abs())
    };
    let (sx, wx) = slope(&x_ticks, "x");
    let (sy, wy) = slope(&y_ticks, "y");
    (sx, sy, wx.min(wy))
}

fn svgs_under(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut pending = vec![dir.to_path_buf()];
    let mut out = Vec::new();
    while let Some(d) = pending.pop() {
        for e in std::fs::read_dir(&d).expect("dir") {
            let p = e.expect("entry").path();
            if p.is_dir() {
                pending.push(p);
            } else if p.extension().is_some_and(|x| x == "svg") {
                out.push(p);
            }
        }
    }
    out
}
