//! Running the `marmot` binary from tests as a user would, from the
//! repository root, with scratch directories for files the test writes.
#![allow(dead_code)]

pub mod csv;
pub mod navigation;
pub mod python;
pub mod schema;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// The repository root, where `scenarios/` lives.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `marmot ARGS` from the repository root.
pub fn marmot(args: &[&str]) -> Output {
    marmot_with_input(args, None)
}

/// Runs `marmot ARGS` from the repository root with `stdin` as standard input.
pub fn marmot_with_input(args: &[&str], stdin: Option<&str>) -> Output {
    marmot_in(&root(), args, stdin)
}

/// Runs `marmot ARGS` from `dir`.
pub fn marmot_in(dir: &Path, args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_marmot"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("marmot starts");
    let mut input = child.stdin.take().expect("stdin");
    if let Some(text) = stdin {
        input.write_all(text.as_bytes()).expect("write stdin");
    }
    drop(input);
    child.wait_with_output().expect("marmot finishes")
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Standard output parsed as JSON.
pub fn json(o: &Output) -> serde_json::Value {
    serde_json::from_str(&stdout(o)).expect("stdout is JSON")
}

/// A fresh, empty directory for one test's files.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// Writes `text` to `dir/name` and returns the path as a string.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write file");
    path.display().to_string()
}

/// Runs `marmot ARGS`, expecting bad input: exit 2, no panic; returns stderr.
pub fn bad(args: &[&str]) -> String {
    let o = marmot(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// Runs `marmot run SCENARIO --format json --out DIR` into a fresh `DIR`,
/// expecting exit 0; returns the summary printed and `DIR`.
pub fn run_into(name: &str, scenario: &str) -> (serde_json::Value, PathBuf) {
    command_into(name, &["run", scenario])
}

/// Runs `marmot ARGS --format json --out DIR` into a fresh `DIR`, expecting
/// exit 0 and a summary its schema accepts; returns it and `DIR`.
pub fn command_into(name: &str, args: &[&str]) -> (serde_json::Value, PathBuf) {
    let out = scratch(name).join("out");
    let out_text = out.display().to_string();
    let mut all = args.to_vec();
    all.extend(["--format", "json", "--out", &out_text]);
    let o = marmot(&all);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary = json(&o);
    schema::assert_matches_schema(&summary);
    (summary, out)
}
