//! Three Zenoh peers on loopback, in threads of this test, running the
//! networked sequential procedure on synthetic trajectories whose values
//! say who published them at which period: each robot reads exactly the
//! periods Section 4.3.2 prescribes; a robot whose session closes mid-run
//! is read as an obstacle at its last position and nobody waits for it;
//! with injected loss and delay, each robot reads the newest trajectory not
//! lost, never waits for a lost one, and counts every fault.

use std::net::TcpListener;
use std::sync::{Arc, Barrier};
use std::thread;
use std::time::{Duration, Instant};

use control::decentralized::{Fate, FaultPlan, Rendezvous, Transport};
use runtime::{loopback_config, PeerSettings, ZenohPeer};

const DIM: usize = 2;
const ROWS: usize = 3;

fn free_endpoint() -> String {
    let port = TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .unwrap_or_else(|e| panic!("no free port: {e}"));
    format!("tcp/127.0.0.1:{port}")
}

/// The chain 1 - 2 - 3 of Section 4.4 (`N_1 = N_3 = {2}`, `N_2 = {1, 3}`).
fn neighbours(i: usize) -> Vec<usize> {
    match i {
        0 => vec![1],
        1 => vec![0, 2],
        _ => vec![1],
    }
}

fn join(i: usize, scenario: &str, endpoints: &[String], deadline: Duration) -> ZenohPeer {
    join_with(i, scenario, endpoints, deadline, None)
}

fn join_with(
    i: usize,
    scenario: &str,
    endpoints: &[String],
    deadline: Duration,
    faults: Option<FaultPlan>,
) -> ZenohPeer {
    let settings = PeerSettings {
        scenario: scenario.into(),
        labels: vec!["1".into(), "2".into(), "3".into()],
        me: i,
        reads: neighbours(i),
        readers: neighbours(i),
        step: 0.1,
        dim: DIM,
        deadline,
        start_deadline: Duration::from_secs(20),
        faults,
        record: None,
    };
    let config = loopback_config(zenoh::Config::default(), &endpoints[i..=i], &endpoints[..i])
        .unwrap_or_else(|e| panic!("{e}"));
    ZenohPeer::join(settings, config).unwrap_or_else(|e| panic!("{e}"))
}

/// Robot `i`'s trajectory of period `k`: row `s` is `(1000 i + k, s)`.
fn trajectory(i: usize, k: usize) -> Vec<f64> {
    (0..ROWS)
        .flat_map(|s| [(1000 * i + k) as f64, s as f64])
        .collect()
}

/// What robot `i` read of each neighbour per period: (period, first value).
type Reads = Vec<Vec<(usize, Option<(usize, f64)>)>>;

fn play(peer: &mut ZenohPeer, i: usize, periods: usize, stop_after: Option<usize>) -> Reads {
    let mut reads = Vec::new();
    for k in 0..periods {
        if stop_after.is_some_and(|s| k > s) {
            break;
        }
        peer.arrive(i, k);
        let row: Vec<(usize, Option<(usize, f64)>)> = neighbours(i)
            .into_iter()
            .map(|j| (j, peer.latest(j).map(|m| (m.period, m.positions[0]))))
            .collect();
        reads.push(row);
        peer.publish(i, k, &trajectory(i, k));
    }
    reads
}

#[test]
fn each_robot_reads_the_prescribed_periods() {
    let endpoints: Vec<String> = (0..3).map(|_| free_endpoint()).collect();
    let periods = 12;
    let started = Instant::now();
    let handles: Vec<_> = (0..3)
        .map(|i| {
            let endpoints = endpoints.clone();
            thread::spawn(move || {
                let mut peer = join(i, "prescribed", &endpoints, Duration::from_secs(10));
                let reads = play(&mut peer, i, periods, None);
                peer.finish(periods - 1);
                let faults = peer.faults();
                let traffic = peer.traffic();
                (reads, faults, traffic)
            })
        })
        .collect();
    let results: Vec<_> = handles
        .into_iter()
        .map(|h| {
            h.join()
                .unwrap_or_else(|_| panic!("a peer thread panicked"))
        })
        .collect();
    assert!(started.elapsed() < Duration::from_secs(60));
    for (i, (reads, faults, traffic)) in results.iter().enumerate() {
        assert!(
            faults.late_periods.is_empty() && faults.silenced.is_empty(),
            "{faults:?}"
        );
        assert_eq!(traffic.messages, 2 * periods as u64);
        for (k, row) in reads.iter().enumerate() {
            for &(j, got) in row {
                let expected = if j < i {
                    Some((k, (1000 * j + k) as f64))
                } else {
                    k.checked_sub(1).map(|p| (p, (1000 * j + p) as f64))
                };
                assert_eq!(
                    got,
                    expected,
                    "robot {} reading {} at period {k}",
                    i + 1,
                    j + 1
                );
            }
        }
    }
}

