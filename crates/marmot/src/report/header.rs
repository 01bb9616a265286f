//! The header every `summary.json` (and `--format json` output) starts with,
//! the same for every command and kind: what produced it, from which input,
//! and with which outcome. Its schema is `docs/schemas/header.schema.json`;
//! each kind's schema there extends it.

use std::collections::BTreeMap;
use std::time::Duration;

use mitl::Semantics;
use serde_json::{json, Map, Value};
use sha2::{Digest, Sha256};

use super::Answer;

/// The version of the summary layout: raised when a key of the header or of
/// a kind's summary moves or changes meaning.
pub const FORMAT_VERSION: u64 = 1;

/// The keys the header owns, in the order they are written. A kind's summary
/// key of the same name is dropped: the header says it.
const KEYS: [&str; 10] = [
    "format_version",
    "marmot_version",
    "command",
    "kind",
    "inputs",
    "semantics",
    "seeds",
    "passed",
    "exit_code",
    "wall_time_s",
];

/// A file a command read, identified by its content.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputFile {
    /// What the file is to the command: `scenario`, `word`, `wts`, `words`.
    pub role: &'static str,
    /// The path as given (or `<embedded: …>`, `<stdin>`).
    pub path: String,
    /// The SHA-256 of its bytes, in lower-case hexadecimal.
    pub sha256: String,
}

impl InputFile {
    /// The input `path` whose bytes are `bytes`.
    pub fn new(role: &'static str, path: &str, bytes: &[u8]) -> InputFile {
        let digest = Sha256::digest(bytes);
        InputFile {
            role,
            path: path.to_string(),
            sha256: digest.iter().map(|b| format!("{b:02x}")).collect(),
        }
    }
}

/// What the header reports of a run besides its answer, filled in by the
/// command and the scenario kind.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Facts {
    /// The files read, in the order they were read.
    pub inputs: Vec<InputFile>,
    /// The semantics the formulas were evaluated under (empty where none applies).
    pub semantics: Vec<Semantics>,
    /// The seeds of the random draws, by the scenario key that sets each.
    pub seeds: BTreeMap<String, u64>,
}

impl Facts {
    /// Adds `s` to the semantics used, once.
    pub fn use_semantics(&mut self, s: Semantics) {
        if !self.semantics.contains(&s) {
            self.semantics.push(s);
        }
    }
}

/// How the command ran: its name and its wall time.
#[derive(Clone, Copy, Debug)]
pub struct Stamp<'a> {
    /// `run`, `check`, `translate`, ...
    pub command: &'a str,
    /// From parsing the arguments to the report, before writing files.
    pub wall: Duration,
}

/// `body` with the header in front. The kind is the body's own `kind`
/// (a scenario's kind) or else the command's name.
pub fn stamped(body: &Value, facts: &Facts, answer: Answer, stamp: Stamp<'_>) -> Value {
    let kind = body
        .get("kind")
        .and_then(Value::as_str)
        .unwrap_or(stamp.command);
    let inputs: Vec<Value> = facts
        .inputs
        .iter()
        .map(|i| json!({"role": i.role, "path": i.path, "sha256": i.sha256}))
        .collect();
    let mut out = Map::new();
    let header = [
        json!(FORMAT_VERSION),
        json!(env!("CARGO_PKG_VERSION")),
        json!(stamp.command),
        json!(kind),
        json!(inputs),
        json!(facts.semantics.iter().map(|s| s.name()).collect::<Vec<_>>()),
        json!(facts.seeds),
        json!(answer == Answer::Positive),
        json!(answer.exit_code()),
        json!(stamp.wall.as_secs_f64()),
    ];
    for (key, value) in KEYS.into_iter().zip(header) {
        out.insert(key.to_string(), value);
    }
    if let Value::Object(fields) = body {
        for (key, value) in fields {
            if !KEYS.contains(&key.as_str()) {
                out.insert(key.clone(), value.clone());
            }
        }
    }
    Value::Object(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hash_is_the_sha256_of_the_bytes() {
        // FIPS 180-2, Appendix B.1: SHA-256("abc").
        let f = InputFile::new("scenario", "a.toml", b"abc");
        assert_eq!(
            f.sha256,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn the_header_comes_first_and_wins_over_the_body() {
        let body = json!({"name": "n", "kind": "monitor", "passed": "stale", "semantics": "weak"});
        let mut facts = Facts::default();
        facts.use_semantics(Semantics::Strict);
        facts.use_semantics(Semantics::Strict);
        let stamp = Stamp {
            command: "run",
            wall: Duration::from_millis(1500),
        };
        let s = stamped(&body, &facts, Answer::Negative, stamp);
        let keys: Vec<&str> = s
            .as_object()
            .expect("object")
            .keys()
            .map(String::as_str)
            .collect();
        assert_eq!(keys[..KEYS.len()], KEYS);
        assert_eq!(keys[KEYS.len()..], ["name"]);
        assert_eq!(s["kind"], "monitor");
        assert_eq!(s["passed"], false);
        assert_eq!(s["exit_code"], 1);
        assert_eq!(s["semantics"], json!(["strict"]));
        assert_eq!(s["wall_time_s"], 1.5);
    }
}
