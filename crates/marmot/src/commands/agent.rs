//! `marmot agent SCENARIO --robot LABEL`: one robot of a `tube-nmpc` team
//! in its own process. It simulates its own plant, solves its own DFHOCP
//! and exchanges predictions with its neighbours over Zenoh
//! ([`runtime::ZenohPeer`], the protocol of `docs/runtime.md`); at the end it
//! writes its part of the run (`--trace FILE`), which `marmot deploy`
//! assembles into the report of `marmot run`.

use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use control::decentralized::{
    AgentTrace, Arrival, Checkpoint, FaultPlan, Message, Rendezvous, SolveRecord, StaleRead,
    Transport,
};
use control::nmpc::{ConstraintId, SolveStatus};
use runtime::{loopback_config, PeerSettings, Timing, ZenohPeer};
use serde::{Deserialize, Serialize};

use super::journal::{self, Writer};
use crate::cli::{AgentArgs, FaultArgs};
use crate::input::Source;
use crate::scenario::tube_nmpc::Opened;

/// Runs one agent; writes its trace file if asked.
pub fn run(args: &AgentArgs) -> anyhow::Result<()> {
    let source = Source::read(&args.scenario)?;
    let opened = Opened::open(&source)?;
    let labels = opened.labels();
    let Some(me) = labels.iter().position(|l| *l == args.robot) else {
        bail!(
            "--robot {}: the scenario {} has no agent of that label (labels: {})",
            args.robot,
            args.scenario.display(),
            labels.join(", ")
        );
    };
    let faults = fault_plan(&args.faults)?;
    let earlier = match &args.checkpoint {
        Some(path) => journal::read(path)?,
        None => journal::Journal::default(),
    };
    if let (Some(last), Some(path)) = (earlier.entries.last(), &args.checkpoint) {
        if last.checkpoint().period >= opened.periods() {
            bail!(
                "--checkpoint {}: the run it records is complete (remove the file to start afresh)",
                path.display()
            );
        }
    }
    let config = match &args.zenoh_config {
        Some(path) => zenoh::Config::from_file(path)
            .map_err(|e| anyhow::anyhow!("--zenoh-config {}: {e}", path.display()))?,
        None => explicit_only()?,
    };
    let config = loopback_config(config, &args.listen, &args.connect)
        .context("--listen/--connect: Zenoh refused the endpoints")?;
    let neighbours = opened.neighbours();
    let settings = PeerSettings {
        scenario: scenario_key(&args.scenario),
        labels: labels.to_vec(),
        me,
        reads: neighbours[me].clone(),
        readers: (0..labels.len())
            .filter(|&j| neighbours[j].contains(&me))
            .collect(),
        step: opened.step(),
        dim: opened.position_dim(),
        deadline: Duration::from_millis(args.deadline_ms),
        start_deadline: Duration::from_secs_f64(args.start_timeout_s),
        faults,
        record: args.record.clone(),
    };
    let peer = ZenohPeer::join(settings, config).context(
        "joining the team (the start waits --start-timeout-s for the neighbours to appear)",
    )?;
    let mut writer = args
        .checkpoint
        .as_deref()
        .map(|path| Writer::open(path, earlier.length))
        .transpose()?;
    let mut entries = earlier.entries;
    let from = match entries.last().map(journal::Entry::checkpoint) {
        Some(at) => Some(rejoin(&opened, &peer, &at, &mut entries, writer.as_mut())?),
        None => None,
    };
    let first = from.as_ref().map_or(0, |c| c.period);
    let pace = args.pace_ms.map(Duration::from_millis);
    let now = Instant::now();
    let started = pace.map_or(now, |p| now.checked_sub(p * first as u32).unwrap_or(now));
    let mut paced = Paced {
        peer,
        pace,
        started,
        label: args.robot.clone(),
        periods: opened.periods(),
    };
    let mut journal_error = None;
    let (times, trace) = opened.run_agent(
        &source,
        me,
        &mut paced,
        from.as_ref(),
        |checkpoint, trace, times| {
            if let Some(w) = writer.as_mut() {
                let entry = journal::Entry::of_period(checkpoint, trace, times);
                if let Err(e) = w.append(&entry) {
                    journal_error.get_or_insert(e);
                }
            }
        },
    )?;
    if let Some(e) = journal_error {
        return Err(e);
    }
    paced.peer.finish(opened.periods().saturating_sub(1));
    let wall = now.elapsed().as_secs_f64();
    let (mut all_times, mut all, down) = journal::replay(&entries)?;
    all_times.extend(times);
    append(&mut all, trace);
    let part = Part::new(&args.robot, all_times, &all, &paced.peer, down, wall);
    eprintln!(
        "robot {}: done, {} late period(s), {} fallback(s), {} message(s), {} byte(s)",
        args.robot,
        part.faults.late_periods.len(),
        all.fallbacks(),
        part.traffic.messages,
        part.traffic.bytes
    );
    if let Some(path) = &args.trace {
        part.write(path)?;
    }
    paced.peer.close()?;
    Ok(())
}

