//! [`ZenohPeer`]: one robot's end of the sequential priority procedure
//! (Section 4.3.2) over Zenoh, a [`Transport`] and [`Rendezvous`] for
//! [`control::decentralized::run_agent`].
//!
//! * Joining: the peer declares a subscriber on the `prediction` key of
//!   each robot it reads or that reads it, then its liveliness token
//!   (`status`), then waits (bounded by the start deadline) until the
//!   tokens of all those robots are present. A robot's token is declared
//!   after its subscribers, so seeing it means its subscribers are known:
//!   nothing published after the start is missed.
//! * Each period `k`: [`Rendezvous::arrive`] waits until the trajectories
//!   the procedure reads (see [`crate::inbox`]) are there, at most the
//!   period deadline; neighbours still missing then fall silent and the
//!   period is late (the closed loop falls back, Chapter 4). After the
//!   solve, [`Transport::publish`] puts the prediction (`nav_msgs/Path`)
//!   and the nominal position (`geometry_msgs/PoseStamped`), reliably and
//!   with blocking congestion control (nothing is dropped by the sender).
//! * Injected faults ([`PeerSettings::faults`], a
//!   [`control::decentralized::FaultPlan`]): each prediction received meets
//!   the fate its sender and period draw, the same in every receiver and in
//!   an in-process run. A lost one is dropped when it arrives and the inbox
//!   told (the gap is seen then, not at the deadline: so the faulty run is
//!   deterministic); a delayed one is held back that long by a timer thread
//!   before it enters the inbox, so unequal delays reorder messages.
//! * Stamps ([`ZenohPeer::timing`], [`crate::timing`]): each period's
//!   entry, end of wait and publication, each prediction's arrival, in
//!   wall-clock time, with payload bytes.
//! * Leaving: [`ZenohPeer::finish`] waits (bounded) until every robot that
//!   reads this one has published its last period or left, so that the
//!   session is not closed under a trajectory still in flight.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use control::decentralized::{Arrival, Fate, FaultPlan, Message, Rendezvous, Transport};
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::qos::CongestionControl;
use zenoh::sample::{Sample, SampleKind};
use zenoh::{Session, Wait};

use crate::cdr;
use crate::error::RuntimeError;
use crate::inbox::{Inbox, View};
use crate::keys::{chunk, Keys};
use crate::timing::{unix_ns, Receipt, RoundStamp, Timing};

/// Who one robot is and whom it talks to.
#[derive(Clone, Debug)]
pub struct PeerSettings {
    /// The scenario's key chunk (`marmot/<scenario>/…`).
    pub scenario: String,
    /// Every robot's label, by index (priority order).
    pub labels: Vec<String>,
    /// This robot's index.
    pub me: usize,
    /// The robots it reads, `N_i` (Section 4.2.2).
    pub reads: Vec<usize>,
    /// The robots that read it (`i ∈ N_j`).
    pub readers: Vec<usize>,
    /// The sampling period `h` (stamps are `k h`).
    pub step: f64,
    /// Position components (1 to 3).
    pub dim: usize,
    /// How long a period waits for its neighbours' trajectories.
    pub deadline: Duration,
    /// How long the start waits for the neighbours to appear.
    pub start_deadline: Duration,
    /// Faults injected into the predictions received (none: the network as it is).
    pub faults: Option<FaultPlan>,
    /// Write every payload put, as it is, to `DIR/{prediction,state}/PERIOD.cdr`
    /// (period zero-padded to 6 digits).
    pub record: Option<PathBuf>,
}

impl PeerSettings {
    /// How long period `period` waits for its neighbours' trajectories:
    /// the period deadline, except for the first exchange (periods 0 and
    /// 1 read the trajectories of period 0), which comes from every
    /// robot's first, cold solve, the initial feasible solution Chapter 4
    /// assumes at `t_0`: that wait belongs to the start and is bounded by
    /// the start deadline, so that a slow first solve does not silence a
    /// neighbour for the rest of the run.
    pub fn wait_for(&self, period: usize) -> Duration {
        if period <= 1 {
            self.start_deadline.max(self.deadline)
        } else {
            self.deadline
        }
    }
}

