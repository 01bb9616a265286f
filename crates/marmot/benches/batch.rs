//! Throughput of `marmot check --batch` against its peer, one `marmot check`
//! process per (formula, word) pair, on the same inputs, side by side.
//!
//! Run: `cargo bench -p marmot --bench batch`.
#![allow(
    missing_docs,
    reason = "criterion_group! generates an undocumented public fn"
)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use criterion::{criterion_group, criterion_main, Criterion, Throughput};

const FORMULAS: [&str; 4] = [
    "G (red -> G[0,2] !red)",
    "G F[0,10] green",
    "F[2,5] green && !(red U[0,3] green)",
    "G (green -> F(0,4] (red || green))",
];

/// A lasso word of `n` prefix letters over {green, red}, deterministic in `seed`.
fn word(n: usize, seed: usize) -> String {
    let letter = |i: usize, t: usize| {
        let props = match (i * 7 + seed) % 4 {
            0 => r#"["green"]"#,
            1 => r#"["red"]"#,
            2 => r#"["green","red"]"#,
            _ => "[]",
        };
        format!(r#"{{"props":{props},"time":"{t}/2"}}"#)
    };
    let prefix: Vec<String> = (0..n).map(|i| letter(i, i + 1)).collect();
    let cycle: Vec<String> = (0..3).map(|i| letter(n + i, n + 1 + i)).collect();
    format!(
        r#"{{"prefix":[{}],"cycle":[{}],"period":2}}"#,
        prefix.join(","),
        cycle.join(",")
    )
}

fn lines(count: usize) -> Vec<(String, String)> {
    (0..count)
        .map(|i| (FORMULAS[i % FORMULAS.len()].to_string(), word(20, i)))
        .collect()
}

fn write_batch(dir: &Path, pairs: &[(String, String)]) -> PathBuf {
    let path = dir.join("batch.jsonl");
    let mut file = std::fs::File::create(&path).expect("batch file");
    for (f, w) in pairs {
        writeln!(file, r#"{{"formula":{},"word":{w}}}"#, serde_json::json!(f)).expect("write");
    }
    path
}

fn run(args: &[&str]) {
    let status = Command::new(env!("CARGO_BIN_EXE_marmot"))
        .args(args)
        .stdout(Stdio::null())
        .status()
        .expect("marmot runs");
    assert!(status.code().is_some_and(|c| c != 2), "marmot failed");
}

fn batch(c: &mut Criterion) {
    let dir = std::env::temp_dir().join("marmot-bench-batch");
    std::fs::create_dir_all(&dir).expect("dir");
    let mut group = c.benchmark_group("check");
    group.sample_size(10);

    let pairs = lines(10_000);
    let batch_file = write_batch(&dir, &pairs);
    let batch_arg = batch_file.to_str().expect("utf-8 path");
    group.throughput(Throughput::Elements(pairs.len() as u64));
    group.bench_function("batch/10000 lines", |b| {
        b.iter(|| run(&["check", "--batch", batch_arg]))
    });

    let few = &pairs[..50];
    let words: Vec<PathBuf> = few
        .iter()
        .enumerate()
        .map(|(i, (_, w))| {
            let p = dir.join(format!("w{i}.json"));
            std::fs::write(&p, w).expect("word file");
            p
        })
        .collect();
    group.throughput(Throughput::Elements(few.len() as u64));
    group.bench_function("process per check/50 checks", |b| {
        b.iter(|| {
            for ((f, _), w) in few.iter().zip(&words) {
                run(&[
                    "check",
                    "--formula",
                    f,
                    "--word",
                    w.to_str().expect("utf-8"),
                ]);
            }
        })
    });
    group.finish();
}

criterion_group!(benches, batch);
criterion_main!(benches);
