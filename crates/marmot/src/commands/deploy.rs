//! `marmot deploy SCENARIO`: one `marmot agent` process per robot of a
//! `tube-nmpc` team on this machine, Zenoh peers on loopback ports chosen
//! free here (agent `i` listens on its own and connects to those of the
//! agents before it that it reads or that read it, Section 4.2.2); each agent simulates its own plant and writes its part
//! of the run; the parts are assembled and reported as `marmot run` reports
//! the in-process run, with the deployment's faults and traffic added
//! under `deployment`. The agents' logs and traces stay in `DIR/agents` with
//! `--out DIR`; without it they go to a temporary directory, removed after
//! a successful run and kept (and named in the error) after a failed one. Every process is killed if the run fails or passes
//! its time limit. Unless `--quiet`, progress lines on standard error give
//! the periods the whole team has done, read from the agents' own
//! `robot L: period k/K` lines on their way to the logs.

use std::io::{BufRead, BufReader, Write};
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStderr, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use control::decentralized::Trace;
use serde_json::json;

use super::agent::{scenario_key, Part};
use crate::cli::DeployArgs;
use crate::input::Source;
use crate::report::header::InputFile;
use crate::report::Report;
use crate::scenario::tube_nmpc::Opened;

/// The agents' processes, killed when dropped, and the threads copying
/// their standard error to their logs.
struct Agents {
    children: Vec<(String, Child)>,
    copiers: Vec<JoinHandle<()>>,
    /// Per agent, the periods it has done, as its lines say.
    reached: Arc<Vec<AtomicU64>>,
}

impl Drop for Agents {
    fn drop(&mut self) {
        for (_, child) in &mut self.children {
            let _ = child.kill();
            let _ = child.wait();
        }
        for copier in self.copiers.drain(..) {
            let _ = copier.join();
        }
    }
}

/// The periods an agent's line says it has done: `k` when it starts period
/// `k` (`robot L: period k/K`), all `periods` when it is done.
fn periods_done(line: &str, periods: u64) -> Option<u64> {
    let (_, rest) = line.strip_prefix("robot ")?.rsplit_once(": ")?;
    if rest.starts_with("done") {
        return Some(periods);
    }
    let (k, _) = rest.strip_prefix("period ")?.split_once('/')?;
    k.parse().ok()
}

/// Copies the agent's standard error to its log, line by line, and counts
/// the periods its lines report in `reached`.
fn copy_log(
    stderr: ChildStderr,
    mut log: std::fs::File,
    agent: usize,
    reached: Arc<Vec<AtomicU64>>,
    periods: u64,
) -> JoinHandle<()> {
    std::thread::spawn(move || {
        let mut input = BufReader::new(stderr);
        let mut line = Vec::new();
        while input.read_until(b'\n', &mut line).is_ok_and(|n| n > 0) {
            // A log that cannot be written must not stop the draining:
            // the agent would block on a full pipe.
            let _ = log.write_all(&line);
            if let Some(k) = periods_done(&String::from_utf8_lossy(&line), periods) {
                reached[agent].fetch_max(k, Ordering::Relaxed);
            }
            line.clear();
        }
    })
}

