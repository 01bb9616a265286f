//! A bench binary's progress, seen from outside the process: this test is
//! its own child, run as a bench would be (`--bench`, a size, with and
//! without `--quiet`), and its standard output and error are read back.
//! With `harness = false`, so that nothing but the child writes on them.

use std::process::{Command, Output};
use std::time::Duration;

/// Set in the child's environment.
const CHILD: &str = "PROGRESS_BENCH_CHILD";
const STEPS: u64 = 8;

/// What a bench does: a printer from its arguments, a counted stage, its
/// figures on standard output.
fn child() {
    let args = progress::BenchArgs::from_env();
    let _progress = args.printer("bench child");
    progress::stage("counting");
    progress::expect(Some(STEPS), "steps");
    for _ in 0..STEPS {
        std::thread::sleep(Duration::from_millis(40));
        progress::advance(1);
    }
    println!("figures of {}", args.rest.join(" "));
}

fn run(args: &[&str]) -> Output {
    let me = std::env::current_exe().expect("the test binary");
    let o = Command::new(me)
        .args(args)
        .env(CHILD, "1")
        .env("MARMOT_PROGRESS_MS", "20")
        .output()
        .expect("the child runs");
    assert!(o.status.success(), "{o:?}");
    o
}

/// The `done` of a line `bench child: counting: done/8 steps (T s)`.
fn count(line: &str) -> u64 {
    let rest = line
        .strip_prefix("bench child: counting: ")
        .and_then(|r| r.strip_suffix(" s)"))
        .unwrap_or_else(|| panic!("not a progress line: {line}"));
    let (count, seconds) = rest
        .split_once(" steps (")
        .unwrap_or_else(|| panic!("{line}"));
    assert!(seconds.parse::<f64>().is_ok(), "{line}");
    let (done, total) = count.split_once('/').unwrap_or_else(|| panic!("{line}"));
    assert_eq!(total, STEPS.to_string(), "{line}");
    done.parse().unwrap_or_else(|_| panic!("{line}"))
}

fn main() {
    if std::env::var_os(CHILD).is_some() {
        return child();
    }
    let loud = run(&["--bench", "7"]);
    assert_eq!(String::from_utf8_lossy(&loud.stdout), "figures of 7\n");
    let err = String::from_utf8_lossy(&loud.stderr);
    let counts: Vec<u64> = err.lines().map(count).collect();
    assert!(counts.len() >= 2, "a line every 20 ms of 320 ms: {err}");
    assert!(counts.windows(2).all(|w| w[0] <= w[1]), "{counts:?}");
    assert!(counts.iter().all(|&c| c <= STEPS), "{counts:?}");
    let quiet = run(&["7", "--quiet", "--bench"]);
    assert_eq!(String::from_utf8_lossy(&quiet.stdout), "figures of 7\n");
    assert!(quiet.stderr.is_empty(), "{quiet:?}");
    println!("bench_quiet: ok");
}
