//! `marmot agent --checkpoint FILE`: the agent's journal, one JSON line per
//! period (its output samples, its solve record, its overdue reads, and the
//! [`Checkpoint`] to resume from), appended and flushed at the end of every
//! period, so that a robot whose process is killed resumes where it was
//! when started again with the same arguments. A last line cut short by the
//! kill is dropped.
//!
//! While the process is down the plant is not simulated (each agent
//! simulates its own plant): it stays frozen at its last state, as a robot
//! whose drives a watchdog stops; its neighbours read it meanwhile as an
//! obstacle where it was last known, which is where it is. The periods it
//! was down are journaled and reported as such (frozen samples, zero inputs,
//! late fallbacks).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use control::decentralized::{period_times, AgentTrace, Checkpoint, SolveRecord};
use serde::{Deserialize, Serialize};

use super::agent::{stale_from, stale_to, Solve, StaleFile};

/// One period of the journal.
#[derive(Serialize, Deserialize)]
pub struct Entry {
    next_period: usize,
    state: Vec<f64>,
    nominal: Vec<f64>,
    plan: Vec<f64>,
    down: bool,
    times: Vec<f64>,
    states: Vec<Vec<f64>>,
    nominal_states: Vec<Vec<f64>>,
    inputs: Vec<Vec<f64>>,
    nominal_inputs: Vec<Vec<f64>>,
    disturbances: Vec<Vec<f64>>,
    solve: Solve,
    stale: Vec<StaleFile>,
    /// The trajectory published in the period (empty: spent down).
    predicted: Vec<f64>,
}

impl Entry {
    /// The period just run: its rows are the last `times.len()` of `trace`.
    pub fn of_period(checkpoint: &Checkpoint, trace: &AgentTrace, times: &[f64]) -> Entry {
        let rows = |v: &[Vec<f64>]| v[v.len().saturating_sub(times.len())..].to_vec();
        let period = checkpoint.period.saturating_sub(1);
        Entry {
            next_period: checkpoint.period,
            state: checkpoint.state.clone(),
            nominal: checkpoint.nominal.clone(),
            plan: checkpoint.plan.clone(),
            down: false,
            times: times.to_vec(),
            states: rows(&trace.states),
            nominal_states: rows(&trace.nominal),
            inputs: rows(&trace.inputs),
            nominal_inputs: rows(&trace.nominal_inputs),
            disturbances: rows(&trace.disturbances),
            solve: trace.solves.last().map_or_else(
                || Solve::from_record(&SolveRecord::late_fallback(period)),
                Solve::from_record,
            ),
            stale: trace
                .stale
                .iter()
                .filter(|s| s.period == period)
                .map(stale_to)
                .collect(),
            predicted: trace.predicted.last().cloned().unwrap_or_default(),
        }
    }

    /// Period `k` spent down: the plant frozen at `at`, no input.
    pub fn down(k: usize, at: &Checkpoint, h: f64, outputs: usize, inputs: usize) -> Entry {
        let times = period_times(k, h, outputs);
        let held = |x: &[f64]| vec![x.to_vec(); times.len()];
        let zeros = |n: usize| vec![vec![0.0; n]; times.len()];
        Entry {
            next_period: k + 1,
            state: at.state.clone(),
            nominal: at.nominal.clone(),
            plan: at.plan.clone(),
            down: true,
            states: held(&at.state),
            nominal_states: held(&at.nominal),
            inputs: zeros(inputs),
            nominal_inputs: zeros(inputs),
            disturbances: zeros(at.state.len()),
            times,
            solve: Solve::from_record(&SolveRecord::late_fallback(k)),
            stale: Vec::new(),
            predicted: Vec::new(),
        }
    }

    /// Where to resume after this entry.
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            period: self.next_period,
            state: self.state.clone(),
            nominal: self.nominal.clone(),
            plan: self.plan.clone(),
        }
    }
}

/// A journal read back: its entries, and the length in bytes of the lines
/// they come from (a last line cut short by a kill is not counted).
#[derive(Default)]
pub struct Journal {
    /// The entries, one per period.
    pub entries: Vec<Entry>,
    /// Bytes of the whole lines read.
    pub length: u64,
}