impl Agents {
    /// Waits for every agent to exit, at most `limit`; the first failure or
    /// the limit is an error naming the agent and its log.
    fn wait(&mut self, limit: Duration, logs: &Path) -> anyhow::Result<()> {
        let until = Instant::now() + limit;
        let mut done: Vec<Option<ExitStatus>> = vec![None; self.children.len()];
        let mut shown = 0;
        while done.iter().any(Option::is_none) {
            shown = self.show_team_periods(shown);
            for ((label, child), status) in self.children.iter_mut().zip(&mut done) {
                if status.is_some() {
                    continue;
                }
                if let Some(s) = child.try_wait()? {
                    if !s.success() {
                        bail!(
                            "agent {label} failed ({s}); its log: {}",
                            log_path(logs, label).display()
                        );
                    }
                    *status = Some(s);
                }
            }
            if Instant::now() >= until {
                bail!(
                    "the agents did not finish within {} s (raise it with --timeout-s); logs in {}",
                    limit.as_secs_f64(),
                    logs.display()
                );
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        self.show_team_periods(shown);
        Ok(())
    }

    /// Advances the progress count from `shown` to the periods every agent
    /// has done, and returns that.
    fn show_team_periods(&self, shown: u64) -> u64 {
        let team = self
            .reached
            .iter()
            .map(|r| r.load(Ordering::Relaxed))
            .min()
            .unwrap_or(0);
        progress::advance(team.saturating_sub(shown));
        team.max(shown)
    }
}

fn log_path(dir: &Path, label: &str) -> PathBuf {
    dir.join(format!("robot-{label}.log"))
}

fn trace_path(dir: &Path, label: &str) -> PathBuf {
    dir.join(format!("robot-{label}.json"))
}

/// The loopback ports agents listen on: from here up to (not including)
/// [`PORTS_END`], below the ranges systems hand out to outgoing
/// connections (32768-60999 on Linux, 49152-65535 elsewhere). A port picked
/// in those ranges can be taken by an earlier agent's outgoing connection
/// before its own agent listens on it (seen with 50 agents).
const PORTS_FIRST: u16 = 20_000;
/// The end of the agents' port range.
const PORTS_END: u16 = 32_768;

/// `count` loopback ports free now, tried from an offset given by this
/// process's id (so that two deployments at once rarely try the same ones).
fn free_ports(count: usize) -> anyhow::Result<Vec<u16>> {
    let span = PORTS_END - PORTS_FIRST;
    let offset = (std::process::id() % u32::from(span)) as u16;
    let mut ports = Vec::with_capacity(count);
    for n in 0..span {
        if ports.len() == count {
            break;
        }
        let port = PORTS_FIRST + (offset + n) % span;
        if TcpListener::bind(("127.0.0.1", port)).is_ok() {
            ports.push(port);
        }
    }
    if ports.len() < count {
        bail!(
            "only {} of the {count} loopback ports needed are free in {PORTS_FIRST}..{PORTS_END}",
            ports.len()
        );
    }
    Ok(ports)
}

/// The agents before `i` that it talks to: those it reads (`N_i`) and those
/// that read it. Agent `i` connects to their endpoints; the later ones
/// connect to its own.
fn earlier_links(neighbours: &[Vec<usize>], i: usize) -> Vec<usize> {
    (0..i)
        .filter(|&j| neighbours[i].contains(&j) || neighbours[j].contains(&i))
        .collect()
}

/// Deploys, runs and reports the scenario, with progress lines on standard
/// error unless `quiet`.
pub fn run(args: &DeployArgs, quiet: bool) -> anyhow::Result<Report> {
    let source = Source::read(&args.scenario)?;
    let _progress = progress::Printer::start(format!("marmot deploy {}", source.name), quiet);
    let opened = Opened::open(&source)?;
    let faults = super::agent::fault_plan(&args.faults)?;
    let labels = opened.labels().to_vec();
    let dir = match &args.output.out {
        Some(out) => out.join("agents"),
        None => std::env::temp_dir().join(format!("marmot-deploy-{}", std::process::id())),
    };
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let endpoints: Vec<String> = free_ports(labels.len())?
        .iter()
        .map(|p| format!("tcp/127.0.0.1:{p}"))
        .collect();
    let exe = std::env::current_exe().context("cannot find the marmot executable")?;
    let started = Instant::now();
    let periods = opened.periods() as u64;
    let mut agents = Agents {
        children: Vec::new(),
        copiers: Vec::new(),
        reached: Arc::new(labels.iter().map(|_| AtomicU64::new(0)).collect()),
    };
    progress::stage("the agents' closed loop (Section 4.3.2)");
    progress::expect(Some(periods), "periods");
    for (i, label) in labels.iter().enumerate() {
        let log = std::fs::File::create(log_path(&dir, label))?;
        let mut cmd = Command::new(&exe);
        cmd.arg("agent")
            .arg(&args.scenario)
            .args(["--robot", label, "--listen", &endpoints[i]])
            .arg("--trace")
            .arg(trace_path(&dir, label))
            .args(["--deadline-ms", &args.deadline_ms.to_string()]);
        for j in earlier_links(opened.neighbours(), i) {
            cmd.args(["--connect", &endpoints[j]]);
        }
        if let Some(c) = &args.zenoh_config {
            cmd.arg("--zenoh-config").arg(c);
        }
        cmd.args(["--loss", &args.faults.loss.to_string()])
            .args(["--fault-seed", &args.faults.fault_seed.to_string()]);
        if let Some(d) = &args.faults.delay_ms {
            cmd.args(["--delay-ms", d]);
        }
        if let Some(r) = &args.record {
            cmd.arg("--record").arg(r.join(format!("robot-{label}")));
        }
        let mut child = cmd
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .with_context(|| format!("cannot start agent {label}"))?;
        if let Some(stderr) = child.stderr.take() {
            let reached = Arc::clone(&agents.reached);
            agents
                .copiers
                .push(copy_log(stderr, log, i, reached, periods));
        }
        agents.children.push((label.clone(), child));
    }
    agents.wait(Duration::from_secs_f64(args.timeout_s), &dir)?;
    drop(agents);
    progress::stage("assembling and checking the run");
    let wall = started.elapsed().as_secs_f64();
    let parts: Vec<Part> = labels
        .iter()
        .map(|l| Part::read(&trace_path(&dir, l)))
        .collect::<anyhow::Result<_>>()?;
    if args.output.out.is_none() {
        // The agents' files were only the way to assemble the run.
        let _ = std::fs::remove_dir_all(&dir);
    }
    let trace = assemble(&opened, &parts)?;
    let mut report = opened.report(&source, &trace, wall, args.output.out.is_some())?;
    report.summary["deployment"] = deployment_json(&args.scenario, &parts, &endpoints);
    report.summary["deployment"]["injected"] = faults.map_or(
        serde_json::Value::Null,
        |f| json!({ "loss": f.loss, "delay_s": [f.delay.0, f.delay.1], "seed": f.seed }),
    );
    report.text.push_str(&deployment_text(&parts));
    report.facts.inputs.insert(
        0,
        InputFile::new("scenario", &source.name, source.text.as_bytes()),
    );
    Ok(report)
}

/// The team's trace from the agents' parts.
fn assemble(opened: &Opened, parts: &[Part]) -> anyhow::Result<Trace> {
    let times = parts.first().map(|p| p.times.clone()).unwrap_or_default();
    for p in parts {
        if p.times != times {
            bail!(
                "agent {}: its output times differ from agent {}'s",
                p.robot,
                parts[0].robot
            );
        }
    }
    let h = opened.step();
    Ok(Trace {
        times,
        sampling_times: (0..opened.periods()).map(|k| k as f64 * h).collect(),
        agents: parts
            .iter()
            .map(Part::trace)
            .collect::<anyhow::Result<_>>()?,
        messages: parts.iter().map(|p| p.solves.len() as u64).sum(),
    })
}

fn deployment_json(scenario: &Path, parts: &[Part], endpoints: &[String]) -> serde_json::Value {
    json!({
        "processes": parts.len(),
        "key_prefix": format!("marmot/{}", runtime::keys::chunk(&scenario_key(scenario))),
        "agents": parts.iter().zip(endpoints).map(|(p, e)| json!({
            "robot": p.robot,
            "endpoint": e,
            "late_periods": p.faults.late_periods,
            "silenced": p.faults.silenced,
            "malformed_payloads": p.faults.malformed,
            "lost": p.faults.lost,
            "delayed": p.faults.delayed,
            "reordered": p.faults.reordered,
            "rejoined": p.faults.rejoined,
            "down_periods": p.faults.down_periods,
            "stale_reads": p.stale.len(),
            "largest_growth": p.stale.iter().filter_map(|s| s.3).fold(0.0, f64::max),
            "messages_sent": p.traffic.messages,
            "bytes_sent": p.traffic.bytes,
            "wall_time_s": p.wall_s,
        })).collect::<Vec<_>>(),
    })
}

fn deployment_text(parts: &[Part]) -> String {
    let late: usize = parts.iter().map(|p| p.faults.late_periods.len()).sum();
    let silenced: usize = parts.iter().map(|p| p.faults.silenced.len()).sum();
    let bytes: u64 = parts.iter().map(|p| p.traffic.bytes).sum();
    let lost: u64 = parts.iter().map(|p| p.faults.lost).sum();
    let stale: usize = parts.iter().map(|p| p.stale.len()).sum();
    let mut text = format!(
        "  deployed: {} agent processes over Zenoh, {late} late period(s), {silenced} neighbour(s) silenced, {bytes} bytes sent\n",
        parts.len()
    );
    if lost > 0 || stale > 0 {
        text.push_str(&format!(
            "  injected faults: {lost} prediction(s) lost, {stale} overdue prediction(s) read with grown distances\n"
        ));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::periods_done;

    #[test]
    fn an_agent_s_lines_give_the_periods_it_has_done() {
        assert_eq!(periods_done("robot 2: period 0/30\n", 30), Some(0));
        assert_eq!(periods_done("robot a: b: period 17/30", 30), Some(17));
        assert_eq!(periods_done("robot 2: period 17/30", 30), Some(17));
        assert_eq!(
            periods_done("robot 2: done, 0 late period(s)", 30),
            Some(30)
        );
        assert_eq!(
            periods_done("rejoined at period 4 (journal up to 2)", 30),
            None
        );
        assert_eq!(periods_done("robot 2: period x/30", 30), None);
    }
}
