#!/usr/bin/env python3
"""Runs pkm_benchmarks on the benchmarks of a ratios table and checks each
benchmark against its reference, measured side by side in the same run.

    check-benchmark-ratios.py PKM_BENCHMARKS RATIOS.csv [--repetitions 5] [--min-time 0.2]

The repetitions are interleaved (--benchmark_enable_random_interleaving), and
each benchmark's figure is the minimum over its repetitions of the CPU time
per iteration: on a shared 2-core machine the minimum is the run least
disturbed by the neighbours, and CPU time leaves out the time the thread was
not scheduled. Prints one line per row (both minima, the ratio, the limit,
the verdict) and exits 1 if a ratio exceeds its limit, 2 on a usage or run
error. This is the `benchmark_ratios` test of `ctest -L timing`.
"""
import argparse
import csv
import json
import subprocess
import sys


def load_ratios(path):
    with open(path, newline="") as f:
        rows = [line for line in f if line.strip() and not line.lstrip().startswith("#")]
    ratios = []
    for row in csv.DictReader(rows):
        ratios.append({
            "benchmark": row["benchmark"].strip(),
            "reference": row["reference"].strip(),
            "max_ratio": float(row["max_ratio"]),
            "why": row.get("why", "").strip(),
        })
    return ratios


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("benchmarks", help="path to pkm_benchmarks")
    parser.add_argument("ratios", help="ratios table (CSV)")
    parser.add_argument("--repetitions", type=int, default=5, help="benchmark repetitions (default 5)")
    parser.add_argument("--min-time", default="0.2", help="--benchmark_min_time per repetition (default 0.2 s)")
    args = parser.parse_args()

    try:
        ratios = load_ratios(args.ratios)
    except (OSError, KeyError, ValueError) as e:
        print(f"check-benchmark-ratios: {args.ratios}: {e}", file=sys.stderr)
        return 2
    names = sorted({r["benchmark"] for r in ratios} | {r["reference"] for r in ratios})
    cmd = [args.benchmarks, "--benchmark_filter=^(" + "|".join(names) + ")$",
           f"--benchmark_repetitions={args.repetitions}", "--benchmark_enable_random_interleaving=true",
           f"--benchmark_min_time={args.min_time}", "--benchmark_format=json"]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        print(f"check-benchmark-ratios: {' '.join(cmd)} exited {run.returncode}\n{run.stderr}", file=sys.stderr)
        return 2
    report = json.loads(run.stdout)
    minima = {}
    for b in report["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        if b.get("error_occurred"):
            print(f"check-benchmark-ratios: {b['run_name']}: {b.get('error_message')}", file=sys.stderr)
            return 2
        scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
        t = b["cpu_time"] * scale
        name = b["run_name"]
        minima[name] = min(minima.get(name, t), t)

    context = report.get("context", {})
    print(f"pkm_benchmarks on {context.get('host_name', '?')}, {context.get('num_cpus', '?')} CPUs, "
          f"load {context.get('load_avg', '?')}; min CPU time of {args.repetitions} interleaved repetitions")
    failed = 0
    for r in ratios:
        b, ref = minima.get(r["benchmark"]), minima.get(r["reference"])
        if b is None or ref is None:
            print(f"  {r['benchmark']:32s} / {r['reference']:28s} NOT MEASURED")
            failed += 1
            continue
        ratio = b / ref
        verdict = "ok" if ratio <= r["max_ratio"] else "FAIL"
        failed += verdict == "FAIL"
        print(f"  {r['benchmark']:32s} {b:8.1f} ns / {r['reference']:28s} {ref:8.1f} ns = {ratio:5.2f}  "
              f"limit {r['max_ratio']:4.2f}  {verdict}  ({r['why']})")
    print("check-benchmark-ratios: " + ("passed" if failed == 0 else f"{failed} ratio(s) failed"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
