//! `kind = "monitor"`: formulas checked against timed words and WTS runs
//! given in the file (thesis Sections 2.5-2.6).
//!
//! ```toml
//! kind = "monitor"
//! semantics = "both"                # weak (default), strict or both
//! [words.w1]                        # inline, or  w1 = "w1.json"
//! cycle = [{ props = ["green"], time = 0 }, { time = 1 }]
//! period = 3
//! [wts.T]                           # inline, or  T = "t.toml"
//! initial = ["s0"]
//! states = { s0 = ["green"], s1 = [] }
//! transitions = [{ from = "s0", to = "s1", weight = 1 }, { from = "s1", to = "s0", weight = 2 }]
//! runs.r1 = { cycle = ["s0", "s1"] }
//! [[checks]]
//! formula = "F[2,5] green"
//! wts = "T"
//! run = "r1"                        # a run of T, or inline: "s0 (s1 s0)"
//! expect = "satisfied"              # or { weak = "violated", strict = "satisfied" }
//! ```
//!
//! With `--out DIR`, each word or run checked gets `figures/<target>.svg`: a
//! timeline of the atoms of the formulas checked on it; `index.html` shows
//! every check's word, one mark per letter, with its verdict.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use mitl::{Formula, Semantics, TimedWord, Verdict, Wts};
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::Deserialize;
use serde_json::json;
use toml::Spanned;

use super::RunOptions;
use crate::input::file_or::FileOr;
use crate::input::formula_text::parse_formula_in;
use crate::input::wts_file::RawWts;
use crate::input::{Located, Source};
use crate::report::junit::Case;
use crate::report::word_timeline::{word_timeline, Word};
use crate::report::{Answer, OutputFile, Report};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    #[allow(dead_code)]
    kind: String,
    name: Option<String>,
    description: Option<String>,
    #[serde(default)]
    semantics: SemanticsChoice,
    #[serde(default)]
    wts: BTreeMap<String, Spanned<FileOr<RawWts>>>,
    #[serde(default)]
    words: BTreeMap<String, Spanned<FileOr<TimedWord>>>,
    checks: Vec<Spanned<RawCheck>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCheck {
    name: Option<String>,
    formula: Spanned<String>,
    word: Option<Spanned<String>>,
    wts: Option<Spanned<String>>,
    run: Option<Spanned<String>>,
    semantics: Option<SemanticsChoice>,
    expect: Option<Expect>,
    note: Option<String>,
}

/// Which semantics a check is evaluated under.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
enum SemanticsChoice {
    #[default]
    Weak,
    Strict,
    Both,
}

impl SemanticsChoice {
    fn list(self) -> Vec<Semantics> {
        match self {
            SemanticsChoice::Weak => vec![Semantics::Weak],
            SemanticsChoice::Strict => vec![Semantics::Strict],
            SemanticsChoice::Both => vec![Semantics::Weak, Semantics::Strict],
        }
    }
}

/// The verdict a check expects: one for all semantics, or one per semantics.
#[derive(Clone, Debug, Default)]
struct Expect {
    weak: Option<Verdict>,
    strict: Option<Verdict>,
}

impl Expect {
    fn get(&self, semantics: Semantics) -> Option<Verdict> {
        match semantics {
            Semantics::Weak => self.weak,
            Semantics::Strict => self.strict,
        }
    }
}

impl<'de> Deserialize<'de> for Expect {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Expect, D::Error> {
        d.deserialize_any(ExpectVisitor)
    }
}

struct ExpectVisitor;

