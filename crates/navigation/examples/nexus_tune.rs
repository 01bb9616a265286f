//! Exploration helper: Algorithm 2 on candidate Section 7.4 layouts given
//! as arguments `x1 y1 p1 x2 y2 p2 x3 y3 p3 x4 y4 p4 x5 y5 p5` (one layout
//! per line on stdin), printing `t(R1,R3) t(R3,R1) t(R2,R4) t(R4,R2)
//! t(R2,R3) t(R3,R2)` in seconds.

use std::io::BufRead;

use navigation::{nexus, transition_time, Entry, Roi, RoiId, TransitionSettings, Workspace};

fn main() {
    let class = nexus::class();
    let s = TransitionSettings::default();
    for line in std::io::stdin().lock().lines() {
        let line = line.expect("stdin");
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|w| w.parse().expect("number"))
            .collect();
        if v.len() != 15 {
            continue;
        }
        let rois: Vec<Roi> = (0..5)
            .map(|z| Roi {
                name: format!("R{}", z + 1),
                centre: vec![v[3 * z], v[3 * z + 1]],
                radius: v[3 * z + 2],
                unsafe_region: z == 4,
            })
            .collect();
        let ws = match Workspace::new(vec![-2.5, -2.5], vec![2.5, 2.5], rois) {
            Ok(ws) => ws,
            Err(e) => {
                println!("{line} | invalid: {e}");
                continue;
            }
        };
        let t = |a: usize, b: usize| match transition_time(&class, &ws, RoiId(a), RoiId(b), &s)
            .expect("runs")
        {
            Entry::Reached { periods } => format!("{:.1}", periods as f64 * nexus::H),
            Entry::Unreachable(f) => format!("{f:?}").chars().take(8).collect(),
        };
        println!(
            "{line} | {} {} | {} {} | {} {}",
            t(0, 2),
            t(2, 0),
            t(1, 3),
            t(3, 1),
            t(1, 2),
            t(2, 1)
        );
    }
}
