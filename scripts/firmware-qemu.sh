#!/usr/bin/env bash
# The controller core on a microcontroller, emulated (docs/firmware.md):
# builds the firmware image of examples/firmware/ for three targets and runs
# each under QEMU, then checks what the host cannot:
#
#   fw-m7         Cortex-M7 (mps2-an500), controller in double
#   fw-m7-float   Cortex-M7 (mps2-an500), controller in float
#   fw-m4f        Cortex-M4F (mps2-an386), controller in float (single-precision FPU)
#
#  - the closed loop completes (a 1 kHz SysTick tick runs the controller step
#    on the plant's encoder counts; no safe stop, no missed tick; exit status 0);
#  - no heap: the link map's cross-reference table (-Wl,--cref) mentions
#    malloc, free, calloc, realloc, _sbrk, operator new/delete only where
#    src/no_heap.cpp defines them as traps;
#  - float images: the controller step's object code (controller.cpp) has no
#    double arithmetic (no __aeabi_d* call, no .f64 instruction);
#  - the stack: the painted main stack's high-water mark (the interrupt that
#    runs the step) within PKM_FW_MSP_BOUND_BYTES; the largest -fstack-usage
#    frames are listed;
#  - tracking: RMS error per axis within 5 µm (z) and 5e-5 rad (α, β) of the
#    host's `pkm run --lockstep --plant ode` of the same run file over the
#    same duration.
#
#   scripts/firmware-qemu.sh           # the checks above (scripts/test.sh stage firmware-qemu)
#   scripts/firmware-qemu.sh --bench   # also instruction counts and code sizes (docs/firmware.md tables)
#
# Environment: PKM_BUILD_DIR_PREFIX (default <repo>/build-: build-fw-m7, …),
# PKM_JOBS (default 2), PKM_FW_PKM (the host pkm, default <prefix>ci/apps/pkm),
# PKM_FW_RUN (default config/runs/huang2025-smc.yaml), PKM_FW_DURATION_S
# (simulated seconds, default 2), PKM_FW_QEMU_TIMEOUT (s per QEMU run, default 120),
# PKM_FW_MSP_BOUND_BYTES (default 4096), PKM_FW_TARGETS (default "m7-double m7-float m4f-float";
# also m4f-double: the double controller in software double on the Cortex-M4F),
# PKM_FW_PKMCORE_DIR (the pkmcore tree whose headers the images compile, default this one).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
jobs=${PKM_JOBS:-2}
prefix=${PKM_BUILD_DIR_PREFIX:-$repo/build-}
pkm=${PKM_FW_PKM:-${prefix}ci/apps/pkm}
run_file=${PKM_FW_RUN:-config/runs/huang2025-smc.yaml}
duration=${PKM_FW_DURATION_S:-2}
qemu_timeout=${PKM_FW_QEMU_TIMEOUT:-120}
msp_bound=${PKM_FW_MSP_BOUND_BYTES:-4096}
targets=${PKM_FW_TARGETS:-m7-double m7-float m4f-float}
pkmcore_dir=${PKM_FW_PKMCORE_DIR:-$repo}
bench=0
[[ ${1:-} == --bench ]] && bench=1
header=examples/firmware/generated/$(basename "$run_file" .yaml).hpp
fail=0
failed() { echo "firmware-qemu: FAIL: $*" >&2; fail=1; }

if [[ ! -x $pkm ]]; then
  echo "firmware-qemu: the host pkm ($pkm) is missing: build it first (scripts/test.sh stage ci, or" >&2
  echo "  cmake --build build-ci --target pkm), or point PKM_FW_PKM at one" >&2
  exit 2
fi
for tool in arm-none-eabi-g++ arm-none-eabi-objdump arm-none-eabi-size qemu-system-arm; do
  command -v "$tool" >/dev/null || { echo "firmware-qemu: $tool missing (scripts/install-deps.sh)" >&2; exit 2; }
done