/// A restart: where the team is now (one period past the newest prediction
/// heard, at least the journal's next period); the periods between spent
/// down, journaled. Returns the checkpoint to resume from.
fn rejoin(
    opened: &Opened,
    peer: &ZenohPeer,
    at: &Checkpoint,
    entries: &mut Vec<journal::Entry>,
    mut writer: Option<&mut Writer>,
) -> anyhow::Result<Checkpoint> {
    let now = peer
        .newest_heard()
        .map_or(at.period, |p| (p + 1).max(at.period))
        .min(opened.periods());
    let inputs = at.plan.len() / opened.horizon_steps().max(1);
    for k in at.period..now {
        let entry = journal::Entry::down(k, at, opened.step(), opened.outputs_per_period(), inputs);
        if let Some(w) = writer.as_deref_mut() {
            w.append(&entry)?;
        }
        entries.push(entry);
    }
    eprintln!(
        "rejoined at period {now} (journal up to period {}, down {} period(s))",
        at.period,
        now - at.period
    );
    Ok(Checkpoint {
        period: now,
        ..at.clone()
    })
}

/// `rest` appended to `all`.
fn append(all: &mut AgentTrace, rest: AgentTrace) {
    all.states.extend(rest.states);
    all.nominal.extend(rest.nominal);
    all.inputs.extend(rest.inputs);
    all.nominal_inputs.extend(rest.nominal_inputs);
    all.disturbances.extend(rest.disturbances);
    all.solves.extend(rest.solves);
    all.stale.extend(rest.stale);
    all.predicted.extend(rest.predicted);
}

/// The injected faults of `--loss`, `--delay-ms A..B`, `--fault-seed`
/// (none when there is no loss and no delay).
pub fn fault_plan(args: &FaultArgs) -> anyhow::Result<Option<FaultPlan>> {
    let delay = match &args.delay_ms {
        None => (0.0, 0.0),
        Some(range) => {
            let parsed = range.split_once("..").and_then(|(a, b)| {
                Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?))
            });
            let Some((a, b)) = parsed else {
                bail!("--delay-ms {range}: expected A..B in milliseconds, e.g. 5..40");
            };
            (a / 1e3, b / 1e3)
        }
    };
    if args.loss == 0.0 && delay == (0.0, 0.0) {
        return Ok(None);
    }
    let plan = FaultPlan::new(args.loss, delay, args.fault_seed)
        .map_err(|e| anyhow::anyhow!("--loss/--delay-ms: {e}"))?;
    Ok(Some(plan))
}

/// Zenoh's default configuration with gossip off: without a
/// `--zenoh-config`, an agent connects to the `--connect` endpoints only
/// (gossip would connect every peer to every other one it hears of: with
/// 50 robots, 1225 connections whose handshakes kept some robots from
/// seeing their neighbours within the start deadline).
fn explicit_only() -> anyhow::Result<zenoh::Config> {
    let mut config = zenoh::Config::default();
    config
        .insert_json5("scouting/gossip/enabled", "false")
        .map_err(|e| anyhow::anyhow!("Zenoh refused to turn gossip off: {e}"))?;
    Ok(config)
}

/// The scenario's key chunk: its file stem.
pub fn scenario_key(path: &Path) -> String {
    path.file_stem()
        .map_or_else(|| "scenario".into(), |s| s.to_string_lossy().into_owned())
}

/// The peer, with periods optionally paced to wall-clock time and progress
/// printed on standard error (`robot L: period k/K`).
struct Paced {
    peer: ZenohPeer,
    pace: Option<Duration>,
    started: Instant,
    label: String,
    periods: usize,
}

impl Transport for Paced {
    fn publish(&mut self, agent: usize, period: usize, positions: &[f64]) {
        self.peer.publish(agent, period, positions);
    }
    fn latest(&self, agent: usize) -> Option<Message<'_>> {
        self.peer.latest(agent)
    }
}

impl Rendezvous for Paced {
    fn arrive(&mut self, agent: usize, period: usize) -> Arrival {
        if let Some(pace) = self.pace {
            let due = self.started + pace * period as u32;
            std::thread::sleep(due.saturating_duration_since(Instant::now()));
        }
        eprintln!("robot {}: period {period}/{}", self.label, self.periods);
        self.peer.arrive(agent, period)
    }
}