/// What went wrong on the network, as the protocol handled it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Faults {
    /// Periods whose deadline passed before every trajectory arrived.
    pub late_periods: Vec<usize>,
    /// (neighbour label, period) at which a neighbour fell silent (late or gone).
    pub silenced: Vec<(String, usize)>,
    /// Payloads that did not decode (dropped).
    pub malformed: u64,
    /// Predictions received and dropped as injected losses.
    pub lost: u64,
    /// Predictions held back by an injected delay.
    pub delayed: u64,
    /// Predictions that entered the inbox after a newer one of the same sender.
    pub reordered: u64,
    /// (neighbour label, period) at which a silent neighbour was read again.
    pub rejoined: Vec<(String, usize)>,
}

/// Traffic sent by this peer.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Traffic {
    /// Messages put.
    pub messages: u64,
    /// Payload bytes put.
    pub bytes: u64,
}

/// What the Zenoh callbacks share with the control loop.
struct Shared {
    inbox: Inbox,
    /// Latest period received from each watched robot.
    progress: BTreeMap<usize, usize>,
    present: BTreeMap<usize, bool>,
    /// Fault counters (the `late` and `silenced` ones are kept elsewhere).
    counts: Faults,
    /// Delayed predictions by (due, sender, period), for the timer thread.
    held: BTreeMap<(Instant, usize, usize), Vec<f64>>,
    /// Set when the peer goes: the timer thread ends.
    closing: bool,
    /// The predictions received, stamped.
    receipts: Vec<Receipt>,
}

type Cell = Arc<(Mutex<Shared>, Condvar)>;

fn lock(cell: &Cell) -> MutexGuard<'_, Shared> {
    cell.0
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// One robot on Zenoh.
pub struct ZenohPeer {
    settings: PeerSettings,
    prediction: Publisher<'static>,
    state: Publisher<'static>,
    _token: LivelinessToken,
    _subscribers: Vec<Subscriber<()>>,
    cell: Cell,
    views: BTreeMap<usize, View>,
    period: usize,
    late: Vec<usize>,
    traffic: Traffic,
    /// The periods run, stamped.
    rounds: Vec<RoundStamp>,
    session: Session,
    /// The thread releasing delayed predictions (with injected faults).
    timer: Option<std::thread::JoinHandle<()>>,
    /// The first failure to record a payload.
    record_error: Option<RuntimeError>,
}

/// `config` as a loopback peer: peer mode, multicast scouting off,
/// listening on `listen`, connecting to `connect` (each `tcp/HOST:PORT`).
pub fn loopback_config(
    mut config: zenoh::Config,
    listen: &[String],
    connect: &[String],
) -> Result<zenoh::Config, RuntimeError> {
    let list = |v: &[String]| {
        let quoted: Vec<String> = v.iter().map(|e| format!("{e:?}")).collect();
        format!("[{}]", quoted.join(","))
    };
    config
        .insert_json5("mode", "\"peer\"")
        .map_err(RuntimeError::zenoh)?;
    config
        .insert_json5("scouting/multicast/enabled", "false")
        .map_err(RuntimeError::zenoh)?;
    if !listen.is_empty() {
        config
            .insert_json5("listen/endpoints", &list(listen))
            .map_err(RuntimeError::zenoh)?;
    }
    if !connect.is_empty() {
        config
            .insert_json5("connect/endpoints", &list(connect))
            .map_err(RuntimeError::zenoh)?;
    }
    Ok(config)
}