/// Reads the journal at `path` (none: empty).
pub fn read(path: &Path) -> anyhow::Result<Journal> {
    let mut journal = Journal {
        entries: Vec::new(),
        length: 0,
    };
    if !path.exists() {
        return Ok(journal);
    }
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("--checkpoint {}: cannot read it", path.display()))?;
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    for (n, line) in lines.iter().enumerate() {
        // The kill may cut the last line short (a line is written with its
        // newline last).
        if !line.ends_with('\n') {
            break;
        }
        let entry = serde_json::from_str::<Entry>(line)
            .with_context(|| format!("--checkpoint {} line {}", path.display(), n + 1))?;
        journal.entries.push(entry);
        journal.length += line.len() as u64;
    }
    for (n, e) in journal.entries.iter().enumerate() {
        if e.next_period != n + 1 {
            bail!(
                "--checkpoint {} line {}: period {} where {} was expected",
                path.display(),
                n + 1,
                e.next_period.saturating_sub(1),
                n
            );
        }
    }
    Ok(journal)
}

/// The journal's periods as a trace: its output times and signals, the
/// periods spent down.
pub fn replay(entries: &[Entry]) -> anyhow::Result<(Vec<f64>, AgentTrace, Vec<usize>)> {
    let (mut times, mut trace, mut down) = (Vec::new(), AgentTrace::default(), Vec::new());
    for e in entries {
        times.extend_from_slice(&e.times);
        trace.states.extend(e.states.iter().cloned());
        trace.nominal.extend(e.nominal_states.iter().cloned());
        trace.inputs.extend(e.inputs.iter().cloned());
        trace
            .nominal_inputs
            .extend(e.nominal_inputs.iter().cloned());
        trace.disturbances.extend(e.disturbances.iter().cloned());
        trace.solves.push(e.solve.to_record()?);
        trace.stale.extend(e.stale.iter().map(stale_from));
        trace.predicted.push(e.predicted.clone());
        if e.down {
            down.push(e.next_period - 1);
        }
    }
    Ok((times, trace, down))
}

/// Appends entries to a journal file, flushed one by one.
pub struct Writer {
    path: PathBuf,
    file: std::fs::File,
}

impl Writer {
    /// Opens `path` for appending after its first `keep` bytes (created if
    /// missing): a line cut short by a kill is overwritten.
    pub fn open(path: &Path, keep: u64) -> anyhow::Result<Writer> {
        let file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .and_then(|f| f.set_len(keep).map(|()| f))
            .with_context(|| format!("--checkpoint {}: cannot open it", path.display()))?;
        Ok(Writer {
            path: path.to_path_buf(),
            file,
        })
    }

    /// Appends `entry` as one line.
    pub fn append(&mut self, entry: &Entry) -> anyhow::Result<()> {
        let mut line = serde_json::to_string(entry)?;
        line.push('\n');
        self.file
            .write_all(line.as_bytes())
            .and_then(|()| self.file.flush())
            .with_context(|| format!("--checkpoint {}: cannot write it", self.path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(k: usize) -> Entry {
        let at = Checkpoint {
            period: k,
            state: vec![1.0, 2.0],
            nominal: vec![1.5, 2.5],
            plan: vec![0.25; 4],
        };
        Entry::down(k, &at, 0.1, 2, 2)
    }

    #[test]
    fn a_line_cut_short_is_dropped_and_overwritten() {
        let dir = std::env::temp_dir().join(format!("marmot-journal-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let path = dir.join("robot.journal");
        let _ = std::fs::remove_file(&path);
        let mut w = Writer::open(&path, 0).expect("open");
        w.append(&entry(0)).expect("append");
        w.append(&entry(1)).expect("append");
        drop(w);
        let whole = std::fs::metadata(&path).expect("file").len();
        let mut text = std::fs::read_to_string(&path).expect("read");
        text.push_str("{\"next_period\":3,\"sta");
        std::fs::write(&path, &text).expect("cut");
        let j = read(&path).expect("journal");
        assert_eq!(j.entries.len(), 2);
        assert_eq!(j.length, whole);
        assert_eq!(j.entries[1].checkpoint().period, 2);
        let mut w = Writer::open(&path, j.length).expect("open");
        w.append(&entry(2)).expect("append");
        let j = read(&path).expect("journal");
        assert_eq!(j.entries.len(), 3, "the cut line is gone");
        let (times, trace, down) = replay(&j.entries).expect("replay");
        assert_eq!(down, [0, 1, 2]);
        assert_eq!(times.len(), trace.states.len());
        assert!(trace.states.iter().all(|x| x == &[1.0, 2.0]));
        // A period out of order is refused, located.
        std::fs::write(
            &path,
            text.replace("\"next_period\":2", "\"next_period\":5"),
        )
        .expect("edit");
        let e = read(&path).err().expect("refused").to_string();
        assert!(e.contains("line 2") && e.contains("period 4"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