#[test]
fn a_robot_that_leaves_becomes_an_obstacle_and_is_not_waited_for() {
    let endpoints: Vec<String> = (0..3).map(|_| free_endpoint()).collect();
    let periods = 10;
    let leave_after = 4;
    let deadline = Duration::from_millis(3000);
    let all_joined = Arc::new(Barrier::new(3));
    let handles: Vec<_> = (0..3)
        .map(|i| {
            let (endpoints, all_joined) = (endpoints.clone(), all_joined.clone());
            thread::spawn(move || {
                let mut peer = join(i, "leaving", &endpoints, deadline);
                all_joined.wait();
                let stop = (i == 0).then_some(leave_after);
                let started = Instant::now();
                let reads = play(&mut peer, i, periods, stop);
                let faults = peer.faults();
                if i == 0 {
                    peer.close().unwrap_or_else(|e| panic!("{e}"));
                } else {
                    peer.finish(periods - 1);
                }
                (reads, faults, started.elapsed())
            })
        })
        .collect();
    let results: Vec<_> = handles
        .into_iter()
        .map(|h| {
            h.join()
                .unwrap_or_else(|_| panic!("a peer thread panicked"))
        })
        .collect();
    let (reads, faults, elapsed) = &results[1];
    assert_eq!(reads.len(), periods);
    // Robot 1 published periods 0..=4; robot 2 needs its period 5 at period 5.
    let (silenced_by, at) = faults.silenced[0].clone();
    assert_eq!((silenced_by.as_str(), at), ("1", leave_after + 1));
    for (k, row) in reads.iter().enumerate().skip(leave_after + 1) {
        // An obstacle at robot 1's last known position: its period-4
        // trajectory's row for the period it fell silent, held.
        let (j, got) = row[0];
        assert_eq!(j, 0);
        assert_eq!(got, Some((k, 4.0)), "period {k}");
    }
    // Leaving is seen through the liveliness token, or at worst after one
    // deadline: robot 2 does not wait a deadline every period.
    assert!(faults.late_periods.len() <= 1, "{faults:?}");
    assert!(*elapsed < deadline * 3, "{elapsed:?}");
    let (reads3, faults3, _) = &results[2];
    assert_eq!(reads3.len(), periods);
    assert!(faults3.silenced.is_empty(), "{faults3:?}");
}

#[test]
fn lost_trajectories_are_not_waited_for_and_delays_change_nothing() {
    let endpoints: Vec<String> = (0..3).map(|_| free_endpoint()).collect();
    let periods = 40;
    let plan = FaultPlan::new(0.3, (0.0, 0.03), 11).unwrap_or_else(|e| panic!("{e}"));
    let started = Instant::now();
    let handles: Vec<_> = (0..3)
        .map(|i| {
            let endpoints = endpoints.clone();
            thread::spawn(move || {
                let deadline = Duration::from_secs(5);
                let mut peer = join_with(i, "lossy", &endpoints, deadline, Some(plan));
                let reads = play(&mut peer, i, periods, None);
                peer.finish(periods - 1);
                (reads, peer.faults())
            })
        })
        .collect();
    let results: Vec<_> = handles
        .into_iter()
        .map(|h| h.join().unwrap_or_else(|_| panic!("peer thread panicked")))
        .enumerate()
        .collect();
    // Not one deadline of 5 s was waited out.
    assert!(started.elapsed() < Duration::from_secs(20));
    let kept = |j: usize, upto: i64| -> Option<usize> {
        (0..=upto)
            .rev()
            .map(|p| p as usize)
            .find(|&p| plan.fate(j, p) != Fate::Lost)
    };
    for (i, (reads, faults)) in results {
        assert!(
            faults.late_periods.is_empty() && faults.silenced.is_empty(),
            "{faults:?}"
        );
        let mut lost = 0;
        for j in neighbours(i) {
            lost += (0..periods)
                .filter(|&p| plan.fate(j, p) == Fate::Lost)
                .count() as u64;
        }
        // Every prediction of every neighbour arrives (the last ones before
        // `finish`), the lost ones are counted when they do.
        assert_eq!(faults.lost, lost, "robot {}", i + 1);
        assert!(faults.delayed > 0, "{faults:?}");
        for (k, row) in reads.iter().enumerate() {
            for &(j, got) in row {
                let expected = if j < i { k as i64 } else { k as i64 - 1 };
                let want = kept(j, expected).map(|p| (p, (1000 * j + p) as f64));
                assert_eq!(got, want, "robot {} reading {} at period {k}", i + 1, j + 1);
            }
        }
    }
}
