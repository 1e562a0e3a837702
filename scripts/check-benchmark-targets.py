#!/usr/bin/env python3
"""Runs pkm_benchmarks on the benchmarks of a targets table and checks each
median against its target with a margin for noisy shared machines.

    check-benchmark-targets.py PKM_BENCHMARKS TARGETS.csv [--margin 1.5] [--repetitions 3]

Prints one line per target (measured median, target, limit, verdict) and exits
1 if an asserted target's median exceeds target × margin, 2 on a usage or run
error. Rows with status "open …" are measured and reported, never asserted.
This is the `benchmark_targets` test of `ctest -L timing`.
"""
import argparse
import csv
import json
import subprocess
import sys


def load_targets(path):
    with open(path, newline="") as f:
        rows = [line for line in f if line.strip() and not line.lstrip().startswith("#")]
    targets = []
    for row in csv.DictReader(rows):
        targets.append({
            "benchmark": row["benchmark"].strip(),
            "statistic": row["statistic"].strip(),
            "target_ns": float(row["target_ns"]),
            "status": row["status"].strip(),
        })
    return targets


def base_name(run_name):
    return run_name.split("/", 1)[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("benchmarks", help="path to pkm_benchmarks")
    parser.add_argument("targets", help="targets table (CSV)")
    parser.add_argument("--margin", type=float, default=1.5, help="allowed factor over a target (default 1.5)")
    parser.add_argument("--repetitions", type=int, default=3, help="benchmark repetitions (default 3)")
    parser.add_argument("--min-time", default="0.2", help="--benchmark_min_time per repetition (default 0.2 s)")
    args = parser.parse_args()

    try:
        targets = load_targets(args.targets)
    except (OSError, KeyError, ValueError) as e:
        print(f"check-benchmark-targets: {args.targets}: {e}", file=sys.stderr)
        return 2
    names = sorted({t["benchmark"] for t in targets})
    cmd = [args.benchmarks, "--benchmark_filter=^(" + "|".join(names) + ")(/|$)",
           f"--benchmark_repetitions={args.repetitions}", "--benchmark_report_aggregates_only=true",
           f"--benchmark_min_time={args.min_time}", "--benchmark_format=json"]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        print(f"check-benchmark-targets: {' '.join(cmd)} exited {run.returncode}\n{run.stderr}", file=sys.stderr)
        return 2
    report = json.loads(run.stdout)
    medians = {}
    for b in report["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        if b.get("error_occurred"):
            print(f"check-benchmark-targets: {b['run_name']}: {b.get('error_message')}", file=sys.stderr)
            return 2
        scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
        values = {k: v for k, v in b.items() if isinstance(v, (int, float))}
        values["real_time"] = b["real_time"] * scale
        medians[base_name(b["run_name"])] = values

    context = report.get("context", {})
    print(f"pkm_benchmarks on {context.get('host_name', '?')}, {context.get('num_cpus', '?')} CPUs, "
          f"load {context.get('load_avg', '?')}; median of {args.repetitions}, margin {args.margin}x")
    failed = 0
    for t in targets:
        values = medians.get(t["benchmark"])
        if values is None or t["statistic"] not in values:
            print(f"  {t['benchmark']:34s} {t['statistic']:9s} NOT MEASURED")
            failed += 1
            continue
        measured = values[t["statistic"]]
        limit = t["target_ns"] * args.margin
        if t["status"].startswith("open"):
            verdict = "open (" + t["status"][4:].strip() + "): " + ("meets target" if measured <= t["target_ns"] else "over target")
        elif measured <= t["target_ns"]:
            verdict = "ok"
        elif measured <= limit:
            verdict = "ok within margin (over target)"
        else:
            verdict = "FAIL"
            failed += 1
        print(f"  {t['benchmark']:34s} {t['statistic']:9s} {measured:10.0f} ns  target {t['target_ns']:8.0f}  "
              f"limit {limit:8.0f}  {verdict}")
    print("check-benchmark-targets: " + ("passed" if failed == 0 else f"{failed} target(s) failed"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
