#!/usr/bin/env bash
# What Mesa 22.3.6 generates for the soa copy in its two buffer-access builds, which its release
# build will not print (GALLIVM_DEBUG needs a debug build): each build runs, perf samples it,
# gdb dumps the executable anonymous pages (llvmpipe's JIT code) and objdump disassembles them;
# bench/jit_profile.py then reads where the samples fall, beside a timed run of each build. Writes results/levers/MESA22-JIT.md.
# Needs perf (linux-perf), gdb and objdump (binutils); run it on an otherwise idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
for tool in perf gdb objdump; do
  command -v "$tool" >/dev/null || { echo "mesa22-jit.sh: needs $tool (apt-get install linux-perf gdb binutils)" >&2; exit 3; }
done
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
work=$(mktemp -d)
pid=
trap '[ -n "$pid" ] && kill "$pid" 2>/dev/null; rm -rf "$work"' EXIT
builds=()
for addressing in device-address descriptors; do
  flags=(--device "Mesa 22.3.6" --kernels copy --layouts soa --points 4Mi --no-cpu
         --workgroup-size 256 --points-per-invocation 1 --addressing "$addressing")
  build/release/rotbench run "${flags[@]}" --repetitions 5 --json "$work/$addressing.json" >/dev/null
  build/release/rotbench run "${flags[@]}" --repetitions 1000 >/dev/null &
  pid=$!
  sleep 8  # past the input set-up and the shader compile, into the timed repetitions
  perf record -q -e cpu-clock -p "$pid" -o "$work/$addressing.perf" -- sleep 3 2>/dev/null
  perf script -i "$work/$addressing.perf" -F ip > "$work/$addressing.ips" 2>/dev/null
  : > "$work/$addressing.dis"
  # Executable mappings with no file behind them: the JIT code.
  while read -r range perms _ _ _ path; do
    [[ $perms == r-x* || $perms == rwx* ]] && [[ -z ${path:-} ]] || continue
    start=0x${range%-*}
    gdb -p "$pid" -batch -ex "dump memory $work/page.bin $start 0x${range#*-}" >/dev/null 2>&1
    objdump -D -b binary -m i386:x86-64 --adjust-vma="$start" "$work/page.bin" >> "$work/$addressing.dis"
  done < "/proc/$pid/maps"
  kill "$pid"
  wait "$pid" 2>/dev/null || true
  pid=
  builds+=(--build "$addressing" "$work/$addressing.dis" "$work/$addressing.ips" "$work/$addressing.json")
done
/usr/bin/python3 bench/jit_profile.py "${builds[@]}" --out results/levers/MESA22-JIT.md \
  --command "bash scripts/mesa22-jit.sh"
