//! `index.html` in a real browser: Debian's Chromium, headless, driven over
//! the DevTools protocol on loopback. The test writes the Section 7.4
//! report, loads the page, requires no console error or uncaught
//! exception, moves the time slider to its end with the keyboard as a user
//! would, and takes a screenshot of the map. It then checks
//!
//! * each robot's marker, in its colour of the maps, where the trajectory
//!   CSV (not the page's data) puts the robot at the last sample, mapped
//!   through the map's on-screen box at one scale on both axes;
//! * the screenshot against a golden one, both averaged over coarse cells
//!   so that fonts and anti-aliasing do not matter
//!   (`tests/golden/report-ch7-map.png`; `MARMOT_UPDATE_GOLDEN=1` rewrites it).
//!
//! The pages of the other kinds that move robots (tube-nmpc, formation,
//! coupled-abstraction; their shortest shipped scenario each) are loaded
//! too: at the first frame, after the slider moved to the middle and after
//! End, each robot's marker, ball and tube are where the run's CSV trace
//! (read here) puts its position and nominal state at the shown time, with
//! the body radius of the scenario and the tube radius of summary.json.
//!
//! Without Chromium the tests are skipped with the reason printed; under
//! `CI=true` it fails instead (`.ci/run` installs Chromium).
//!
//! Without a browser, every command and a quick scenario of every kind is
//! checked to write a page with its verdict, every SVG it wrote inline,
//! and, for kinds that move robots, an animation of at most 400 frames.

mod common;

use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use base64::Engine;
use serde_json::{json, Value};
use tungstenite::{Message, WebSocket};

use common::csv::Table;
use common::{marmot, scratch, stderr, write};

/// Every wait on the browser ends after this.
const TIMEOUT: Duration = Duration::from_secs(60);
/// The golden comparison's cells per side: coarse enough that text does not count.
const CELLS: (usize, usize) = (32, 24);
/// The largest mean difference of a cell's channel from the golden one, out of 255.
const MEAN_TOLERANCE: f64 = 6.0;
/// The largest difference of any one cell's channel.
const CELL_TOLERANCE: f64 = 60.0;
/// Robots 1-3's colours on the maps: the first three of Tableau's palette.
const ROBOT_COLOURS: [[u8; 3]; 3] = [[31, 119, 180], [255, 127, 14], [44, 160, 44]];

