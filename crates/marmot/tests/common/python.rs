//! Independent readers and writers from PyPI, in virtual environments the
//! tests create (`python3 -m venv`, under the target directory, kept between
//! runs). Without `python3 -m venv` or the packages a test is skipped with a
//! message; under `CI=true` it fails instead (`.ci/run` installs
//! python3-venv).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// How long making an environment may take.
const SETUP: Duration = Duration::from_secs(300);

/// The python of the virtual environment `name` with `packages`
/// installed, made when missing; `None` (skip, with a message) when it
/// cannot be made outside CI; under `CI=true` a failure instead.
pub fn venv(name: &str, packages: &[&str]) -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let python = dir.join("bin").join("python");
    let ready = dir.join("ready");
    if ready.exists() {
        return Some(python);
    }
    let _ = std::fs::remove_dir_all(&dir);
    let mut make = Command::new("python3");
    make.args(["-m", "venv"]).arg(&dir);
    let mut install = Command::new(&python);
    install
        .args(["-m", "pip", "install", "--quiet"])
        .args(packages);
    for step in [&mut make, &mut install] {
        let failed = match bounded(step, SETUP) {
            Ok(o) if o.status.success() => None,
            Ok(o) => Some(String::from_utf8_lossy(&o.stderr).into_owned()),
            Err(e) => Some(e),
        };
        if let Some(why) = failed {
            let reason = format!("cannot set up {packages:?} ({step:?}): {why}");
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "{reason}: required under CI=true (apt-get install -y python3-venv)"
            );
            eprintln!("skipped: {reason}");
            return None;
        }
    }
    std::fs::write(&ready, "").expect("mark the environment ready");
    Some(python)
}

/// Runs `command` with its output in files (so that no pipe fills up),
/// killing it past `limit`; `Err` when it cannot start.
pub fn bounded(command: &mut Command, limit: Duration) -> Result<Output, String> {
    static RUN: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = RUN.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("python-output")
        .join(std::process::id().to_string());
    std::fs::create_dir_all(&dir).expect("output dir");
    let (out, err) = (dir.join(format!("{k}.out")), dir.join(format!("{k}.err")));
    let file = |p: &Path| std::fs::File::create(p).expect("output file");
    let mut child = command
        .stdin(Stdio::null())
        .stdout(file(&out))
        .stderr(file(&err))
        .spawn()
        .map_err(|e| e.to_string())?;
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if started.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{command:?} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    Ok(Output {
        status,
        stdout: std::fs::read(&out).expect("stdout"),
        stderr: std::fs::read(&err).expect("stderr"),
    })
}
