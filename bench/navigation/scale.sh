#!/usr/bin/env bash
# The scale study of Chapter 7 (docs/benchmarks.md, "Navigation (Chapter 7)").
#
#   bench/navigation/scale.sh [OUT]        (default OUT = target/nav-scale)
#
# 1. `marmot run` (release) on scenarios/navigation-random-{10,20,50}.toml:
#    wall time, Algorithm 2 table time, planning time per robot (median/max)
#    against N, online DFHOCP solve median/p99/max against h, end-to-end.
#    Sub-teams 10..50 of the 50-robot run: the per-robot planning times of its
#    first N robots (the generator draws robot k the same way whatever the
#    team size, and each robot's product involves only its own WTS and task).
# 2. Chapter 5 comparison: the first k robots of the 10-robot run, their WTSs
#    (the transition table) and tasks with atoms renamed per robot (`_r<k>`,
#    Def. 5.1 wants disjoint propositions), written as `kind = "timed-plan"`
#    scenarios and solved by the global product (`planning::solve`), for
#    k = 1, 2, 3, ... until the state or memory budget or TIMEOUT is exceeded;
#    beside it the per-robot planning time and product size of the same robots.
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-target/nav-scale}
MAX_STATES=${MAX_STATES:-20000000}
MAX_MIB=${MAX_MIB:-4096}
TIMEOUT=${TIMEOUT:-300}
# SIZES="10" runs only some of the scenarios (the Chapter 5 part needs 10).
mkdir -p "$OUT"
cargo build --release -q -p marmot
MARMOT=target/release/marmot
echo "commit $(git rev-parse --short HEAD)$(git diff --quiet || echo +dirty); $(uptime)"
for n in ${SIZES:-10 20 50}; do
  start=$(date +%s.%N)
  rm -rf "$OUT/random-$n"
  "$MARMOT" run "scenarios/navigation-random-$n.toml" --out "$OUT/random-$n" > "$OUT/random-$n.txt" || echo "random-$n: exit $? (see $OUT/random-$n.txt)"
  end=$(date +%s.%N)
  [ -f "$OUT/random-$n/summary.json" ] || { tail -1 "$OUT/random-$n.txt"; continue; }
  python3 - "$OUT/random-$n/summary.json" "$(echo "$end - $start" | bc)" <<'PY'
import json, statistics, sys
d = json.load(open(sys.argv[1]))
t, s, plans = d["timing"], d["solver"], d["plans"]
ms = [p["time_ms"] for p in plans]
pairs = sum(len(tb["pairs"]) for tb in d["transition_tables"])
ok = d["verification"].get("passed", d["status"])
print(f"{d['name']}: wall {float(sys.argv[2]):.1f} s; tables {t['tables_s']:.1f} s ({pairs} ordered pairs); "
      f"planning {t['planning_s']:.2f} s; executions {sum(t['executions_s']):.1f} s; total {t['total_s']:.1f} s; status {d['status']}")
print(f"  planning per robot (N = {len(ms)}): median {statistics.median(ms):.1f} ms, max {max(ms):.1f} ms")
print(f"  online DFHOCP: {s['solves']} solves, median {s['median_ms']:.2f} ms, p99 {s['p99_ms']:.2f} ms, "
      f"max {s['max_ms']:.2f} ms, h = {s['h_ms']:.0f} ms (max/h = {s['max_ms']/s['h_ms']:.3f}), {s['fallbacks']} fallbacks")
if len(ms) == 50:
    for k in (10, 20, 30, 40, 50):
        sub = ms[:k]
        print(f"  sub-team N = {k}: per robot median {statistics.median(sub):.1f} ms, max {max(sub):.1f} ms, sum {sum(sub):.0f} ms")
PY
done

# Chapter 5: the global product on the same robots.
python3 - "$OUT" "$MARMOT" "$MAX_STATES" "$MAX_MIB" "$TIMEOUT" <<'PY'
import json, re, subprocess, sys, time
out, marmot, max_states, max_mib, timeout = sys.argv[1:]
d = json.load(open(f"{out}/random-10/summary.json"))
table = d["transition_tables"][0]["pairs"]
plans = d["plans"]
def agent(k, p):
    suffix = f"_r{k + 1}"
    rename = lambda f: re.sub(r"\b(visit\d+|obs)\b", lambda m: m.group(1) + suffix, f)
    rois = [r["name"] for r in d["workspace"]["rois"]]
    labels = {z: [a + suffix for a in ls] for z, ls in p["labels"].items()}
    for r in d["workspace"]["rois"]:
        if r["unsafe"]:
            labels.setdefault(r["name"], []).append("obs" + suffix)
    states = ", ".join(
        "{ name = \"%s\"%s }" % (z, ", labels = %s" % json.dumps(labels[z]) if z in labels else "")
        for z in rois)
    trans = ",\n    ".join(
        f'{{ from = "{e["from"]}", to = "{e["to"]}", weight = "{e["time"]}" }}'
        for e in table if "time" in e)
    return (f'[[agents]]\nname = "{p["robot"]}"\nformula = "{rename(p["formula"])}"\n'
            f'initial = ["{p["start"]}"]\nstates = [{states}]\ntransitions = [\n    {trans},\n]\n')
print(f"Chapter 5 global product vs per-robot planning (first k robots of {d['name']}; "
      f"budget {max_states} states, {max_mib} MiB, {timeout} s)")
print("| k | global product: status | time | product states | per robot: sum of times | sum of product states | time ratio |")
print("|---:|---|---:|---:|---:|---:|---:|")
for k in range(1, len(plans) + 1):
    toml = f'kind = "timed-plan"\nname = "Chapter 5 on {k} robot(s) of {d["name"]}"\nsemantics = "{d["semantics"]}"\n\n'
    toml += "\n".join(agent(i, plans[i]) for i in range(k))
    path = f"{out}/ch5-{k}.toml"
    open(path, "w").write(toml)
    start = time.monotonic()
    try:
        r = subprocess.run([marmot, "run", path, "--format", "json", "--max-states", max_states,
                            "--max-memory", max_mib], capture_output=True, text=True, timeout=float(timeout))
        wall = time.monotonic() - start
        try:
            g = json.loads(r.stdout)
            st = g.get("stats", {})
            status = g.get("status")
            states = st.get("global_product", {}).get("states", "-")
        except json.JSONDecodeError:
            status, states = (r.stderr.strip().splitlines() or ["exit %d" % r.returncode])[-1][:80], "-"
    except subprocess.TimeoutExpired:
        wall, status, states = float(timeout), f"timeout {timeout} s", "-"
    per = sum(p["time_ms"] for p in plans[:k])
    per_states = sum(p["product"]["states"] for p in plans[:k])
    print(f"| {k} | {status} | {wall:.2f} s | {states} | {per:.1f} ms | {per_states} | {wall * 1e3 / per:.0f}x |")
    if not status or status not in ("satisfiable", "unsatisfiable"):
        break
PY