#[test]
fn the_report_renders_and_animates_in_chromium() {
    let Some(chromium) = chromium_or_skip() else {
        return;
    };
    let dir = scratch("report-browser");
    let out = dir.join("out");
    let o = marmot(&["run", "--out", &out.display().to_string()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let last = last_positions(&out.join("trajectories.csv"));

    let browser = Browser::start(&chromium, &dir.join("profile"));
    let mut page = browser.page();
    let url = format!("file://{}", out.join("index.html").display());
    page.call("Page.navigate", json!({ "url": url }));
    page.wait_for("Page.loadEventFired");

    let time_before = page.eval("document.getElementById('time').textContent");
    page.press_end_on_slider();
    let time_after = page.eval("document.getElementById('time').textContent");
    let t_end = last.0;
    assert_ne!(time_before, time_after, "the slider moved");
    assert_eq!(
        time_after.as_str(),
        Some(format!("t = {t_end:.2} s").as_str())
    );

    let map = page.eval(
        "(() => { const m = document.getElementById('map'); m.scrollIntoView(); \
         const r = m.getBoundingClientRect(); const v = m.viewBox.baseVal; \
         return [r.left + scrollX, r.top + scrollY, r.width, r.height, v.x, v.y, v.width, v.height]; })()",
    );
    let m: Vec<f64> = map
        .as_array()
        .expect("the map's box")
        .iter()
        .map(|v| v.as_f64().expect("number"))
        .collect();
    let shot = page.call(
        "Page.captureScreenshot",
        json!({"format": "png", "captureBeyondViewport": true,
               "clip": {"x": m[0], "y": m[1], "width": m[2], "height": m[3], "scale": 1}}),
    );
    let png = base64::engine::general_purpose::STANDARD
        .decode(shot["data"].as_str().expect("screenshot data"))
        .expect("base64");
    std::fs::write(dir.join("map.png"), &png).expect("keep the screenshot");
    let image = Image::decode(&png);
    page.assert_no_errors();

    // One scale on both axes, centred: preserveAspectRatio="xMidYMid meet".
    let (w, h, vx, vy, vw, vh) = (m[2], m[3], m[4], m[5], m[6], m[7]);
    let scale = (w / vw).min(h / vh);
    let (ox, oy) = ((w - vw * scale) / 2.0, (h - vh * scale) / 2.0);
    for (k, &(x, y)) in last.1.iter().enumerate() {
        let px = ox + (x - vx) * scale;
        let py = oy + (vy + vh - y) * scale;
        let seen = image.pixel(px as usize, py as usize);
        let want = ROBOT_COLOURS[k];
        let far = seen
            .iter()
            .zip(want)
            .any(|(&s, w)| (f64::from(s) - f64::from(w)).abs() > 30.0);
        assert!(
            !far,
            "robot {} at ({x:.3}, {y:.3}) -> pixel ({px:.0}, {py:.0}) is {seen:?}, not {want:?}",
            k + 1
        );
    }
    compare_with_golden(&image.cells(CELLS), &dir);

    // Each robot's predicted trajectory is drawn: at a mid-run instant, a
    // dashed polyline of the DFHOCP's N + 1 = 21 positions per robot.
    page.seek(1.0 / 3.0);
    let predicted = page.eval(PREDICTED);
    assert_eq!(
        predicted,
        json!([21, 21, 21]),
        "predicted trajectories drawn"
    );

    // With tubes, each robot's tube around its nominal position.
    let tubed = dir.join("tube");
    let o = marmot(&[
        "run",
        "scenarios/navigation-tube.toml",
        "--out",
        &tubed.display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let url = format!("file://{}", tubed.join("index.html").display());
    page.call("Page.navigate", json!({ "url": url }));
    page.wait_for("Page.loadEventFired");
    let tubes = page.eval(
        "[...document.querySelectorAll('#map circle[stroke-dasharray=\"4 3\"]')] \
         .map(c => [Number(c.getAttribute('r')), Number(c.getAttribute('cx'))]) \
         .filter(([r, x]) => r > 0 && Number.isFinite(x)).length",
    );
    assert_eq!(tubes, json!(2), "a tube per robot");
    assert_eq!(page.eval(PREDICTED), json!([21, 21]));
    page.assert_no_errors();
}

#[test]
fn formula_verdicts_are_marked_letter_by_letter_in_chromium() {
    let Some(chromium) = chromium_or_skip() else {
        return;
    };
    let dir = scratch("report-words");
    let finite =
        r#"{"prefix": [{"props": ["a"], "time": 0}, {"props": ["b"], "time": 1.5}, {"time": 3}]}"#;
    let lasso = r#"{"prefix": [{"props": ["a"], "time": 0}], "cycle": [{"props": ["b"], "time": 1}], "period": 2}"#;
    let browser = Browser::start(&chromium, &dir.join("profile"));
    let mut page = browser.page();
    let mut open = |name: &str, args: &[&str]| {
        let out = dir.join(name);
        let mut all = args.to_vec();
        let out_arg = out.display().to_string();
        all.extend(["--out", &out_arg]);
        let o = marmot(&all);
        assert!(o.status.code() != Some(2), "{name}: {}", stderr(&o));
        let url = format!("file://{}", out.join("index.html").display());
        page.call("Page.navigate", json!({ "url": url }));
        page.wait_for("Page.loadEventFired");
        let rows = shown_words(&mut page);
        check_time_axis(&mut page, &rows, name);
        page.assert_no_errors();
        let summary: Value = serde_json::from_str(
            &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
        )
        .expect("summary JSON");
        (rows, summary)
    };

    // `marmot check`: every letter of a finite word; a lasso unrolled over
    // three periods of its cycle (its one formula's bound, 3, is inside them).
    for (name, text, formula, letters) in [
        ("finite", finite, "a U[0,2] b", 3),
        ("lasso", lasso, "G F[0,3] b", 1 + 3),
    ] {
        let word = write(&dir, &format!("{name}.json"), text);
        let (rows, summary) = open(name, &["check", "--formula", formula, "--word", &word]);
        assert_eq!(rows.len(), 1, "{name}: one word");
        let verdict = summary["verdict"].as_str().expect("verdict");
        assert!(
            rows[0]
                .label
                .contains(&format!("{formula} — {verdict} (weak)")),
            "{name}: {}",
            rows[0].label
        );
        let want = unrolled(&serde_json::from_str(text).expect("word"), letters);
        assert_eq!(rows[0].marks(), want, "{name}: a mark per letter");
    }

    // The monitor kind: a row per check and semantics, with the verdict of
    // summary.json; the marks are the runs' letters as the scenario's
    // comments give them, r1 = (s0,0)(s1,1)(s0,3)... and
    // r2 = (s0,0)(s1,1)(s2,2.5)(s1,3)(s0,5)..., over three cycles.
    let r1 = json!({"cycle": [{"props": ["green"], "time": 0}, {"time": 1}], "period": 3});
    let r2 = json!({"cycle": [{"props": ["green"], "time": 0}, {"time": 1}, {"time": 2.5}, {"time": 3}], "period": 5});
    let (rows, summary) = open("monitor", &["run", "scenarios/thesis/ex2.1-wts-runs.toml"]);
    let checks = summary["checks"].as_array().expect("checks");
    assert_eq!(rows.len(), checks.len(), "a row per verdict");
    assert_eq!(rows.len(), 6, "three checks, two semantics");
    for (row, check) in rows.iter().zip(checks) {
        let verdict = format!(
            "{} — {} ({})",
            check["formula"].as_str().expect("formula"),
            check["verdict"].as_str().expect("verdict"),
            check["semantics"].as_str().expect("semantics")
        );
        assert!(
            row.label.contains(&verdict),
            "{} lacks {verdict}",
            row.label
        );
        let run = if row.label.contains("run r1") {
            &r1
        } else {
            &r2
        };
        let cycle = run["cycle"].as_array().map_or(0, Vec::len);
        assert_eq!(row.marks(), unrolled(run, 3 * cycle), "{}", row.label);
    }

    // The timed-plan kind: each agent's planned word and the collective
    // word, as summary.json writes them, over at least three cycles.
    let (rows, summary) = open(
        "timed-plan",
        &["run", "scenarios/thesis/ex5.1-timed-plan.toml"],
    );
    let words = [
        &summary["words"]["agent1"],
        &summary["words"]["agent2"],
        &summary["team_word"],
    ];
    assert_eq!(rows.len(), words.len(), "two agents and the team");
    for (row, word) in rows.iter().zip(words) {
        assert!(row.label.contains("— satisfied (strict)"), "{}", row.label);
        let len = |k: &str| word[k].as_array().map_or(0, Vec::len);
        let marks = row.marks();
        assert!(
            marks.len() >= len("prefix") + 3 * len("cycle"),
            "{}: {}",
            row.label,
            marks.len()
        );
        assert_eq!(marks, unrolled(word, marks.len()), "{}", row.label);
    }
}

/// A kind that moves robots, as its shortest shipped scenario and its CSV
/// trace give it: `{}` in a file or column name is the robot's number.
struct Moving {
    scenario: &'static str,
    /// The trace holding the positions, under `--out`.
    file: &'static str,
    /// The position's columns.
    position: [&'static str; 2],
    /// The nominal position's columns (the tube's centre), for tubes.
    nominal: Option<[&'static str; 2]>,
    /// The scenario's key `[team] KEY` of the robots' body radius, for balls.
    body: Option<&'static str>,
}

const MOVING: [Moving; 3] = [
    Moving {
        scenario: "scenarios/thesis/ch4-tube-nmpc.toml",
        file: "traces/agent-{}.csv",
        position: ["x1", "x2"],
        nominal: Some(["xbar1", "xbar2"]),
        body: Some("body_radius"),
    },
    Moving {
        scenario: "scenarios/thesis/ch3-formation.toml",
        file: "agents.csv",
        position: ["x_{}", "y_{}"],
        nominal: None,
        body: Some("radius"),
    },
    Moving {
        scenario: "scenarios/thesis/ch6-five-agents.toml",
        file: "traces/closed_loop.csv",
        position: ["x{}_1", "x{}_2"],
        nominal: None,
        body: None,
    },
];

#[test]
fn every_moving_kind_animates_its_traces_in_chromium() {
    let Some(chromium) = chromium_or_skip() else {
        return;
    };
    let dir = scratch("report-moving");
    let browser = Browser::start(&chromium, &dir.join("profile"));
    let mut page = browser.page();
    for (k, kind) in MOVING.iter().enumerate() {
        let out = dir.join(k.to_string());
        let o = marmot(&[
            "run",
            kind.scenario,
            "--quiet",
            "--out",
            &out.display().to_string(),
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}: {}",
            kind.scenario,
            stderr(&o)
        );
        let url = format!("file://{}", out.join("index.html").display());
        page.call("Page.navigate", json!({ "url": url }));
        page.wait_for("Page.loadEventFired");
        let first = shown_map(&mut page);
        let robots = first.marks.len();
        assert!(robots >= 3, "{}: {robots} robots", kind.scenario);
        let traces: Vec<Table> = (1..=robots)
            .map(|r| Table::read(&out.join(kind.file.replace("{}", &r.to_string()))))
            .collect();
        assert!(traces.iter().all(|t| t.header[0] == "t"), "time first");
        kind.check(&out, &traces, &first);
        page.seek(0.5);
        let middle = shown_map(&mut page);
        assert_ne!(
            first.time, middle.time,
            "{}: the slider moved",
            kind.scenario
        );
        assert!(
            first.marks.iter().zip(&middle.marks).any(|(a, b)| a != b),
            "{}: the robots moved",
            kind.scenario
        );
        kind.check(&out, &traces, &middle);
        page.press_end_on_slider();
        let last = shown_map(&mut page);
        let t_end = traces[0].rows.last().expect("samples")[0];
        assert!(
            (last.seconds() - t_end).abs() <= last.resolution(),
            "{}: {} at the end, the trace ends at {t_end}",
            kind.scenario,
            last.time
        );
        kind.check(&out, &traces, &last);
        page.assert_no_errors();
    }
}

impl Moving {
    /// The map's robots, balls and tubes at the shown time are where the
    /// traces put them (in the trace's row at that time), of the radii the
    /// scenario and summary.json give.
    fn check(&self, out: &Path, traces: &[Table], map: &ShownMap) {
        let what = format!("{} at {}", self.scenario, map.time);
        let robot = |name: &str, r: usize| name.replace("{}", &(r + 1).to_string());
        let at = |r: usize, columns: [&str; 2]| {
            let trace = &traces[r];
            let row = trace.row_at(map.seconds(), map.resolution(), &what);
            columns.map(|c| row[trace.column(&robot(c, r))])
        };
        let close = |a: [f64; 2], b: [f64; 2]| {
            (a[0] - b[0]).abs() <= 1e-9 * a[0].abs().max(1.0)
                && (a[1] - b[1]).abs() <= 1e-9 * a[1].abs().max(1.0)
        };
        for (r, mark) in map.marks.iter().enumerate() {
            let want = at(r, self.position);
            let seen = map.plane(*mark);
            assert!(
                close(seen, want),
                "{what}: robot {} at {seen:?}, trace {want:?}",
                r + 1
            );
        }
        let toml: toml::Table = toml::from_str(
            &std::fs::read_to_string(common::root().join(self.scenario)).expect("scenario"),
        )
        .expect("TOML");
        let body = self
            .body
            .map(|key| toml["team"][key].as_float().expect(key));
        let balls = body.map_or(0, |_| map.marks.len());
        assert_eq!(map.balls.len(), balls, "{what}: a ball per robot");
        for (r, ball) in map.balls.iter().enumerate() {
            assert_eq!(Some(ball[2]), body, "{what}: ball {}", r + 1);
            assert!(
                close(map.plane(*ball), at(r, self.position)),
                "{what}: ball {}",
                r + 1
            );
        }
        let summary: Value = serde_json::from_str(
            &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
        )
        .expect("summary JSON");
        let tubes = self.nominal.map_or(0, |_| map.marks.len());
        assert_eq!(map.tubes.len(), tubes, "{what}: a tube per robot");
        for (r, tube) in map.tubes.iter().enumerate() {
            let radius = summary["agents"][r]["tube_radius"].as_f64();
            assert_eq!(Some(tube[2]), radius, "{what}: tube {}", r + 1);
            let nominal = at(r, self.nominal.expect("nominal columns"));
            let seen = map.plane(*tube);
            assert!(
                close(seen, nominal),
                "{what}: tube {} at {seen:?}, nominal {nominal:?}",
                r + 1
            );
        }
    }
}

/// The map as the page shows it: the time, the view box (as written, in
/// doubles: the DOM's `viewBox.baseVal` is single precision), and the
/// robots' marks, balls and tubes as `[cx, cy, r]` in the SVG's coordinates.
#[derive(Debug, serde::Deserialize)]
struct ShownMap {
    time: String,
    view: [f64; 4],
    marks: Vec<[f64; 3]>,
    balls: Vec<[f64; 3]>,
    tubes: Vec<[f64; 3]>,
}

fn shown_map(page: &mut Page) -> ShownMap {
    let v = page.eval(
        "(() => { const b = document.getElementById('map'); \
         const at = (q) => [...document.querySelectorAll(q)].map((c) => \
           ['cx', 'cy', 'r'].map((a) => Number(c.getAttribute(a)))); \
         return { time: document.getElementById('time').textContent, \
           view: b.getAttribute('viewBox').split(' ').map(Number), marks: at('#map circle.robot'), \
           balls: at('#map circle[fill-opacity=\"0.2\"]'), \
           tubes: at('#map circle[stroke-dasharray=\"4 3\"]') }; })()",
    );
    serde_json::from_value(v).expect("the map's state")
}

impl ShownMap {
    /// The shown time, read from `t = … s`.
    fn seconds(&self) -> f64 {
        self.shown().parse().expect("a time")
    }

    /// Half the last shown decimal: how far the true time may be.
    fn resolution(&self) -> f64 {
        let decimals = self.shown().split_once('.').map_or(0, |(_, d)| d.len());
        0.5 * 10f64.powi(-(decimals as i32)) + 1e-12
    }

    fn shown(&self) -> &str {
        self.time
            .strip_prefix("t = ")
            .and_then(|t| t.strip_suffix(" s"))
            .unwrap_or_else(|| panic!("time {}", self.time))
    }

    /// An SVG point `[cx, cy, _]` in the plane: the page draws `y` flipped
    /// in the view box `[x0, y0, w, h]`, at `y0 + (y0 + h) − y`.
    fn plane(&self, c: [f64; 3]) -> [f64; 2] {
        let [_, y0, _, h] = self.view;
        [c[0], y0 + (y0 + h) - c[1]]
    }
}

/// A row of the page's timed words: its label and its marks' tooltips.
struct WordRow {
    label: String,
    titles: Vec<String>,
    xs: Vec<f64>,
}

impl WordRow {
    /// The marks as `(τ, σ)`, read back from their tooltips `t = τ: {σ}`,
    /// after checking that they are drawn left to right in time order.
    fn marks(&self) -> Vec<(f64, Vec<String>)> {
        assert!(
            self.xs.windows(2).all(|w| w[0] < w[1]),
            "{}: marks in time order",
            self.label
        );
        self.titles
            .iter()
            .map(|t| {
                let (time, props) = t
                    .strip_prefix("t = ")
                    .and_then(|r| r.split_once(": {"))
                    .unwrap_or_else(|| panic!("mark title {t}"));
                let props = props.trim_end_matches('}');
                let props = props
                    .split(", ")
                    .filter(|p| !p.is_empty())
                    .map(String::from);
                (time.parse().expect("time"), props.collect())
            })
            .collect()
    }
}

/// The rows of timed words the page drew.
fn shown_words(page: &mut Page) -> Vec<WordRow> {
    let rows = page.eval(
        "[...document.querySelectorAll('#words g.word')].map(g => [\
           g.querySelector('text.verdict').textContent, \
           [...g.querySelectorAll('line.letter')].map(m => [m.querySelector('title').textContent, Number(m.getAttribute('x1'))])])",
    );
    rows.as_array()
        .expect("rows")
        .iter()
        .map(|r| {
            let marks = r[1].as_array().expect("marks");
            WordRow {
                label: r[0].as_str().expect("label").to_string(),
                titles: marks
                    .iter()
                    .map(|m| m[0].as_str().expect("title").to_string())
                    .collect(),
                xs: marks.iter().map(|m| m[1].as_f64().expect("x")).collect(),
            }
        })
        .collect()
}

/// The time axis under the words: tick labels that are numbers, increasing
/// left to right, from at most a step around the first letter shown to at
/// least a step before the last (the strip may run on to the word's end),
/// inside the strip, each at the x its time has on the marks' scale (fitted
/// from two marks of different times, read from their tooltips).
fn check_time_axis(page: &mut Page, rows: &[WordRow], name: &str) {
    let ticks: Vec<(f64, f64)> = serde_json::from_value(page.eval(
        "[...document.querySelectorAll('#words text.tick')]\
         .map(t => [Number(t.textContent), Number(t.getAttribute('x'))])",
    ))
    .expect("ticks");
    let marks: Vec<(f64, f64)> = rows
        .iter()
        .flat_map(|r| r.marks().into_iter().map(|(t, _)| t).zip(r.xs.clone()))
        .collect();
    assert!(ticks.len() >= 2, "{name}: ticks {ticks:?}");
    assert!(
        ticks.windows(2).all(|w| w[0].0 < w[1].0 && w[0].1 < w[1].1),
        "{name}: ticks increase left to right: {ticks:?}"
    );
    let step = ticks[1].0 - ticks[0].0;
    let (first, last) = marks
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), m| {
            (a.min(m.0), b.max(m.0))
        });
    let (lo, hi) = (ticks[0].0, ticks[ticks.len() - 1].0);
    assert!(
        lo <= first + step && hi >= last - step && lo >= first - step,
        "{name}: ticks {lo}..{hi} (step {step}) span the letters' {first}..{last}"
    );
    let (left, right) = (ticks[0].1, ticks[ticks.len() - 1].1);
    assert!(
        left >= 10.0 - 0.01 && right <= 990.0 + 0.01,
        "{name}: ticks inside the strip's 10..990: {left}..{right}"
    );
    let a = marks[0];
    let b = *marks.iter().find(|m| m.0 != a.0).expect("two letter times");
    let x_of = |t: f64| a.1 + (t - a.0) * (b.1 - a.1) / (b.0 - a.0);
    for &(t, x) in &ticks {
        assert!(
            (x - x_of(t)).abs() < 0.01,
            "{name}: tick {t} at x = {x}, marks put it at {}",
            x_of(t)
        );
    }
}

/// The first `n` letters of a word in the documented word format (times as
/// numbers or decimal strings): the prefix, then the cycle shifted by
/// whole periods.
fn unrolled(word: &Value, n: usize) -> Vec<(f64, Vec<String>)> {
    let time = |v: &Value| {
        v.as_f64()
            .or_else(|| v.as_str().and_then(|s| s.parse().ok()))
            .expect("a time")
    };
    let letter = |l: &Value, shift: f64| {
        let props = l["props"].as_array().map_or_else(Vec::new, |p| {
            p.iter()
                .map(|x| x.as_str().expect("prop").to_string())
                .collect()
        });
        (time(&l["time"]) + shift, props)
    };
    let none = Vec::new();
    let prefix = word["prefix"].as_array().unwrap_or(&none);
    let cycle = word["cycle"].as_array().unwrap_or(&none);
    let period = word.get("period").map_or(0.0, time);
    let mut out: Vec<_> = prefix.iter().map(|l| letter(l, 0.0)).collect();
    for k in 0.. {
        if out.len() >= n || cycle.is_empty() {
            break;
        }
        out.extend(cycle.iter().map(|l| letter(l, k as f64 * period)));
    }
    out.truncate(n);
    out
}

/// The number of points of each robot's predicted trajectory on the map
/// (dashed `2 2` polylines with points).
const PREDICTED: &str =
    "[...document.querySelectorAll('#map polyline[stroke-dasharray=\"2 2\"]')] \
    .map(p => p.points.numberOfItems).filter(n => n > 0)";

/// What `DIR/index.html` must show after a command that exited with `code`.
fn check_page(out: &Path, code: i32, animated: Option<usize>) {
    let html = std::fs::read_to_string(out.join("index.html")).expect("index.html");
    let word = match code {
        0 => "passed",
        1 => "failed",
        _ => "inconclusive",
    };
    let verdict = format!("Verdict: <b>{word}</b> (exit code {code})");
    assert!(html.contains(&verdict), "{}: no `{verdict}`", out.display());
    assert!(
        !html.contains("src=") && !html.contains("href=\"http"),
        "self-contained"
    );
    for svg in files_under(out).filter(|p| p.extension().is_some_and(|e| e == "svg")) {
        let text = std::fs::read_to_string(&svg).expect("svg");
        assert!(html.contains(text.trim_end()), "{} inline", svg.display());
    }
    let data = html
        .split("<script type=\"application/json\" id=\"animation-data\">")
        .nth(1);
    match (animated, data) {
        (None, None) => {}
        (Some(robots), Some(rest)) => {
            let json = rest.split("</script>").next().expect("closed");
            let a: Value = serde_json::from_str(json).expect("animation JSON");
            let frames = a["frames"].as_array().expect("frames");
            assert!(
                !frames.is_empty() && frames.len() <= 400,
                "{}",
                frames.len()
            );
            assert_eq!(a["robots"].as_array().map(Vec::len), Some(robots));
            assert!(frames
                .iter()
                .all(|f| f["positions"].as_array().map(Vec::len) == Some(robots)));
        }
        (want, got) => panic!(
            "{}: animation wanted {want:?}, found {}",
            out.display(),
            got.is_some()
        ),
    }
}

fn files_under(dir: &Path) -> impl Iterator<Item = PathBuf> {
    let mut stack = vec![dir.to_path_buf()];
    let mut files = Vec::new();
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d)
            .expect("dir")
            .map(|e| e.expect("entry").path())
        {
            if e.is_dir() {
                stack.push(e);
            } else {
                files.push(e);
            }
        }
    }
    files.into_iter()
}

#[test]
fn every_kind_and_command_writes_its_page() {
    let dir = scratch("report-pages");
    let word = write(
        &dir,
        "w.json",
        r#"{"prefix": [{"props": ["a"], "time": 0}, {"props": ["b"], "time": 1.5}, {"time": 3}]}"#,
    );
    let words = write(
        &dir,
        "words.json",
        r#"{"a1": {"cycle": [{"props": ["green"], "time": 0}, {"time": 1}], "period": 2}}"#,
    );
    let runs: [(&str, Vec<&str>, Option<usize>); 9] = [
        (
            "monitor",
            vec!["run", "scenarios/thesis/ex2.1-wts-runs.toml"],
            None,
        ),
        (
            "timed-plan",
            vec!["run", "scenarios/thesis/ex5.1-timed-plan.toml"],
            None,
        ),
        (
            "formation",
            vec!["run", "scenarios/thesis/ch3-formation.toml"],
            Some(4),
        ),
        (
            "tube-nmpc",
            vec!["run", "scenarios/thesis/ch4-tube-nmpc.toml"],
            Some(3),
        ),
        (
            "coupled",
            vec!["run", "scenarios/thesis/ch6-five-agents.toml"],
            Some(5),
        ),
        (
            "check",
            vec!["check", "--formula", "a U[0,2] b", "--word", &word],
            None,
        ),
        (
            "check-no",
            vec!["check", "--formula", "G[0,2] a", "--word", &word],
            None,
        ),
        ("formula", vec!["formula", "G[0,2] a"], None),
        (
            "translate",
            vec!["translate", "--formula", "F[0,2] a"],
            None,
        ),
    ];
    for (name, args, animated) in runs.iter().chain(&[(
        "collective",
        vec!["collective", "--words", words.as_str()],
        None,
    )]) {
        let out = dir.join(name);
        let out_arg = out.display().to_string();
        let mut all = args.clone();
        all.extend(["--out", &out_arg]);
        let o = marmot(&all);
        let code = o.status.code().expect("exit code");
        assert!(code != 2, "{name}: {}", stderr(&o));
        check_page(&out, code, *animated);
    }
}

/// `chromium` on `PATH`; without it `None`, the reason printed, and a
/// failure under `CI=true`.
fn chromium_or_skip() -> Option<PathBuf> {
    let found = chromium();
    if found.is_none() {
        let reason = "no `chromium` on PATH (apt-get install -y chromium)";
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "{reason}: required under CI=true"
        );
        eprintln!("skipped: {reason}");
    }
    found
}

/// `chromium` on `PATH`.
fn chromium() -> Option<PathBuf> {
    std::env::split_paths(&std::env::var_os("PATH")?)
        .map(|d| d.join("chromium"))
        .find(|p| p.is_file())
}

/// The last row of `trajectories.csv`: the time and each robot's `(x1, x2)`.
fn last_positions(csv: &Path) -> (f64, Vec<(f64, f64)>) {
    let text = std::fs::read_to_string(csv).expect("trajectories.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let row: Vec<f64> = lines
        .last()
        .expect("a sample")
        .split(',')
        .map(|v| v.parse().expect("number"))
        .collect();
    let column = |name: &str| {
        let i = header.iter().position(|h| *h == name).expect(name);
        row[i]
    };
    let robots = (1..=3)
        .map(|r| {
            (
                column(&format!("robot{r}_x1")),
                column(&format!("robot{r}_x2")),
            )
        })
        .collect();
    (row[0], robots)
}

fn compare_with_golden(cells: &[[f64; 3]], dir: &Path) {
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/report-ch7-map.png");
    let as_png = |cells: &[[f64; 3]]| {
        let bytes: Vec<u8> = cells
            .iter()
            .flat_map(|c| c.map(|v| v.round() as u8))
            .collect();
        encode(&bytes, CELLS)
    };
    if std::env::var("MARMOT_UPDATE_GOLDEN").as_deref() == Ok("1") {
        std::fs::write(&golden, as_png(cells)).expect("write the golden screenshot");
        return;
    }
    let want = Image::decode(&std::fs::read(&golden).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (MARMOT_UPDATE_GOLDEN=1 writes it)",
            golden.display()
        )
    }));
    assert_eq!((want.width, want.height), CELLS, "golden cells");
    let diffs: Vec<f64> = cells
        .iter()
        .enumerate()
        .flat_map(|(i, c)| {
            let g = want.pixel(i % CELLS.0, i / CELLS.0);
            (0..3).map(move |ch| (c[ch] - f64::from(g[ch])).abs())
        })
        .collect();
    let mean = diffs.iter().sum::<f64>() / diffs.len() as f64;
    let worst = diffs.iter().copied().fold(0.0, f64::max);
    std::fs::write(dir.join("map-cells.png"), as_png(cells)).expect("keep the cells");
    assert!(
        mean <= MEAN_TOLERANCE && worst <= CELL_TOLERANCE,
        "the map differs from {}: mean {mean:.1}, worst cell {worst:.1} (this run's cells: {})",
        golden.display(),
        dir.join("map-cells.png").display()
    );
}

