//! Scenario files: TOML with `kind = "..."` at the top, dispatched on that kind.
//!
//! Conventions shared by every kind: unknown keys are rejected with their
//! location; relative paths are resolved against the scenario file's
//! directory; each kind validates its raw file once into built models, then runs.

pub mod coupled;
pub mod formation;
pub mod monitor;
pub mod navigation;
pub mod timed_plan;
pub mod tube_nmpc;

use mitl::Semantics;
use serde::Deserialize;

use crate::input::{Located, Source};
use crate::report::Report;

/// The scenario `marmot run` uses when given no file: the Section 7.4
/// experiment of the thesis (three robots, five RoI, Chapter 7's pipeline).
pub const DEFAULT: (&str, &str) = (
    "scenarios/thesis/ch7-nexus.toml",
    include_str!("../../../../scenarios/thesis/ch7-nexus.toml"),
);

/// A commented template per kind, written by `marmot new KIND`; each runs
/// as it is (tests/tour.rs).
pub const TEMPLATES: [(&str, &str); 6] = [
    ("monitor", include_str!("../../templates/monitor.toml")),
    ("formation", include_str!("../../templates/formation.toml")),
    (
        "timed-plan",
        include_str!("../../templates/timed-plan.toml"),
    ),
    ("tube-nmpc", include_str!("../../templates/tube-nmpc.toml")),
    (
        "coupled-abstraction",
        include_str!("../../templates/coupled-abstraction.toml"),
    ),
    (
        "navigation",
        include_str!("../../templates/navigation.toml"),
    ),
];

/// The kinds this version of Marmot runs.
pub const KINDS: &[&str] = &[
    "monitor",
    "formation",
    "timed-plan",
    "tube-nmpc",
    "coupled-abstraction",
    "navigation",
];

/// Options of `marmot run` that apply across kinds.
#[derive(Clone, Copy, Debug, Default)]
pub struct RunOptions {
    /// Overrides the semantics the scenario asks for.
    pub semantics: Option<Semantics>,
    /// Whether traces and figures are wanted (`--out` was given); without
    /// it, kinds skip rendering them.
    pub write_files: bool,
    /// Overrides the state limit of planning searches.
    pub max_states: Option<usize>,
    /// Overrides the memory budget of planning searches, in MiB.
    pub max_memory: Option<usize>,
    /// No hints on standard error.
    pub quiet: bool,
}

/// The options of `marmot run` that `kind` reads; any other one given is
/// refused rather than silently ignored.
fn options_of(kind: &str) -> &'static [&'static str] {
    match kind {
        "formation" | "tube-nmpc" => &[],
        "monitor" => &["--semantics"],
        _ => &["--semantics", "--max-states", "--max-memory"],
    }
}

fn refuse_ignored(source: &Source, kind: &str, options: RunOptions) -> Result<(), Located> {
    let given = [
        ("--semantics", options.semantics.is_some()),
        ("--max-states", options.max_states.is_some()),
        ("--max-memory", options.max_memory.is_some()),
    ];
    let takes = options_of(kind);
    match given
        .iter()
        .find(|(name, set)| *set && !takes.contains(name))
    {
        None => Ok(()),
        Some((name, _)) => Err(source.error(format!(
            "option {name} does not apply to kind `{kind}` (it reads {})",
            if takes.is_empty() {
                "none of --semantics, --max-states, --max-memory".to_string()
            } else {
                takes.join(", ")
            }
        ))),
    }
}

#[derive(Deserialize)]
struct Header {
    kind: Option<toml::Spanned<String>>,
}

/// Reads the scenario's kind and runs it.
pub fn run(source: &Source, options: RunOptions) -> Result<Report, Located> {
    let header: Header = source.toml()?;
    let Some(kind) = header.kind else {
        return Err(source.error(format!(
            "missing `kind = \"...\"` at the top of the scenario (known kinds: {})",
            KINDS.join(", ")
        )));
    };
    if KINDS.contains(&kind.get_ref().as_str()) {
        refuse_ignored(source, kind.get_ref(), options)?;
    }
    match kind.get_ref().as_str() {
        "monitor" => monitor::run(source, options),
        "formation" => formation::run(source, options),
        "timed-plan" => timed_plan::run(source, options),
        "tube-nmpc" => tube_nmpc::run(source, options),
        "coupled-abstraction" => coupled::run(source, options),
        "navigation" => navigation::run(source, options),
        other => Err(source.error_at(
            kind.span(),
            format!(
                "unknown scenario kind `{other}` (known kinds: {})",
                KINDS.join(", ")
            ),
        )),
    }
}
