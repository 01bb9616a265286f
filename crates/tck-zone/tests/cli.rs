//! The binary: `empty` exit 0, `non-empty` exit 1, located errors exit 2.

use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Runs the binary on `text` written to a fresh file (tests run in parallel).
fn run(text: &str, args: &[&str]) -> (i32, String, String) {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    let file = std::env::temp_dir().join(format!("tck-zone-cli-{}-{n}.tck", std::process::id()));
    std::fs::write(&file, text).expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_tck-zone"))
        .arg(&file)
        .args(args)
        .output()
        .expect("runs");
    let _ = std::fs::remove_file(&file);
    (
        out.status.code().expect("exit code"),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const LOOP: &str = "system:s\nevent:a\nclock:1:x\nprocess:P\n\
                    location:P:l0{initial: : labels:acc}\nedge:P:l0:l0:a{provided:x>=1 : do:x=0}\n";

#[test]
fn verdicts_are_printed_and_returned() {
    let (code, out, err) = run(LOOP, &["--labels", "acc"]);
    assert_eq!((code, out.trim()), (1, "non-empty"), "{err}");
    let (code, out, _) = run(LOOP, &["--labels", "acc,other"]);
    assert_eq!((code, out.trim()), (0, "empty"));
}

#[test]
fn bad_input_is_located() {
    let (code, _, err) = run(&LOOP.replace("x>=1", "x>=1||x<1"), &["-l", "acc"]);
    assert_eq!(code, 2);
    assert!(err.contains("line 6, column 29"), "{err}");
    let (code, _, err) = run(LOOP, &["--bogus"]);
    assert_eq!(code, 2);
    assert!(err.contains("usage"), "{err}");
}

/// `n` clocks, each reset once it reaches 1 by its own edge of one location:
/// the orders of the clocks' fractional parts make many zones.
fn clocks(n: usize) -> String {
    let mut text = String::from("system:s\nevent:a\n");
    for i in 0..n {
        text += &format!("clock:1:x{i}\n");
    }
    text += "process:P\nlocation:P:l0{initial: : labels:acc}\n";
    for i in 0..n {
        text += &format!("edge:P:l0:l0:a{{provided:x{i}>=1 : do:x{i}=0}}\n");
    }
    text
}

/// `marmot translate --formula 'G (p -> F[10,10.5] q)' --to tck` has 49
/// clocks, a DBM of 50² bounds per state: the old default of 5,000,000
/// states meant about 200 GB, and the binary was killed for want of memory.
/// The memory budget stops such a file with a report, and within it.
#[test]
fn the_memory_budget_bounds_large_zone_graphs() {
    let n = 40;
    let (code, _, err) = run(&clocks(n), &["--labels", "acc", "--max-memory", "4"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("memory budget of 4 MiB"), "{err}");
    assert!(err.contains("of 40 clocks"), "{err}");
    let states: usize = err
        .split(" after ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .expect("the states stored");
    let dbm = (n + 1) * (n + 1) * 8;
    assert!(
        states > 0 && 2 * states * dbm <= 4 << 20,
        "{states} states: {err}"
    );
    let (code, out, err) = run(&clocks(2), &["--labels", "acc", "--max-memory", "4"]);
    assert_eq!((code, out.trim()), (1, "non-empty"), "{err}");
}