# The committed header is the run file's (the ctest firmware_header_up_to_date checks it too).
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$pkm" firmware-header --config "$run_file" --out "$tmp/header.hpp"
if ! cmp -s "$tmp/header.hpp" "$header"; then
  failed "$header is not what '$pkm firmware-header --config $run_file' writes: regenerate it"
fi

# The host run over the same duration, on the plant the firmware has (RK4 ODE).
"$pkm" run --config "$run_file" --lockstep --plant ode --duration "$duration" --out "$tmp/host.csv" >"$tmp/host.txt"
# RMS of plant truth − reference per axis, from the telemetry (%.12g), as rt::TrackingSummary.
read -r host_z host_a host_b host_n < <(awk -F, '
  NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  { n++; for (k = 0; k < 3; ++k) { ax = (k == 0 ? "z" : (k == 1 ? "alpha" : "beta"));
      e = $(col[ax "_true"]) - $(col[ax "_ref"]); s[k] += e * e } }
  END { printf "%.9e %.9e %.9e %d\n", sqrt(s[0] / n), sqrt(s[1] / n), sqrt(s[2] / n), n }' "$tmp/host.csv")
echo "firmware-qemu: host pkm run --plant ode --duration $duration: $host_n cycles, RMS z $host_z m, alpha $host_a rad, beta $host_b rad"

# name → build dir, toolchain, board, QEMU cpu, scalar
declare -A dir toolchain board cpu scalar
dir[m7-double]=${prefix}fw-m7;       toolchain[m7-double]=cortex-m7;  board[m7-double]=mps2-an500; cpu[m7-double]=cortex-m7; scalar[m7-double]=double
dir[m7-float]=${prefix}fw-m7-float;  toolchain[m7-float]=cortex-m7;   board[m7-float]=mps2-an500;  cpu[m7-float]=cortex-m7;  scalar[m7-float]=float
dir[m4f-float]=${prefix}fw-m4f;      toolchain[m4f-float]=cortex-m4f; board[m4f-float]=mps2-an386; cpu[m4f-float]=cortex-m4; scalar[m4f-float]=float
# Not in the default list: the double controller on the single-precision FPU
# (software double, __aeabi_d*), for the instruction-count table.
dir[m4f-double]=${prefix}fw-m4f-double; toolchain[m4f-double]=cortex-m4f; board[m4f-double]=mps2-an386; cpu[m4f-double]=cortex-m4; scalar[m4f-double]=double

# key=value of the first "PKM-FW <topic>" line of a log.
field() { sed -n "/^PKM-FW $2 /{s/.*\\b$3=\\([^ ]*\\).*/\\1/p;q}" "$1"; }

# "<symbol> in <file>" for every allocator symbol a file other than
# src/no_heap.cpp mentions in a link map's cross-reference table (-Wl,--cref,
# --no-demangle: operator new/delete as _Znwj…, _Zdl…).
heap_references() {
  awk '
    /^Cross Reference Table/ { in_table = 1; next }
    !in_table { next }
    /^[^ ]/ { sym = $1; file = $2; watch = (sym ~ /^(malloc|free|calloc|realloc|_malloc_r|_free_r|_calloc_r|_realloc_r|_sbrk|_Zn[wa]j.*|_Zd[la]Pv.*)$/) }
    /^ / { file = $1 }
    watch && file !~ /no_heap\.cpp/ { print sym " in " file }' "$1"
}

run_qemu() {  # board cpu elf log [extra qemu args...]
  local b=$1 c=$2 elf=$3 log=$4
  shift 4
  local rc=0
  timeout "$qemu_timeout" qemu-system-arm -M "$b" -cpu "$c" -nographic -monitor none -serial null \
    -semihosting-config enable=on,target=native "$@" -kernel "$elf" >"$log" 2>&1 || rc=$?
  return $rc
}

summary=()
for t in $targets; do
  d=${dir[$t]}
  echo
  echo "=== firmware-qemu: $t (${board[$t]}, ${cpu[$t]}, controller in ${scalar[$t]}) in $d"
  extras=OFF
  [[ $bench -eq 1 ]] && extras=ON
  mkdir -p "$d"
  cmake -S examples/firmware -B "$d" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_TOOLCHAIN_FILE="$repo/cmake/toolchains/arm-none-eabi-${toolchain[$t]}.cmake" \
    -DPKM_FW_BOARD="${board[$t]}" -DPKM_FW_SCALAR="${scalar[$t]}" -DPKM_FW_DURATION_S="$duration" \
    -DPKM_FW_RUN_HEADER="$repo/$header" -DPKM_FW_EXTRAS=$extras -DPKMCORE_SOURCE_DIR="$pkmcore_dir" >"$d/configure.log" 2>&1 ||
    { cat "$d/configure.log"; exit 1; }
  targets_to_build=(pkm_fw_app pkm_fw_heap_probe)
  [[ $bench -eq 1 ]] && targets_to_build+=(pkm_fw_bench pkm_fw_size_kin pkm_fw_size_dyn pkm_fw_size_step)
  cmake --build "$d" -j"$jobs" --target "${targets_to_build[@]}"
  elf=$d/pkm_fw_app.elf

  # No heap: in the cross-reference table a symbol's first file defines it, the
  # rest reference it; the allocator symbols may appear only as no_heap.cpp's.
  # The guard's own test first: the probe image that calls malloc must show
  # the reference, and end in the trap (exit status 3).
  probe_refs=$(heap_references "$d/pkm_fw_heap_probe.map")
  [[ $probe_refs == *"malloc in "*heap_probe* ]] ||
    failed "$t: the link-map check does not see the probe's malloc (got: ${probe_refs:-nothing})"
  rc=0
  run_qemu "${board[$t]}" "${cpu[$t]}" "$d/pkm_fw_heap_probe.elf" "$d/pkm_fw_heap_probe.log" || rc=$?
  [[ $rc -eq 3 ]] && grep -q '^PKM-FW trap heap malloc' "$d/pkm_fw_heap_probe.log" ||
    failed "$t: the heap probe did not end in the malloc trap (exit $rc; $d/pkm_fw_heap_probe.log)"
  heap_refs=$(heap_references "$d/pkm_fw_app.map")
  if [[ -n $heap_refs ]]; then
    failed "$t: the link map has allocator references outside src/no_heap.cpp:"$'\n'"$heap_refs"
  else
    echo "firmware-qemu: $t: no allocator referenced (link map --cref: only src/no_heap.cpp's traps; the probe's malloc is seen and traps)"
  fi

  # Float images: no double arithmetic in the controller step's object code.
  obj=$(find "$d" -path '*pkm_fw_controller_step.dir*' -name 'controller.cpp.obj' -print -quit)
  if [[ ${scalar[$t]} == float ]]; then
    arm-none-eabi-objdump -d "$obj" >"$d/controller_step.dis"
    doubles=$(grep -E '__aeabi_d[a-z0-9]*|\.f64' "$d/controller_step.dis" || true)
    if [[ -n $doubles ]]; then
      functions=$(awk '/^[0-9a-f]+ <.*>:$/ { fn = $2 } /__aeabi_d[a-z0-9]*|\.f64/ { n[fn]++ } END { for (f in n) printf "  %5d  %s\n", n[f], f }' \
                  "$d/controller_step.dis" | sort -rn | awk 'NR <= 12')
      failed "$t: the float controller step has $(wc -l <<<"$doubles") double-arithmetic instructions/calls (objdump -d $obj), in:"$'\n'"$functions"
    else
      echo "firmware-qemu: $t: controller step object code has no __aeabi_d* call and no .f64 instruction"
    fi
  fi

  # -fstack-usage of the step's translation unit: its largest frames, and the sum
  # of all its frames — a bound on any call chain inside it (no recursion; libm
  # calls come on top). The painted high-water mark below is the measured depth.
  su_file=$(find "$d" -path '*pkm_fw_controller_step.dir*' -name 'controller.cpp.su' -print -quit)
  su_sum=$(awk -F'\t' '{ s += $2 } END { print s + 0 }' "$su_file")
  su_top=$(sort -t$'\t' -k2 -n -r "$su_file" |
           awk -F'\t' 'NR <= 3 { f = $1; sub(/^[^:]*:[0-9]+:[0-9]+:/, "", f); sub(/\(.*/, "", f); sub(/.* /, "", f); printf "%s %d B; ", f, $2 }')
  echo "firmware-qemu: $t: -fstack-usage of the controller step TU: sum of its frames $su_sum B; largest: $su_top"

  log=$d/pkm_fw_app.log
  t0=$SECONDS
  rc=0
  run_qemu "${board[$t]}" "${cpu[$t]}" "$elf" "$log" -icount shift=0,sleep=off || rc=$?
  grep '^PKM-FW' "$log" || true
  if [[ $rc -ne 0 ]]; then
    failed "$t: QEMU exit status $rc ($( [[ $rc -eq 124 ]] && echo "timeout after ${qemu_timeout} s" || echo "the image's status"); $log)"
    tail -n 5 "$log" >&2
    continue
  fi
  rms_z=$(field "$log" tracking rms_z_m); rms_a=$(field "$log" tracking rms_alpha_rad); rms_b=$(field "$log" tracking rms_beta_rad)
  cycles=$(field "$log" run cycles)
  msp=$(field "$log" stack msp_used_bytes)
  step_max=$(field "$log" step instructions_max_icount0)
  verdict=$(awk -v z="$rms_z" -v a="$rms_a" -v b="$rms_b" -v hz="$host_z" -v ha="$host_a" -v hb="$host_b" 'BEGIN {
    dz = z - hz; da = a - ha; db = b - hb; if (dz < 0) dz = -dz; if (da < 0) da = -da; if (db < 0) db = -db;
    ok = (dz <= 5e-6 && da <= 5e-5 && db <= 5e-5);
    printf "%s dz=%.3e m da=%.3e rad db=%.3e rad", ok ? "ok" : "OUT", dz, da, db }')
  [[ $verdict == ok* ]] || failed "$t: tracking RMS differs from the host run beyond 5e-6 m / 5e-5 rad: $verdict"
  [[ $cycles == "$host_n" ]] || failed "$t: $cycles cycles on the target, $host_n on the host"
  (( msp <= msp_bound )) || failed "$t: main-stack high-water $msp B > PKM_FW_MSP_BOUND_BYTES=$msp_bound"
  summary+=("$(printf '%-10s RMS z %s m  alpha %s rad  beta %s rad  (vs host: %s)  step max %s instr  MSP %s B (.su sum %s B)  QEMU %d s' \
    "$t" "$rms_z" "$rms_a" "$rms_b" "$verdict" "$step_max" "$msp" "$su_sum" $((SECONDS - t0)))")

  if [[ $bench -eq 1 ]]; then
    blog=$d/pkm_fw_bench.log
    run_qemu "${board[$t]}" "${cpu[$t]}" "$d/pkm_fw_bench.elf" "$blog" -icount shift=0,sleep=off ||
      failed "$t: the bench image failed ($blog)"
    grep '^PKM-FW' "$blog" || true
    for part in kin dyn step; do
      arm-none-eabi-size "$d/pkm_fw_size_$part.elf" | awk -v t="$t" -v p="$part" 'NR == 2 {
        printf "PKM-FW size target=%s image=%s text=%d data=%d bss=%d\n", t, p, $1, $2, $3 }'
    done
    arm-none-eabi-size "$elf" | awk -v t="$t" 'NR == 2 { printf "PKM-FW size target=%s image=app text=%d data=%d bss=%d\n", t, $1, $2, $3 }'
  fi
done

echo
echo "firmware-qemu: host (ode plant, ${duration} s): RMS z $host_z m  alpha $host_a rad  beta $host_b rad"
printf 'firmware-qemu: %s\n' "${summary[@]}"
if [[ $fail -ne 0 ]]; then
  echo "firmware-qemu: FAILED" >&2
  exit 1
fi
echo "firmware-qemu: passed"
