//! Algorithm 2 on the Section 7.4 set-up: prints the transition table of
//! the Nexus class (seconds) next to the thesis's values.
//!
//! `cargo run -p navigation --release --example nexus_table`

use std::time::Instant;

use navigation::{nexus, simulate_transition, transition_tables, Entry, RoiId, TransitionSettings};

fn main() {
    let team = nexus::team(vec![mitl::Formula::True; 3]);
    let start = Instant::now();
    let tables = transition_tables(&team, &TransitionSettings::default()).expect("tables");
    let elapsed = start.elapsed();
    let table = &tables[0];
    let z = team.workspace().rois().len();
    for s in 0..z {
        let row: Vec<String> = (0..z)
            .map(|d| match table.entry(RoiId(s), RoiId(d)) {
                None => "-".into(),
                Some(Entry::Reached { periods }) => format!("{:.1}", *periods as f64 * nexus::H),
                Some(Entry::Unreachable(f)) => format!("{f:?}").chars().take(12).collect(),
            })
            .collect();
        println!("R{}: {}", s + 1, row.join("\t"));
    }
    println!(
        "thesis: t(R1,R3) = t(R3,R1) = 18, t(R2,R4) = t(R4,R2) = 20, t(R2,R3) = t(R3,R2) = 16"
    );
    println!("computed in {elapsed:.2?}");
    // How close each thesis transition's simulated ball comes to the other RoI.
    let class = &team.classes()[0];
    let ws = team.workspace();
    for (a, b) in [(0, 2), (2, 0), (1, 3), (3, 1), (1, 2), (2, 1)] {
        let run = simulate_transition(
            class,
            ws,
            RoiId(a),
            RoiId(b),
            &TransitionSettings::default(),
        )
        .expect("runs");
        let gaps: Vec<String> = ws
            .roi_ids()
            .filter(|z| z.0 != a && z.0 != b)
            .map(|z| {
                let gap = run
                    .states
                    .iter()
                    .map(|x| ws.clearance(z, &x[..2], class.radius))
                    .fold(f64::INFINITY, f64::min);
                format!("{z} {gap:.3}")
            })
            .collect();
        println!(
            "R{} → R{}: closest clearance {}",
            a + 1,
            b + 1,
            gaps.join(", ")
        );
    }
}