impl ZenohPeer {
    /// Opens the session with `config`, declares the keys and waits for the
    /// neighbours (see the module's documentation).
    ///
    /// Errors: [`RuntimeError::Dimension`], [`RuntimeError::Zenoh`],
    /// [`RuntimeError::Start`] naming the neighbours that did not appear.
    pub fn join(settings: PeerSettings, config: zenoh::Config) -> Result<ZenohPeer, RuntimeError> {
        cdr::check_dim(settings.dim)?;
        if let Some(dir) = &settings.record {
            for topic in ["prediction", "state"] {
                let d = dir.join(topic);
                std::fs::create_dir_all(&d).map_err(|e| RuntimeError::record(&d, e))?;
            }
        }
        let session = zenoh::open(config).wait().map_err(RuntimeError::zenoh)?;
        let mut watched: Vec<usize> = settings.reads.clone();
        watched.extend(&settings.readers);
        watched.sort_unstable();
        watched.dedup();
        let cell: Cell = Arc::new((
            Mutex::new(Shared {
                inbox: Inbox::new(settings.me, settings.dim, &settings.reads),
                progress: BTreeMap::new(),
                present: watched.iter().map(|&j| (j, false)).collect(),
                counts: Faults::default(),
                held: BTreeMap::new(),
                closing: false,
                receipts: Vec::new(),
            }),
            Condvar::new(),
        ));
        let mut subscribers = Vec::new();
        for &j in &watched {
            let key = Keys::new(&settings.scenario, &settings.labels[j]).prediction();
            let (cell, step, dim) = (cell.clone(), settings.step, settings.dim);
            let faults = settings.faults;
            let sub = session
                .declare_subscriber(key)
                .callback(move |sample: Sample| received(&cell, j, step, dim, faults, &sample))
                .wait()
                .map_err(RuntimeError::zenoh)?;
            subscribers.push(sub);
        }
        let labels: BTreeMap<String, usize> = watched
            .iter()
            .map(|&j| (chunk(&settings.labels[j]), j))
            .collect();
        let presence = {
            let cell = cell.clone();
            session
                .liveliness()
                .declare_subscriber(Keys::all_status(&settings.scenario))
                .history(true)
                .callback(move |sample: Sample| presence(&cell, &labels, &sample))
                .wait()
                .map_err(RuntimeError::zenoh)?
        };
        subscribers.push(presence);
        let me = Keys::new(&settings.scenario, &settings.labels[settings.me]);
        let publisher = |key: String| {
            session
                .declare_publisher(key)
                .congestion_control(CongestionControl::Block)
                .wait()
                .map_err(RuntimeError::zenoh)
        };
        let prediction = publisher(me.prediction())?;
        let state = publisher(me.state())?;
        let token = session
            .liveliness()
            .declare_token(me.status())
            .wait()
            .map_err(RuntimeError::zenoh)?;
        let timer = settings.faults.map(|_| {
            let cell = cell.clone();
            std::thread::spawn(move || release_held(&cell))
        });
        let peer = ZenohPeer {
            timer,
            record_error: None,
            settings,
            prediction,
            state,
            _token: token,
            _subscribers: subscribers,
            cell,
            views: BTreeMap::new(),
            period: 0,
            late: Vec::new(),
            traffic: Traffic::default(),
            rounds: Vec::new(),
            session,
        };
        peer.await_neighbours()?;
        Ok(peer)
    }