fn encode(rgb: &[u8], (w, h): (usize, usize)) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut e = png::Encoder::new(&mut out, w as u32, h as u32);
        e.set_color(png::ColorType::Rgb);
        e.set_depth(png::BitDepth::Eight);
        let mut writer = e.write_header().expect("png header");
        writer.write_image_data(rgb).expect("png data");
    }
    out
}

/// An RGB image.
struct Image {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn decode(bytes: &[u8]) -> Image {
        let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
        let mut reader = decoder.read_info().expect("png");
        let mut buf = vec![0; reader.output_buffer_size().expect("png size")];
        let info = reader.next_frame(&mut buf).expect("png frame");
        let channels = info.color_type.samples();
        let rgb = buf[..info.buffer_size()]
            .chunks(channels)
            .flat_map(|p| [p[0], p[1 % channels], p[2 % channels]])
            .collect();
        Image {
            width: info.width as usize,
            height: info.height as usize,
            rgb,
        }
    }

    fn pixel(&self, x: usize, y: usize) -> [u8; 3] {
        let i = 3 * (y.min(self.height - 1) * self.width + x.min(self.width - 1));
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// The mean colour of each of `nx × ny` cells, row by row.
    fn cells(&self, (nx, ny): (usize, usize)) -> Vec<[f64; 3]> {
        let mut out = Vec::with_capacity(nx * ny);
        for cy in 0..ny {
            for cx in 0..nx {
                let (xs, ys) = (
                    cx * self.width / nx..(cx + 1) * self.width / nx,
                    cy * self.height / ny..(cy + 1) * self.height / ny,
                );
                let mut sum = [0.0; 3];
                let n = (xs.len() * ys.len()).max(1) as f64;
                for y in ys {
                    for x in xs.clone() {
                        let p = self.pixel(x, y);
                        (0..3).for_each(|c| sum[c] += f64::from(p[c]));
                    }
                }
                out.push(sum.map(|s| s / n));
            }
        }
        out
    }
}

/// A headless Chromium this test started; killed when dropped.
struct Browser {
    child: Child,
    endpoint: String,
}

impl Browser {
    fn start(chromium: &Path, profile: &Path) -> Browser {
        let mut child = Command::new(chromium)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-quic",
                "--no-first-run",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--hide-scrollbars",
                "--window-size=1200,1000",
                "--remote-debugging-address=127.0.0.1",
                "--remote-debugging-port=0",
            ])
            .arg(format!("--user-data-dir={}", profile.display()))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("chromium starts");
        let stderr = child.stderr.take().expect("stderr");
        let (send, receive) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                if let Some(url) = line.strip_prefix("DevTools listening on ") {
                    let _ = send.send(url.trim().to_string());
                }
            }
        });
        let endpoint = match receive.recv_timeout(TIMEOUT) {
            Ok(url) => url,
            Err(e) => {
                let _ = child.kill();
                panic!("chromium printed no DevTools address within {TIMEOUT:?}: {e}");
            }
        };
        Browser { child, endpoint }
    }

    /// A new tab, attached to.
    fn page(&self) -> Page {
        let rest = self.endpoint.strip_prefix("ws://").expect("ws:// address");
        let host = rest.split('/').next().expect("host:port");
        let stream = TcpStream::connect(host).expect("connect to chromium");
        stream.set_read_timeout(Some(TIMEOUT)).expect("timeout");
        let (socket, _) = tungstenite::client(self.endpoint.as_str(), stream).expect("websocket");
        let mut page = Page {
            socket,
            next: 0,
            session: None,
            errors: Vec::new(),
        };
        let target = page.call("Target.createTarget", json!({"url": "about:blank"}));
        let attached = page.call(
            "Target.attachToTarget",
            json!({"targetId": target["targetId"], "flatten": true}),
        );
        page.session = Some(attached["sessionId"].as_str().expect("session").into());
        for domain in ["Page.enable", "Runtime.enable", "Log.enable"] {
            page.call(domain, json!({}));
        }
        page
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A tab, spoken to over the DevTools protocol.
struct Page {
    socket: WebSocket<TcpStream>,
    next: u64,
    session: Option<String>,
    /// Console errors and uncaught exceptions seen so far.
    errors: Vec<String>,
}

impl Page {
    /// Sends `method` and waits for its result, noting errors on the way.
    fn call(&mut self, method: &str, params: Value) -> Value {
        self.next += 1;
        let id = self.next;
        let mut message = json!({"id": id, "method": method, "params": params});
        if let Some(s) = &self.session {
            message["sessionId"] = json!(s);
        }
        self.socket
            .send(Message::text(message.to_string()))
            .expect("send");
        let started = Instant::now();
        loop {
            let reply = self.receive(started);
            if reply["id"] == json!(id) {
                assert!(reply.get("error").is_none(), "{method}: {reply}");
                return reply["result"].clone();
            }
        }
    }

    /// Waits for the event `method`.
    fn wait_for(&mut self, method: &str) {
        let started = Instant::now();
        while self.receive(started)["method"] != json!(method) {}
    }

    /// The value of a JavaScript expression.
    fn eval(&mut self, expression: &str) -> Value {
        let r = self.call(
            "Runtime.evaluate",
            json!({"expression": expression, "returnByValue": true}),
        );
        assert!(r.get("exceptionDetails").is_none(), "{expression}: {r}");
        r["result"]["value"].clone()
    }

    fn receive(&mut self, started: Instant) -> Value {
        assert!(started.elapsed() < TIMEOUT, "no answer within {TIMEOUT:?}");
        let text = match self.socket.read().expect("read from chromium") {
            Message::Text(t) => t.to_string(),
            _ => return Value::Null,
        };
        let v: Value = serde_json::from_str(&text).expect("DevTools JSON");
        let p = &v["params"];
        match v["method"].as_str() {
            Some("Runtime.exceptionThrown") => self.errors.push(p["exceptionDetails"].to_string()),
            Some("Runtime.consoleAPICalled") if p["type"] == "error" => {
                self.errors.push(p["args"].to_string())
            }
            Some("Log.entryAdded") if p["entry"]["level"] == "error" => {
                self.errors.push(p["entry"].to_string())
            }
            _ => {}
        }
        v
    }

    /// Focuses the time slider and presses End, as a user would.
    fn press_end_on_slider(&mut self) {
        self.eval("document.getElementById('slider').focus(); true");
        for kind in ["keyDown", "keyUp"] {
            self.call(
                "Input.dispatchKeyEvent",
                json!({"type": kind, "key": "End", "code": "End", "windowsVirtualKeyCode": 35}),
            );
        }
    }

    /// Moves the time slider to frame `max · fraction` as a drag would.
    fn seek(&mut self, fraction: f64) {
        self.eval(&format!(
            "(() => {{ const s = document.getElementById('slider'); \
             s.value = Math.floor(s.max * {fraction}); s.dispatchEvent(new Event('input')); return true; }})()"
        ));
    }

    fn assert_no_errors(&self) {
        assert!(self.errors.is_empty(), "console errors: {:?}", self.errors);
    }
}
