#!/usr/bin/env bash
# What Mesa 22.3.6 generates for a kernel, which its release build will not print (GALLIVM_DEBUG
# needs a debug build): each build runs, perf samples it, gdb dumps the executable anonymous pages
# (llvmpipe's JIT code) and objdump disassembles them; rotbench-tools jit-profile then reads where
# the samples fall, beside a timed run of each build.
#
# Usage: mesa22-jit.sh [--kernels K1,K2,... --layout LAYOUT --shape WGxPPI --out FILE]
# Without arguments the builds are the soa copy's two buffer accesses at 256 x 1, into
# results/archive/levers/MESA22-JIT.md. With --kernels each build is one kernel in LAYOUT (default
# soa) at SHAPE (default 512x16, soa's default), in the default addressing. Needs perf (linux-perf),
# gdb and objdump (binutils); run it on an otherwise idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
for tool in perf gdb objdump; do
  command -v "$tool" >/dev/null || { echo "mesa22-jit.sh: needs $tool (apt-get install linux-perf gdb binutils)" >&2; exit 3; }
done
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
command="bash scripts/mesa22-jit.sh${*:+ $*}"
kernels= layout=soa shape=512x16 out=results/archive/levers/MESA22-JIT.md
while [ $# -gt 0 ]; do
  case $1 in
    --kernels|--layout|--shape|--out)
      [ $# -ge 2 ] || { echo "mesa22-jit.sh: $1 needs a value" >&2; exit 2; }
      declare "${1#--}=$2"; shift 2 ;;
    *) echo "mesa22-jit.sh: unknown argument '$1' (--kernels, --layout, --shape, --out)" >&2; exit 2 ;;
  esac
done
if ! [[ $shape =~ ^([0-9]+)x([0-9]+)$ ]]; then
  echo "mesa22-jit.sh: --shape must be WORKGROUPxPOINTS, like 512x16, not '$shape'" >&2
  exit 2
fi
workgroup=${BASH_REMATCH[1]} per_invocation=${BASH_REMATCH[2]}
work=$(mktemp -d)
pid=
trap '[ -n "$pid" ] && kill "$pid" 2>/dev/null; rm -rf "$work"' EXIT
builds=() names=()
if [ -n "$kernels" ]; then
  names=(${kernels//,/ })
else
  names=(device-address descriptors)
fi
for name in "${names[@]}"; do
  if [ -n "$kernels" ]; then
    flags=(--device "Mesa 22.3.6" --kernels "$name" --layouts "$layout" --points 4Mi --no-cpu
           --workgroup-size "$workgroup" --points-per-invocation "$per_invocation")
  else
    flags=(--device "Mesa 22.3.6" --kernels copy --layouts soa --points 4Mi --no-cpu
           --workgroup-size 256 --points-per-invocation 1 --addressing "$name")
  fi
  build/release/rotbench run "${flags[@]}" --repetitions 5 --json "$work/$name.json" >/dev/null
  # The sampled process runs the build's own case alone: a rotation's run starts with its copy.
  only=()
  [ -n "$kernels" ] && only=(--benchmark_filter="^gpu/$name/")
  build/release/rotbench run "${flags[@]}" --repetitions 1000 "${only[@]}" >/dev/null &
  pid=$!
  sleep 8  # past the input set-up and the shader compile, into the timed repetitions
  perf record -q -e cpu-clock -p "$pid" -o "$work/$name.perf" -- sleep 3 2>/dev/null
  perf script -i "$work/$name.perf" -F ip > "$work/$name.ips" 2>/dev/null
  : > "$work/$name.dis"
  # Executable mappings with no file behind them: the JIT code.
  while read -r range perms _ _ _ path; do
    [[ $perms == r-x* || $perms == rwx* ]] && [[ -z ${path:-} ]] || continue
    start=0x${range%-*}
    gdb -p "$pid" -batch -ex "dump memory $work/page.bin $start 0x${range#*-}" >/dev/null 2>&1
    objdump -D -b binary -m i386:x86-64 --adjust-vma="$start" "$work/page.bin" >> "$work/$name.dis"
  done < "/proc/$pid/maps"
  kill "$pid"
  wait "$pid" 2>/dev/null || true
  pid=
  builds+=(--build "$name" "$work/$name.dis" "$work/$name.ips" "$work/$name.json")
done
described=()
if [ -n "$kernels" ]; then
  described=(--subject "running $layout kernels ($workgroup x $per_invocation points per invocation)"
             --points-per-lane "$per_invocation")
fi
rotbench_tool jit-profile "${builds[@]}" --out "$out" --command "$command" "${described[@]}"
