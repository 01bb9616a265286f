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
//! * Leaving: [`ZenohPeer::finish`] waits (bounded) until every robot that
//!   reads this one has published its last period or left, so that the
//!   session is not closed under a trajectory still in flight.

use std::collections::BTreeMap;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use control::decentralized::{Arrival, Message, Rendezvous, Transport};
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::qos::CongestionControl;
use zenoh::sample::{Sample, SampleKind};
use zenoh::{Session, Wait};

use crate::cdr;
use crate::error::RuntimeError;
use crate::inbox::{Inbox, View};
use crate::keys::{chunk, Keys};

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
    malformed: u64,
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
    session: Session,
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
                malformed: 0,
            }),
            Condvar::new(),
        ));
        let mut subscribers = Vec::new();
        for &j in &watched {
            let key = Keys::new(&settings.scenario, &settings.labels[j]).prediction();
            let (cell, step, dim) = (cell.clone(), settings.step, settings.dim);
            let sub = session
                .declare_subscriber(key)
                .callback(move |sample: Sample| received(&cell, j, step, dim, &sample))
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
        let peer = ZenohPeer {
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
            malformed: shared.malformed,
        }
    }

    /// What this peer sent.
    pub fn traffic(&self) -> Traffic {
        self.traffic
    }

    /// Closes the session (also done on drop).
    pub fn close(self) -> Result<(), RuntimeError> {
        let ZenohPeer { session, .. } = self;
        session.close().wait().map_err(RuntimeError::zenoh)
    }
}

/// Puts `payload`, counting it. A put fails only on a closed session; the
/// neighbours then meet their deadlines and report it.
fn put(traffic: &mut Traffic, publisher: &Publisher<'_>, payload: Vec<u8>) {
    traffic.messages += 1;
    traffic.bytes += payload.len() as u64;
    let _ = publisher.put(payload).wait();
}

/// A prediction arrived from robot `j`.
fn received(cell: &Cell, j: usize, step: f64, dim: usize, sample: &Sample) {
    let decoded = cdr::decode_path(&sample.payload().to_bytes(), dim);
    let mut shared = lock(cell);
    match decoded {
        Ok((t0, positions)) => {
            let period = (t0 / step).round() as usize;
            shared.inbox.receive(j, period, positions);
            let p = shared.progress.entry(j).or_insert(period);
            *p = (*p).max(period);
        }
        Err(_) => shared.malformed += 1,
    }
    cell.1.notify_all();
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
        put(&mut self.traffic, &self.prediction, path);
        let first = &positions[..dim.min(positions.len())];
        put(&mut self.traffic, &self.state, cdr::encode_pose(t0, first));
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
        let until = Instant::now() + self.settings.deadline;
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
        self.views = views;
        self.period = period;
        if arrival == Arrival::Late {
            self.late.push(period);
        }
        arrival
    }
}
