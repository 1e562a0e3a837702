#!/usr/bin/env bash
# `pkm run` under SIGINT / SIGTERM (issue #18, defect 8): the run stops at the
# next cycle with the summary, exit 128 + signal, every telemetry row whole,
# and an existing --out is replaced only when the run is over.
#   signal_stop_test.sh PKM RUN_FILE WORK_DIR
set -euo pipefail
pkm=$1 run_file=$2 work=$3
mkdir -p "$work"
for sig in INT TERM; do
  out="$work/signal-$sig.csv"
  echo "an earlier output" >"$out"
  "$pkm" run --config "$run_file" --realtime --out "$out" >"$work/signal-$sig.txt" 2>&1 &
  pid=$!
  # Wait until the loop runs (rows in <out>.partial: the handlers are installed
  # before the run starts), at most 20 s.
  for _ in $(seq 200); do
    [[ -f "$out.partial" ]] && (( $(wc -l <"$out.partial") > 200 )) && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  # Still running, and the earlier output still there (the run writes beside it).
  kill -0 "$pid" || { echo "SIG$sig: the run ended before the signal"; cat "$work/signal-$sig.txt"; exit 1; }
  grep -qx "an earlier output" "$out"
  kill -"$sig" "$pid"
  rc=0
  wait "$pid" || rc=$?
  expected=$((128 + $(kill -l "$sig")))
  [[ $rc -eq $expected ]] || { echo "SIG$sig: exit $rc, expected $expected"; cat "$work/signal-$sig.txt"; exit 1; }
  grep -q "SAFE STOP at t = .*stop requested" "$work/signal-$sig.txt" || { cat "$work/signal-$sig.txt"; exit 1; }
  grep -q "stopped by signal" "$work/signal-$sig.txt"
  [[ ! -e "$out.partial" ]]
  # Every row has the header's column count; more than the first second ran, far less than 30 s.
  awk -F, 'NR == 1 { n = NF; next } NF != n { print "row " NR ": " NF " fields of " n; bad = 1 }
           END { if (bad || NR < 100 || NR > 30002) { print "rows: " NR; exit 1 } }' "$out"
done
echo "signal stop: ok"