impl<'de> Visitor<'de> for ExpectVisitor {
    type Value = Expect;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a verdict, or a table { weak = \"...\", strict = \"...\" }")
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Expect, E> {
        let verdict: Verdict = v.parse().map_err(E::custom)?;
        Ok(Expect {
            weak: Some(verdict),
            strict: Some(verdict),
        })
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Expect, A::Error> {
        let mut expect = Expect::default();
        while let Some(key) = map.next_key::<String>()? {
            let verdict: Verdict = map
                .next_value::<String>()?
                .parse()
                .map_err(de::Error::custom)?;
            match key.parse::<Semantics>() {
                Ok(Semantics::Weak) => expect.weak = Some(verdict),
                Ok(Semantics::Strict) => expect.strict = Some(verdict),
                Err(e) => return Err(de::Error::custom(e)),
            }
        }
        Ok(expect)
    }
}

/// A validated check: its formula, the word it is checked on, and its expectations.
struct Check {
    name: String,
    formula: Formula,
    formula_span: std::ops::Range<usize>,
    target: String,
    word: TimedWord,
    semantics: Vec<Semantics>,
    expect: Expect,
    note: Option<String>,
}

/// Runs a monitor scenario.
pub fn run(source: &Source, options: RunOptions) -> Result<Report, Located> {
    let raw: RawScenario = source.toml()?;
    let checks = build(source, &raw, options)?;
    let mut rows = Vec::new();
    for check in &checks {
        for &semantics in &check.semantics {
            let verdict = mitl::check(&check.formula, &check.word, semantics).map_err(|e| {
                source.error_at(check.formula_span.clone(), format!("{}: {e}", check.name))
            })?;
            rows.push(Row {
                check,
                semantics,
                verdict,
                expected: check.expect.get(semantics),
            });
        }
    }
    let mut report = report(source, &raw, &checks, &rows);
    if options.write_files {
        report.files = figures(&checks).map_err(|e| source.error(e.to_string()))?;
        report.words = rows.iter().filter_map(Row::word).collect();
    }
    Ok(report)
}

/// One timeline per word or run, of the atoms of every formula checked on it.
fn figures(checks: &[Check]) -> Result<Vec<OutputFile>, crate::report::figure::FigureError> {
    let mut targets: BTreeMap<&str, (&TimedWord, Vec<&Formula>)> = BTreeMap::new();
    for c in checks {
        targets
            .entry(&c.target)
            .or_insert((&c.word, Vec::new()))
            .1
            .push(&c.formula);
    }
    let mut taken = BTreeSet::new();
    targets
        .into_iter()
        .filter_map(|(target, (word, formulas))| {
            let timeline = word_timeline(target, word, &formulas)?;
            Some(OutputFile::timeline(
                figure_name(target, &mut taken),
                &timeline,
            ))
        })
        .collect()
}

/// `figures/<target>.svg`, with the target's spaces and punctuation as `-`
/// (`word w1` → `word-w1`, `run s0 (s1 s0) of T` → `run-s0-s1-s0-of-T`),
/// numbered when two targets come out the same.
fn figure_name(target: &str, taken: &mut BTreeSet<String>) -> String {
    let safe: String = target
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || "_.".contains(c) {
                c
            } else {
                '-'
            }
        })
        .collect();
    let stem = safe
        .split('-')
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join("-");
    let mut name = stem.clone();
    for k in 2.. {
        if taken.insert(name.clone()) {
            break;
        }
        name = format!("{stem}-{k}");
    }
    format!("figures/{name}.svg")
}

fn build(source: &Source, raw: &RawScenario, options: RunOptions) -> Result<Vec<Check>, Located> {
    let mut words = BTreeMap::new();
    for (name, entry) in &raw.words {
        let located = |e: String| source.error_at(entry.span(), format!("word `{name}`: {e}"));
        let word = entry
            .get_ref()
            .clone()
            .load(source)
            .map_err(|e| located(e.to_string()))?;
        words.insert(name.as_str(), word);
    }
    let mut systems = BTreeMap::new();
    for (name, entry) in &raw.wts {
        let located = |e: String| source.error_at(entry.span(), format!("WTS `{name}`: {e}"));
        let raw_wts = entry
            .get_ref()
            .clone()
            .load(source)
            .map_err(|e| located(e.to_string()))?;
        let wts = raw_wts.build().map_err(located)?;
        systems.insert(name.as_str(), (raw_wts, wts));
    }
    if raw.checks.is_empty() {
        return Err(source.error("the scenario has no `[[checks]]`"));
    }
    raw.checks
        .iter()
        .enumerate()
        .map(|(i, spanned)| {
            let c = spanned.get_ref();
            let name = c.name.clone().unwrap_or_else(|| format!("check {}", i + 1));
            let formula = parse_formula_in(
                source,
                c.formula.span(),
                c.formula.get_ref(),
                &format!("formula of {name}"),
            )?;
            let (target, word) = target(source, c, &name, &words, &systems, spanned.span())?;
            let choice = c.semantics.unwrap_or(raw.semantics);
            Ok(Check {
                semantics: options.semantics.map_or_else(|| choice.list(), |s| vec![s]),
                formula_span: c.formula.span(),
                name,
                formula,
                target,
                word,
                expect: c.expect.clone().unwrap_or_default(),
                note: c.note.clone(),
            })
        })
        .collect()
}

type Systems<'a> = BTreeMap<&'a str, (RawWts, Wts)>;

