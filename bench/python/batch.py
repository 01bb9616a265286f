"""Overhead of the Python layer on a batch of monitor checks (docs/benchmarks.md).

The same words, checked by ``marmot.check_batch`` (Python lists and dicts,
converted to JSON for the Rust monitor) and by its peers: ``marmot check
--batch`` (the same monitor, built once, on JSON lines; one process, its
start included), and with ``--example`` the library call itself
(crates/marmot-py/examples/monitor_batch.rs: ``Checker::check_all`` on the
words already in memory as JSON values, the call ``check_batch`` makes after
converting them), side by side, the median of ``--repeat`` runs.

Usage: python bench/python/batch.py --marmot target/release/marmot
       [--example target/release/examples/monitor_batch] [--words 20000]
"""

import argparse
import json
import random
import statistics
import subprocess
import tempfile
import time

import marmot

FORMULAS = ["G (red -> G[0,2] !red)", "G F[0,5] (green && red)"]


def words(n: int, seed: int = 7) -> list[dict]:
    """``n`` lasso words of 4-12 letters each, with red and green at random."""
    rng = random.Random(seed)

    def letters(k: int, start: int) -> list[dict]:
        """``k`` letters at distinct times in [start, start + 10), the first at ``start``."""
        times = [0] + sorted(rng.sample(range(1, 1000), k - 1))
        props = lambda: [p for p in ("red", "green") if rng.random() < 0.4]
        return [{"props": props(), "time": start + t / 100} for t in times]

    out = []
    for _ in range(n):
        prefix = letters(rng.randint(1, 4), 0)
        cycle = letters(rng.randint(3, 8), 10)
        out.append({"prefix": prefix, "cycle": cycle, "period": 10})
    return out


def timed(f) -> tuple[float, object]:
    start = time.perf_counter()
    result = f()
    return time.perf_counter() - start, result


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--marmot", required=True, help="the marmot binary (a release build)")
    parser.add_argument("--example", help="the monitor_batch example (a release build)")
    parser.add_argument("--words", type=int, default=20_000)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    ws = words(args.words)
    for formula in FORMULAS:
        with tempfile.NamedTemporaryFile("w", suffix=".jsonl") as lines:
            for w in ws:
                lines.write(json.dumps({"formula": formula, "word": w}) + "\n")
            lines.flush()
            py_times, cli_times = [], []
            for _ in range(args.repeat):
                t, py = timed(lambda: marmot.check_batch(formula, ws))
                py_times.append(t)
                t, shown = timed(lambda: subprocess.run(
                    [args.marmot, "check", "--batch", lines.name],
                    capture_output=True, text=True))
                cli_times.append(t)
            cli = [json.loads(line)["verdict"] for line in shown.stdout.splitlines()]
            assert cli == py, "the two disagree"
            rust = None
            if args.example:
                out = subprocess.run([args.example, lines.name, "--repeat", str(args.repeat)],
                                     capture_output=True, text=True, check=True)
                rust = json.loads(out.stdout)
                assert rust["verdicts"] == py, "the library call disagrees"
        py_t, cli_t = statistics.median(py_times), statistics.median(cli_times)
        print(f"{formula}: {args.words} words, python {py_t * 1e3:.1f} ms "
              f"({args.words / py_t:,.0f} words/s), marmot check --batch {cli_t * 1e3:.1f} ms "
              f"({args.words / cli_t:,.0f} words/s), ratio python/cli {py_t / cli_t:.2f}; "
              f"verdicts {statistics.mode(py)} x{py.count(statistics.mode(py))}")
        if rust:
            r_t = rust["median_s"]
            print(f"  library call (Checker::check_all) {r_t * 1e3:.1f} ms "
                  f"({args.words / r_t:,.0f} words/s), ratio python/library {py_t / r_t:.2f}")


if __name__ == "__main__":
    main()
