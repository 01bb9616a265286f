//! The tour runs as written: every command example of README.md and
//! docs/*.md (their fenced `sh` blocks) runs, from a scratch directory that
//! sees `scenarios/` and `examples/` as the repository root has them, with
//! the exit code the text implies (0, or `# exit N` in the command's
//! comment) and, where a block shows output after a `$ command` line, that
//! output (`...` stands for lines or parts of a line left out; durations
//! such as `1.0 s` or `0.37 ms` vary and match any number).
//!
//! A block preceded by `<!-- tour: skip (REASON) -->` is not run; the
//! reason is required. Also here: every `marmot new KIND` template runs as
//! written, and `marmot run --list` lists the shipped scenarios.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{marmot, root, scratch, stderr, stdout};

/// One command of a document, with what the text shows of its outcome.
#[derive(Debug)]
struct Example {
    place: String,
    command: String,
    exit: i32,
    shown: Vec<String>,
}

/// The documents whose examples are run.
fn documents() -> Vec<PathBuf> {
    let mut docs = vec![root().join("README.md")];
    let mut more: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .expect("docs/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    more.sort();
    docs.extend(more);
    docs
}

/// The exit code a command's trailing comment announces (`# exit 1`), else 0.
fn announced_exit(command: &str) -> i32 {
    command
        .split_once(" # ")
        .and_then(|(_, comment)| comment.split("exit ").nth(1))
        .and_then(|rest| rest.chars().next())
        .and_then(|c| c.to_digit(10))
        .map_or(0, |d| d as i32)
}

/// The examples of one document, and the skipped blocks with their reasons.
fn examples(path: &Path) -> (Vec<Example>, Vec<String>) {
    let text = std::fs::read_to_string(path).expect("document");
    let name = path
        .strip_prefix(root())
        .unwrap_or(path)
        .display()
        .to_string();
    let lines: Vec<&str> = text.lines().collect();
    let (mut found, mut skipped) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < lines.len() {
        if lines[i].trim_end() != "```sh" {
            i += 1;
            continue;
        }
        let start = i + 1;
        let end = (start..lines.len())
            .find(|&j| lines[j].starts_with("```"))
            .unwrap_or_else(|| panic!("{name}:{start}: an unclosed block"));
        let marker = lines[..i].iter().rev().find(|l| !l.trim().is_empty());
        match marker.and_then(|m| m.trim().strip_prefix("<!-- tour: skip (")) {
            Some(rest) => {
                let reason = rest.trim_end_matches(") -->").trim();
                assert!(!reason.is_empty(), "{name}:{start}: a skip needs a reason");
                skipped.push(format!("{name}:{start}: {reason}"));
            }
            None => found.extend(block(&name, start, &lines[start..end])),
        }
        i = end + 1;
    }
    (found, skipped)
}

/// The commands of a block: `$ command` lines followed by the output they
/// show, or plain command lines (`\` continues a line).
fn block(name: &str, start: usize, lines: &[&str]) -> Vec<Example> {
    let dollar = lines.iter().any(|l| l.starts_with("$ "));
    let mut out: Vec<Example> = Vec::new();
    let mut pending = String::new();
    for (k, line) in lines.iter().enumerate() {
        let place = format!("{name}:{}", start + k + 1);
        if dollar {
            if let Some(command) = line.strip_prefix("$ ") {
                out.push(Example {
                    exit: announced_exit(command),
                    command: command.to_string(),
                    place,
                    shown: Vec::new(),
                });
            } else if let Some(last) = out.last_mut() {
                last.shown.push(line.to_string());
            }
            continue;
        }
        if line.trim().is_empty() || line.trim_start().starts_with('#') {
            continue;
        }
        match line.strip_suffix('\\') {
            Some(head) => pending.push_str(head),
            None => {
                let command = format!("{pending}{line}");
                pending.clear();
                out.push(Example {
                    exit: announced_exit(&command),
                    command,
                    place,
                    shown: Vec::new(),
                });
            }
        }
    }
    out
}

/// `line` with every duration (a number followed by ` s` or ` ms`) as `#`.
fn without_durations(line: &str) -> String {
    let words: Vec<&str> = line.split_whitespace().collect();
    let mut out = Vec::with_capacity(words.len());
    for (k, &w) in words.iter().enumerate() {
        let next = words
            .get(k + 1)
            .map(|n| n.trim_end_matches([',', ')', ';']));
        let number = w.parse::<f64>().is_ok();
        out.push(if number && matches!(next, Some("s" | "ms")) {
            "#"
        } else {
            w
        });
    }
    out.join(" ")
}

/// Whether `actual` is `shown` with the parts `...` leaves out.
fn line_matches(shown: &str, actual: &str) -> bool {
    let (shown, actual) = (without_durations(shown), without_durations(actual));
    let mut rest = actual.as_str();
    for (k, part) in shown.split("...").map(str::trim).enumerate() {
        match rest.find(part) {
            Some(at) if k > 0 || at == 0 || part.is_empty() => rest = &rest[at + part.len()..],
            _ => return false,
        }
    }
    true
}

/// Every shown line (but `...`) matches an output line, in order.
fn output_matches(shown: &[String], actual: &str) -> Result<(), String> {
    let mut lines = actual.lines();
    for want in shown.iter().map(|s| s.trim()).filter(|s| *s != "...") {
        if !lines.any(|got| line_matches(want, got.trim())) {
            return Err(format!("no output line (in order) shows `{want}`"));
        }
    }
    Ok(())
}

/// A scratch directory where `scenarios/` and `examples/` are the root's.
fn stage(name: &str) -> PathBuf {
    let dir = scratch(name);
    for shared in ["scenarios", "examples"] {
        std::os::unix::fs::symlink(root().join(shared), dir.join(shared)).expect("symlink");
    }
    dir
}

fn run_in(dir: &Path, command: &str) -> std::process::Output {
    let bin = Path::new(env!("CARGO_BIN_EXE_marmot"));
    let path = format!(
        "{}:{}",
        bin.parent().expect("bin dir").display(),
        std::env::var("PATH").unwrap_or_default()
    );
    Command::new("timeout")
        .args(["600", "bash", "-c", &format!("set -o pipefail; {command}")])
        .current_dir(dir)
        .env("PATH", path)
        .env("MARMOT_PROGRESS_MS", "3600000")
        .output()
        .expect("bash runs")
}

#[test]
fn every_command_example_of_readme_and_docs_runs_as_written() {
    let dir = stage("tour");
    let (mut all, mut skipped) = (Vec::new(), Vec::new());
    for doc in documents() {
        let (found, skips) = examples(&doc);
        all.extend(found);
        skipped.extend(skips);
    }
    assert!(all.len() >= 10, "too few examples found: {all:?}");
    eprintln!("skipped, with their reasons:\n  {}", skipped.join("\n  "));
    let mut failures = Vec::new();
    for e in &all {
        let o = run_in(&dir, &e.command);
        let code = o.status.code().unwrap_or(-1);
        if code != e.exit {
            failures.push(format!(
                "{}: `{}` exited {code}, the text implies {}: {}",
                e.place,
                e.command,
                e.exit,
                stderr(&o)
            ));
        } else if let Err(why) = output_matches(&e.shown, &stdout(&o)) {
            failures.push(format!(
                "{}: `{}`: {why}; it printed:\n{}",
                e.place,
                e.command,
                stdout(&o)
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn the_output_comparison_can_fail() {
    let shown = ["robot1: plan R1@0 ...; kept".to_string(), "...".to_string()];
    assert!(output_matches(&shown, "x\nrobot1: plan R1@0 R3@18; kept\n").is_ok());
    assert!(output_matches(&shown, "robot1: plan R2@0 R3@18; kept\n").is_err());
    assert!(line_matches("pairs in 1.0 s", "pairs in 2.7 s"));
    assert!(!line_matches("16 of 20 pairs", "15 of 20 pairs"));
    assert_eq!(
        announced_exit("marmot check -f p --word w.json  # exit 1: violated"),
        1
    );
}

#[test]
fn every_template_of_marmot_new_runs_as_written() {
    let dir = scratch("templates");
    for kind in [
        "monitor",
        "formation",
        "timed-plan",
        "tube-nmpc",
        "coupled-abstraction",
        "navigation",
    ] {
        let file = dir.join(format!("{kind}.toml"));
        let o = marmot(&["new", kind, "--output", file.to_str().expect("utf-8")]);
        assert_eq!(o.status.code(), Some(0), "{kind}: {}", stderr(&o));
        let text = std::fs::read_to_string(&file).expect("the template");
        assert!(
            text.starts_with("# "),
            "{kind}: the template opens with comments"
        );
        assert!(text.contains(&format!("kind = \"{kind}\"")), "{kind}");
        let bare = undocumented_keys(&text);
        assert!(bare.is_empty(), "{kind}: keys without a comment: {bare:?}");
        let path = file.to_str().expect("utf-8");
        let o = marmot(&["run", path, "--quiet", "--format", "json"]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{kind}: {}{}",
            stdout(&o),
            stderr(&o)
        );
        let summary = common::json(&o);
        assert_eq!(summary["kind"], kind);
        common::schema::assert_matches_schema(&summary);
        let again = marmot(&["new", kind, "--output", file.to_str().expect("utf-8")]);
        assert_eq!(
            again.status.code(),
            Some(2),
            "an existing file is not overwritten"
        );
    }
    let err = common::bad(&["new", "no-such-kind"]);
    assert!(
        err.contains("navigation"),
        "the possible kinds are named: {err}"
    );
}

/// The keys of a TOML template, as `table.key`, that no comment explains: a
/// key is explained when a line that sets it carries a comment or follows a
/// comment line (a key of an array of tables, such as `[[agents]]`, at one
/// of its entries). Lines inside multi-line strings and arrays are values.
fn undocumented_keys(text: &str) -> Vec<String> {
    let mut explained = std::collections::BTreeMap::<String, bool>::new();
    let (mut table, mut in_string, mut depth, mut after_comment) =
        (String::new(), false, 0i32, false);
    for line in text.lines() {
        let quotes = line.matches("\"\"\"").count() % 2 == 1;
        if in_string {
            in_string = !quotes;
            after_comment = false;
            continue;
        }
        let (code, comment) = outside_strings(line);
        if depth == 0 && line.starts_with('[') {
            table = code
                .trim()
                .trim_matches(|c| c == '[' || c == ']')
                .to_string();
        } else if depth == 0 && line.starts_with(|c: char| c.is_ascii_alphanumeric() || c == '"') {
            let key = format!("{table}.{}", line.split('=').next().unwrap_or("").trim());
            *explained.entry(key).or_default() |= comment || after_comment;
        }
        if !(depth == 0 && line.starts_with('[')) {
            depth += code.matches('[').count() as i32 - code.matches(']').count() as i32;
        }
        in_string = quotes;
        after_comment = line.trim_start().starts_with('#');
    }
    explained
        .into_iter()
        .filter(|(_, ok)| !ok)
        .map(|(k, _)| k)
        .collect()
}

/// A line without its quoted strings and comment, and whether it has a comment.
fn outside_strings(line: &str) -> (String, bool) {
    let mut code = String::new();
    let mut quoted = false;
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            '#' if !quoted => return (code, true),
            c if !quoted => code.push(c),
            _ => {}
        }
    }
    (code, false)
}

#[test]
fn a_template_key_without_a_comment_is_found() {
    let text = "# a template\nkind = \"k\"\nname = \"x\"\n\n[a] # a\nb = [\n  1,\n]  \nc = 1 # c\n\n[[d]]\ne = \"#\"\n\n[[d]]\n# e\ne = 2\nf = \"\"\"\ng = 1\n\"\"\"\n";
    assert_eq!(undocumented_keys(text), [".name", "a.b", "d.f"]);
}

#[test]
fn run_list_names_every_shipped_scenario() {
    let o = marmot(&["run", "--list"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let listed = stdout(&o);
    let mut files = Vec::new();
    for dir in ["scenarios", "scenarios/thesis"] {
        for e in std::fs::read_dir(root().join(dir)).expect("dir") {
            let p = e.expect("entry").path();
            if p.extension().is_some_and(|x| x == "toml") {
                files.push(
                    p.strip_prefix(root())
                        .expect("under root")
                        .display()
                        .to_string(),
                );
            }
        }
    }
    assert!(files.len() >= 10);
    for f in &files {
        let text = std::fs::read_to_string(root().join(f)).expect("scenario");
        let name = text
            .lines()
            .find_map(|l| l.strip_prefix("name = \""))
            .map(|n| n.trim_end_matches('"'))
            .expect("a name");
        let line = listed
            .lines()
            .find(|l| l.starts_with(f.as_str()))
            .unwrap_or_else(|| panic!("{f} not listed:\n{listed}"));
        assert!(line.ends_with(name), "{line}");
    }
    assert!(
        listed.starts_with("(default) scenarios/thesis/ch7-nexus.toml"),
        "{listed}"
    );
}

/// The `Examples:` lines of `marmot COMMAND --help`.
fn help_examples(command: &str) -> Vec<String> {
    let o = marmot(&[command, "--help"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    let examples = text.split_once("Examples").map_or("", |(_, e)| e);
    let mut commands: Vec<String> = Vec::new();
    for line in examples.lines().map(str::trim) {
        match commands.last_mut() {
            Some(last) if last.ends_with('\\') => {
                last.pop();
                last.push_str(line);
            }
            _ if line.starts_with("marmot ") => commands.push(line.to_string()),
            _ => {}
        }
    }
    commands
}

#[test]
fn the_files_every_help_names_are_shipped_and_its_quick_examples_run() {
    let dir = stage("tour-help");
    for command in [
        "run",
        "check",
        "formula",
        "translate",
        "collective",
        "agent",
        "deploy",
        "new",
    ] {
        let examples = help_examples(command);
        assert!(
            !examples.is_empty(),
            "`marmot {command} --help` shows no example"
        );
        for example in &examples {
            let command_part = example.split(" # ").next().unwrap_or(example);
            for word in command_part.split_whitespace() {
                let named = word.starts_with("examples/") || word.starts_with("scenarios/");
                if named {
                    assert!(
                        root().join(word).exists(),
                        "`{example}` names {word}, not shipped"
                    );
                }
            }
            let quick = ["check", "formula", "translate", "collective", "new"].contains(&command);
            if quick {
                let o = run_in(&dir, example);
                let code = o.status.code().unwrap_or(-1);
                assert!(
                    [0, 1, 3].contains(&code),
                    "`{example}` exited {code}: {}",
                    stderr(&o)
                );
            }
        }
    }
    let o = marmot(&["check", "--help"]);
    let help = stdout(&o);
    for key in ["initial =", "states =", "transitions =", "runs.r1"] {
        assert!(
            help.contains(key),
            "check --help documents the WTS file's `{key}`"
        );
    }
}