/// One agent's part of a run, as its trace file holds it.
#[derive(Serialize, Deserialize)]
pub struct Part {
    /// The robot's label.
    pub robot: String,
    /// Output times.
    pub times: Vec<f64>,
    /// Real states.
    pub states: Vec<Vec<f64>>,
    /// Nominal states.
    pub nominal: Vec<Vec<f64>>,
    /// Applied inputs.
    pub inputs: Vec<Vec<f64>>,
    /// Nominal inputs.
    pub nominal_inputs: Vec<Vec<f64>>,
    /// Disturbances.
    pub disturbances: Vec<Vec<f64>>,
    /// Solve records.
    pub solves: Vec<Solve>,
    /// Overdue predictions read.
    pub stale: Vec<StaleFile>,
    /// Per period, the trajectory it published ([`AgentTrace::predicted`];
    /// empty for a period spent down).
    pub predicted: Vec<Vec<f64>>,
    /// The network's faults.
    pub faults: FaultsFile,
    /// What it sent.
    pub traffic: TrafficFile,
    /// Its periods and the predictions it received, stamped (`docs/runtime.md`).
    pub timing: Timing,
    /// Wall time from the start of period 0, seconds.
    pub wall_s: f64,
}

/// A [`SolveRecord`] in a trace file.
#[derive(Serialize, Deserialize)]
pub struct Solve {
    period: usize,
    status: String,
    worst: Option<(String, usize, usize)>,
    worst_violation: Option<f64>,
    fallback: bool,
    late: bool,
    solve_time_s: f64,
    cost: Option<f64>,
    inner_iterations: usize,
    violation: Option<f64>,
}

/// [`runtime::Faults`] in a trace file.
#[derive(Serialize, Deserialize)]
pub struct FaultsFile {
    /// Periods whose deadline passed.
    pub late_periods: Vec<usize>,
    /// (neighbour, period) at which a neighbour fell silent.
    pub silenced: Vec<(String, usize)>,
    /// Payloads dropped as malformed.
    pub malformed: u64,
    /// Predictions dropped as injected losses.
    pub lost: u64,
    /// Predictions held back by an injected delay.
    pub delayed: u64,
    /// Predictions that arrived after a newer one.
    pub reordered: u64,
    /// (neighbour, period) at which a silent neighbour was read again.
    pub rejoined: Vec<(String, usize)>,
    /// Periods this robot spent down (its process killed, then restarted).
    pub down_periods: Vec<usize>,
}

/// A [`StaleRead`] in a trace file: (period, neighbour index, periods
/// overdue, distance growth; `null`: unbounded).
pub type StaleFile = (usize, usize, usize, Option<f64>);

/// A [`StaleRead`] as a trace file holds it.
pub fn stale_to(s: &StaleRead) -> StaleFile {
    (s.period, s.neighbour, s.overdue, finite(s.growth))
}

/// A [`StaleRead`] back.
pub fn stale_from(&(period, neighbour, overdue, growth): &StaleFile) -> StaleRead {
    StaleRead {
        period,
        neighbour,
        overdue,
        growth: growth.unwrap_or(f64::INFINITY),
    }
}

/// [`runtime::Traffic`] in a trace file.
#[derive(Serialize, Deserialize)]
pub struct TrafficFile {
    /// Messages put.
    pub messages: u64,
    /// Payload bytes put.
    pub bytes: u64,
}

impl Part {
    fn new(
        robot: &str,
        times: Vec<f64>,
        t: &AgentTrace,
        peer: &ZenohPeer,
        down_periods: Vec<usize>,
        wall_s: f64,
    ) -> Part {
        let (faults, traffic) = (peer.faults(), peer.traffic());
        Part {
            robot: robot.to_string(),
            times,
            states: t.states.clone(),
            nominal: t.nominal.clone(),
            inputs: t.inputs.clone(),
            nominal_inputs: t.nominal_inputs.clone(),
            disturbances: t.disturbances.clone(),
            solves: t.solves.iter().map(Solve::from_record).collect(),
            stale: t.stale.iter().map(stale_to).collect(),
            predicted: t.predicted.clone(),
            faults: FaultsFile {
                late_periods: faults.late_periods,
                silenced: faults.silenced,
                malformed: faults.malformed,
                lost: faults.lost,
                delayed: faults.delayed,
                reordered: faults.reordered,
                rejoined: faults.rejoined,
                down_periods,
            },
            traffic: TrafficFile {
                messages: traffic.messages,
                bytes: traffic.bytes,
            },
            timing: peer.timing(),
            wall_s,
        }
    }

