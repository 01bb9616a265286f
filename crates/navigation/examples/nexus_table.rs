//! Algorithm 2 on the Section 7.4 set-up: prints the transition table of
//! the Nexus class (seconds) next to the thesis's values.
//!
//! `cargo run -p navigation --release --example nexus_table`

use std::time::Instant;

use navigation::{nexus, transition_tables, Entry, RoiId, TransitionSettings};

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
}
