#!/usr/bin/env bash
# `pkm drive-sim` under SIGINT / SIGTERM (issue #18): the drives go to Quick
# stop active and are not enabled again by the master, the summary is printed
# and the exit code is 128 + signal; a
# `pkm run --plant can` connected to it then ends in a safe stop (exit 1),
# not as if the run had completed.
#   drive_sim_signal_test.sh PKM RUN_FILE WORK_DIR
set -euo pipefail
pkm=$1 run_file=$2 work=$3
mkdir -p "$work"
log= run_log= pid= run_pid=
# Whatever happens, no drive-sim or run outlives the test.
trap 'kill "$pid" "$run_pid" 2>/dev/null || true' EXIT
# A failure prints its reason and both processes' output so far.
fail() {
  echo "$1"
  for f in "$log" "$run_log"; do
    [[ -n $f && -f $f ]] && { echo "--- $f"; cat "$f"; }
  done
  exit 1
}
for sig in INT TERM; do
  log="$work/drive-sim-$sig.txt"
  rm -f "$log"  # the port is read from it: no earlier run's
  "$pkm" drive-sim --robot huang2025 --listen 127.0.0.1:0 >"$log" 2>&1 &
  pid=$!
  port=
  for _ in $(seq 100); do
    port=$(sed -n 's/.*socketcand raw mode on 127.0.0.1:\([0-9]*\).*/\1/p' "$log")
    [[ -n $port ]] && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  [[ -n $port ]] || fail "SIG$sig: drive-sim did not start"
  run_log="$work/run-$sig.txt"
  rc_run=0
  "$pkm" run --config "$run_file" --plant can --can "socketcand://127.0.0.1:$port" --lockstep \
    --duration 300 >"$run_log" 2>&1 &
  run_pid=$!
  # Let the run get going (start-up takes milliseconds), then stop the drives. Lock-step
  # runs 20-35x real time (9.5 s for these 300 s on 2026-12-22): a 30 s run once ended
  # in 0.96 s on a CI machine, before the signal.
  sleep 1
  kill -0 "$run_pid" || fail "SIG$sig: the run ended before the signal (port $port)"
  kill -0 "$pid" || fail "SIG$sig: drive-sim ended before the signal"
  kill -"$sig" "$pid"
  rc=0
  wait "$pid" || rc=$?
  expected=$((128 + $(kill -l "$sig")))
  [[ $rc -eq $expected ]] || fail "SIG$sig: drive-sim exit $rc, expected $expected"
  line=$(grep "pkm drive-sim: stopped by signal $(kill -l "$sig"): drives quick-stopped and held off, torque 0" "$log") \
    || fail "SIG$sig: no stop summary from drive-sim"
  # No drive enabled again by the master's RPDOs after the stop.
  [[ $line != *"Operation enabled"* ]] || fail "SIG$sig: $line"
  wait "$run_pid" || rc_run=$?
  [[ $rc_run -eq 1 ]] || fail "SIG$sig: pkm run exit $rc_run, expected 1 (safe stop)"
  grep -q "SAFE STOP" "$run_log" || fail "SIG$sig: no SAFE STOP in the run's output"
done
echo "drive-sim signal stop: ok"