    fn await_neighbours(&self) -> Result<(), RuntimeError> {
        let until = Instant::now() + self.settings.start_deadline;
        let mut shared = lock(&self.cell);
        loop {
            let missing: Vec<String> = shared
                .present
                .iter()
                .filter(|(_, &p)| !p)
                .map(|(&j, _)| self.settings.labels[j].clone())
                .collect();
            if missing.is_empty() {
                return Ok(());
            }
            let now = Instant::now();
            if now >= until {
                return Err(RuntimeError::Start {
                    robot: self.settings.labels[self.settings.me].clone(),
                    missing,
                    seconds: self.settings.start_deadline.as_secs_f64(),
                });
            }
            shared = self
                .cell
                .1
                .wait_timeout(shared, until - now)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
    }

    /// Waits, at most the period deadline, until every robot that reads
    /// this one has published period `last` or left.
    pub fn finish(&self, last: usize) {
        let until = Instant::now() + self.settings.deadline;
        let mut shared = lock(&self.cell);
        loop {
            let done = self.settings.readers.iter().all(|j| {
                shared.progress.get(j).is_some_and(|&p| p >= last)
                    || !shared.present.get(j).copied().unwrap_or(false)
            });
            let now = Instant::now();
            if done || now >= until {
                return;
            }
            shared = self
                .cell
                .1
                .wait_timeout(shared, until - now)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
    }

    /// The newest period received from the robots this one reads, waiting
    /// at most the period deadline for a first one (a restarted robot
    /// learns where the team is from it); `None` if none came.
    pub fn newest_heard(&self) -> Option<usize> {
        let until = Instant::now() + self.settings.deadline;
        let mut shared = lock(&self.cell);
        loop {
            let newest = self
                .settings
                .reads
                .iter()
                .filter_map(|j| shared.progress.get(j).copied())
                .max();
            let now = Instant::now();
            if newest.is_some() || now >= until {
                return newest;
            }
            shared = self
                .cell
                .1
                .wait_timeout(shared, until - now)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
    }

    /// The faults met so far.
    pub fn faults(&self) -> Faults {
        let shared = lock(&self.cell);
        Faults {
            late_periods: self.late.clone(),
            silenced: shared
                .inbox
                .silenced
                .iter()
                .map(|&(j, k)| (self.settings.labels[j].clone(), k))
                .collect(),
            rejoined: shared
                .inbox
                .rejoined
                .iter()
                .map(|&(j, k)| (self.settings.labels[j].clone(), k))
                .collect(),
            ..shared.counts.clone()
        }
    }

    /// What this peer sent.
    pub fn traffic(&self) -> Traffic {
        self.traffic
    }

    /// The stamps of the periods run and of the predictions received.
    pub fn timing(&self) -> Timing {
        Timing {
            rounds: self.rounds.clone(),
            receipts: lock(&self.cell).receipts.clone(),
        }
    }

    /// Closes the session (also done on drop); reports the first payload
    /// that could not be recorded.
    pub fn close(mut self) -> Result<(), RuntimeError> {
        self.stop_timer();
        self.session.close().wait().map_err(RuntimeError::zenoh)?;
        self.record_error.take().map_or(Ok(()), Err)
    }

    /// Puts `payload` on `topic`'s publisher, counting and recording it.
    fn put(&mut self, topic: Topic, period: usize, payload: Vec<u8>) {
        self.traffic.messages += 1;
        self.traffic.bytes += payload.len() as u64;
        if let Some(round) = self.rounds.last_mut().filter(|r| r.period == period) {
            round.bytes += payload.len() as u64;
        }
        if let Some(dir) = &self.settings.record {
            let path = dir.join(topic.name()).join(format!("{period:06}.cdr"));
            if let Err(e) = std::fs::write(&path, &payload) {
                self.record_error
                    .get_or_insert(RuntimeError::record(&path, e));
            }
        }
        let publisher = match topic {
            Topic::Prediction => &self.prediction,
            Topic::State => &self.state,
        };
        // A put fails only on a closed session; the neighbours then meet
        // their deadlines and report it.
        let _ = publisher.put(payload).wait();
    }

    fn stop_timer(&mut self) {
        lock(&self.cell).closing = true;
        self.cell.1.notify_all();
        if let Some(timer) = self.timer.take() {
            let _ = timer.join();
        }
    }
}

impl Drop for ZenohPeer {
    fn drop(&mut self) {
        self.stop_timer();
    }
}

/// What this peer publishes.
#[derive(Clone, Copy)]
enum Topic {
    Prediction,
    State,
}

impl Topic {
    fn name(self) -> &'static str {
        match self {
            Topic::Prediction => "prediction",
            Topic::State => "state",
        }
    }
}

/// A prediction arrived from robot `j`: decoded, then, with injected
/// faults, dropped as lost or held back, else put into the inbox.
fn received(
    cell: &Cell,
    j: usize,
    step: f64,
    dim: usize,
    faults: Option<FaultPlan>,
    sample: &Sample,
) {
    let received_ns = unix_ns();
    let payload = sample.payload().to_bytes();
    let decoded = cdr::decode_path(&payload, dim);
    let mut shared = lock(cell);
    match decoded {
        Ok((t0, positions)) => {
            let period = (t0 / step).round() as usize;
            shared.receipts.push(Receipt {
                from: j,
                period,
                received_ns,
                bytes: payload.len() as u64,
            });
            let p = shared.progress.entry(j).or_insert(period);
            *p = (*p).max(period);
            match faults.map(|f| f.fate(j, period)) {
                Some(Fate::Lost) => {
                    shared.counts.lost += 1;
                    shared.inbox.lose(j, period);
                }
                Some(Fate::Delayed(d)) if d > 0.0 => {
                    shared.counts.delayed += 1;
                    let due = Instant::now() + Duration::from_secs_f64(d);
                    shared.held.insert((due, j, period), positions);
                }
                _ => deliver(&mut shared, j, period, positions),
            }
        }
        Err(_) => shared.counts.malformed += 1,
    }
    cell.1.notify_all();
}

/// Puts `j`'s trajectory of `period` into the inbox, counting it reordered
/// when a newer one of `j` is already there.
fn deliver(shared: &mut Shared, j: usize, period: usize, positions: Vec<f64>) {
    if shared.inbox.newest(j).is_some_and(|p| p > period) {
        shared.counts.reordered += 1;
    }
    shared.inbox.receive(j, period, positions);
}

/// The timer thread: delivers each held prediction when it is due, until
/// the peer closes.
fn release_held(cell: &Cell) {
    let mut shared = lock(cell);
    while !shared.closing {
        let now = Instant::now();
        let next = shared.held.first_key_value().map(|(&(due, _, _), _)| due);
        match next {
            Some(due) if due <= now => {
                if let Some(((_, j, period), positions)) = shared.held.pop_first() {
                    deliver(&mut shared, j, period, positions);
                    cell.1.notify_all();
                }
            }
            Some(due) => {
                shared = cell
                    .1
                    .wait_timeout(shared, due - now)
                    .unwrap_or_else(|p| p.into_inner())
                    .0;
            }
            None => {
                shared = cell.1.wait(shared).unwrap_or_else(|p| p.into_inner());
            }
        }
    }
}

/// A liveliness token appeared or vanished.
fn presence(cell: &Cell, labels: &BTreeMap<String, usize>, sample: &Sample) {
    let robot = sample.key_expr().as_str().split('/').nth(2).unwrap_or("");
    let Some(&j) = labels.get(robot) else { return };
    let present = sample.kind() == SampleKind::Put;
    let mut shared = lock(cell);
    shared.present.insert(j, present);
    shared.inbox.presence(j, present);
    cell.1.notify_all();
}

impl Transport for ZenohPeer {
    fn publish(&mut self, _agent: usize, period: usize, positions: &[f64]) {
        let (h, dim) = (self.settings.step, self.settings.dim);
        let t0 = period as f64 * h;
        let path = cdr::encode_path(t0, h, dim, positions);
        let published_ns = unix_ns();
        if let Some(round) = self.rounds.last_mut().filter(|r| r.period == period) {
            round.published_ns = published_ns;
        }
        self.put(Topic::Prediction, period, path);
        let first = &positions[..dim.min(positions.len())];
        self.put(Topic::State, period, cdr::encode_pose(t0, first));
    }

    fn latest(&self, agent: usize) -> Option<Message<'_>> {
        match self.views.get(&agent)? {
            View::Nothing => None,
            View::Trajectory(period, positions) => Some(Message {
                period: *period,
                positions,
            }),
            View::Obstacle(position) => Some(Message {
                period: self.period,
                positions: position,
            }),
        }
    }
}

impl Rendezvous for ZenohPeer {
    fn arrive(&mut self, _agent: usize, period: usize) -> Arrival {
        let entered_ns = unix_ns();
        let until = Instant::now() + self.settings.wait_for(period);
        let mut arrival = Arrival::Complete;
        let mut shared = lock(&self.cell);
        while !shared.inbox.ready(period) {
            let now = Instant::now();
            if now >= until {
                shared.inbox.expire(period);
                arrival = Arrival::Late;
                break;
            }
            shared = self
                .cell
                .1
                .wait_timeout(shared, until - now)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
        let views: BTreeMap<usize, View> = self
            .settings
            .reads
            .iter()
            .map(|&j| (j, shared.inbox.view(j, period)))
            .collect();
        drop(shared);
        self.rounds.push(RoundStamp {
            period,
            entered_ns,
            ready_ns: unix_ns(),
            ..RoundStamp::default()
        });
        self.views = views;
        self.period = period;
        if arrival == Arrival::Late {
            self.late.push(period);
        }
        arrival
    }
}