    fn write(&self, path: &Path) -> anyhow::Result<()> {
        let text = serde_json::to_string(self)?;
        std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
    }

    /// Reads a trace file written by `marmot agent --trace`.
    pub fn read(path: &Path) -> anyhow::Result<Part> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        serde_json::from_str(&text)
            .with_context(|| format!("{}: not an agent trace", path.display()))
    }

    /// The [`AgentTrace`] back.
    pub fn trace(&self) -> anyhow::Result<AgentTrace> {
        Ok(AgentTrace {
            states: self.states.clone(),
            nominal: self.nominal.clone(),
            inputs: self.inputs.clone(),
            nominal_inputs: self.nominal_inputs.clone(),
            disturbances: self.disturbances.clone(),
            solves: self
                .solves
                .iter()
                .map(Solve::to_record)
                .collect::<anyhow::Result<_>>()?,
            stale: self.stale.iter().map(stale_from).collect(),
            predicted: self.predicted.clone(),
        })
    }
}

/// NaN (a late period's cost) as `null`.
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl Solve {
    /// The record as a trace file holds it.
    pub fn from_record(r: &SolveRecord) -> Solve {
        let (status, worst, worst_violation) = match r.status {
            SolveStatus::Converged => ("converged", None, None),
            SolveStatus::MaxIterations => ("max_iterations", None, None),
            SolveStatus::NotFinite => ("not_finite", None, None),
            SolveStatus::Infeasible { worst, violation } => {
                ("infeasible", Some(constraint_to(worst)), Some(violation))
            }
        };
        Solve {
            period: r.period,
            status: status.into(),
            worst,
            worst_violation,
            fallback: r.fallback,
            late: r.late,
            solve_time_s: r.solve_time.as_secs_f64(),
            cost: finite(r.cost),
            inner_iterations: r.inner_iterations,
            violation: finite(r.violation),
        }
    }

    /// The record back.
    pub fn to_record(&self) -> anyhow::Result<SolveRecord> {
        let status = match (self.status.as_str(), &self.worst, self.worst_violation) {
            ("converged", _, _) => SolveStatus::Converged,
            ("max_iterations", _, _) => SolveStatus::MaxIterations,
            ("not_finite", _, _) => SolveStatus::NotFinite,
            ("infeasible", Some(w), Some(violation)) => SolveStatus::Infeasible {
                worst: constraint_from(w)?,
                violation,
            },
            (other, _, _) => bail!("period {}: unknown solve status `{other}`", self.period),
        };
        Ok(SolveRecord {
            period: self.period,
            status,
            fallback: self.fallback,
            late: self.late,
            solve_time: Duration::from_secs_f64(self.solve_time_s.max(0.0)),
            cost: self.cost.unwrap_or(f64::NAN),
            inner_iterations: self.inner_iterations,
            violation: self.violation.unwrap_or(f64::NAN),
        })
    }
}

fn constraint_to(c: ConstraintId) -> (String, usize, usize) {
    let (tag, a, b) = match c {
        ConstraintId::InputLower { stage, component } => ("input_lower", stage, component),
        ConstraintId::InputUpper { stage, component } => ("input_upper", stage, component),
        ConstraintId::StateLower { stage, component } => ("state_lower", stage, component),
        ConstraintId::StateUpper { stage, component } => ("state_upper", stage, component),
        ConstraintId::Collision { stage, neighbour } => ("collision", stage, neighbour),
        ConstraintId::Connectivity { stage, neighbour } => ("connectivity", stage, neighbour),
        ConstraintId::Terminal => ("terminal", 0, 0),
    };
    (tag.into(), a, b)
}

fn constraint_from((tag, a, b): &(String, usize, usize)) -> anyhow::Result<ConstraintId> {
    let (stage, x) = (*a, *b);
    Ok(match tag.as_str() {
        "input_lower" => ConstraintId::InputLower {
            stage,
            component: x,
        },
        "input_upper" => ConstraintId::InputUpper {
            stage,
            component: x,
        },
        "state_lower" => ConstraintId::StateLower {
            stage,
            component: x,
        },
        "state_upper" => ConstraintId::StateUpper {
            stage,
            component: x,
        },
        "collision" => ConstraintId::Collision {
            stage,
            neighbour: x,
        },
        "connectivity" => ConstraintId::Connectivity {
            stage,
            neighbour: x,
        },
        "terminal" => ConstraintId::Terminal,
        other => bail!("unknown constraint `{other}`"),
    })
}