fn target(
    source: &Source,
    c: &RawCheck,
    name: &str,
    words: &BTreeMap<&str, TimedWord>,
    systems: &Systems<'_>,
    span: std::ops::Range<usize>,
) -> Result<(String, TimedWord), Located> {
    match (&c.word, &c.wts, &c.run) {
        (Some(w), None, None) => {
            let word = words.get(w.get_ref().as_str()).ok_or_else(|| {
                source.error_at(
                    w.span(),
                    format!("{name}: no word `{}` in `[words]`", w.get_ref()),
                )
            })?;
            Ok((format!("word {}", w.get_ref()), word.clone()))
        }
        (None, Some(t), Some(r)) => {
            let (raw_wts, wts) = systems.get(t.get_ref().as_str()).ok_or_else(|| {
                source.error_at(
                    t.span(),
                    format!("{name}: no WTS `{}` in `[wts]`", t.get_ref()),
                )
            })?;
            let located = |e: String| source.error_at(r.span(), format!("{name}: {e}"));
            let (prefix, cycle) = raw_wts.run(r.get_ref()).map_err(located)?.steps();
            let run = wts
                .timed_run(&prefix, &cycle)
                .map_err(|e| located(e.to_string()))?;
            let word = run.word(wts).map_err(|e| located(e.to_string()))?;
            Ok((format!("run {} of {}", r.get_ref(), t.get_ref()), word))
        }
        _ => Err(source.error_at(
            span,
            format!(
                "{name}: give either `word = \"...\"`, or `wts = \"...\"` with `run = \"...\"`"
            ),
        )),
    }
}

struct Row<'a> {
    check: &'a Check,
    semantics: Semantics,
    verdict: Verdict,
    expected: Option<Verdict>,
}

impl Row<'_> {
    fn unexpected(&self) -> bool {
        self.expected.is_some_and(|e| e != self.verdict)
    }

    /// The checked word's letters with this row's verdict, for the page.
    fn word(&self) -> Option<Word> {
        let c = self.check;
        let verdict = format!("{} ({})", self.verdict.name(), self.semantics.name());
        Word::new(
            &format!("{}, {}", c.name, c.target),
            &c.word,
            &c.formula,
            &verdict,
        )
    }
}

fn report(source: &Source, raw: &RawScenario, checks: &[Check], rows: &[Row<'_>]) -> Report {
    let unexpected = rows.iter().filter(|r| r.unexpected()).count();
    let count = |v: Verdict| rows.iter().filter(|r| r.verdict == v).count();
    let title = raw.name.clone().unwrap_or_else(|| source.name.clone());
    let mut text = format!("{title}\n");
    let width = rows.iter().map(|r| r.check.name.len()).max().unwrap_or(0);
    for r in rows {
        let mark = match r.expected {
            Some(e) if e != r.verdict => format!("  (EXPECTED {e})"),
            Some(_) => "  (as expected)".to_string(),
            None => String::new(),
        };
        text += &format!(
            "  {:<12} {:<6} {:<width$}  {} on {}{mark}\n",
            r.verdict.name(),
            r.semantics.name(),
            r.check.name,
            r.check.formula,
            r.check.target,
        );
    }
    for c in checks {
        if let Some(note) = &c.note {
            text += &format!("  note, {}: {note}\n", c.name);
        }
    }
    text += &match unexpected {
        0 => format!("{} verdicts, all as expected\n", rows.len()),
        n => format!(
            "{} verdicts, {n} differ from the expected verdict\n",
            rows.len()
        ),
    };
    let verdicts: Vec<_> = rows
        .iter()
        .map(|r| {
            json!({
                "name": r.check.name,
                "formula": r.check.formula.to_string(),
                "target": r.check.target,
                "semantics": r.semantics.name(),
                "verdict": r.verdict.name(),
                "expected": r.expected.map(Verdict::name),
                "as_expected": r.expected.map(|e| e == r.verdict),
                "note": r.check.note,
            })
        })
        .collect();
    let summary = json!({
        "kind": "monitor",
        "name": raw.name,
        "description": raw.description,
        "checks": verdicts,
        "counts": {
            "verdicts": rows.len(),
            "satisfied": count(Verdict::Satisfied),
            "violated": count(Verdict::Violated),
            "inconclusive": count(Verdict::Inconclusive),
            "unexpected": unexpected,
        },
    });
    let answer = if unexpected == 0 {
        Answer::Positive
    } else {
        Answer::Negative
    };
    let mut report = Report::new(answer, summary, text);
    for r in rows {
        report.facts.use_semantics(r.semantics);
        let failure = r.expected.filter(|&e| e != r.verdict).map(|e| {
            format!(
                "{} on {}: {}, expected {e}",
                r.check.formula, r.check.target, r.verdict
            )
        });
        let name = format!("{} ({})", r.check.name, r.semantics.name());
        report.cases.push(Case::new("formulas", name, failure));
    }
    report
}
