#!/usr/bin/env bash
# rotbench on a machine with a discrete GPU that has no build tools and no network: one folder,
# .gpu/ (git ignores it), copied there, carries everything the run needs, and one command runs it
# there within about 8 minutes, each stage under its own time limit, every file it writes in
# $OUT. docs/gpu.md says what each stage measures.
#
#   bash scripts/gpu-run.sh prepare   # here: build the release preset, gather .gpu/
#   bash scripts/gpu-run.sh test      # here: prepare, then the runner on lavapipe at small
#                                     # sizes into a fresh OUT, and check what it wrote
# GPU_DIR gathers into another folder than .gpu/, ROTBENCH_BINARY takes that binary instead of
# building the release preset (ctest gpu_run_local runs `test` so, on the build under test).
#   OUT=dir bash .gpu/gpu-run.sh --device   # there: the run
#   OUT=dir bash .gpu/gpu-run.sh --local    # here: the same stages on lavapipe, small sizes
#
# There, in the folder .gpu/ was copied to, after `prepare` here (the run takes about 8 minutes):
#   OUT=out bash .gpu/gpu-run.sh --device
# What it leaves in $OUT, at most 7 files: gpu-run.log (every stage's command, output, exit status and
# time, then a check of each JSON), one JSON per `rotbench run` stage (points-16Mi,
# catalogue-4Mi, memory-16Mi, points-256Mi), claims.tar.gz (`rotbench claims --out`)
# and, when a stage ran out of time, partial.tar.gz: its journal FILE.partial with the cases it
# finished (`rotbench run ... --resume` goes on from it).
#
# .gpu/ holds: bin/rotbench (stripped; its SPIR-V is compiled in), lib/ (the shared libraries
# `ldd` names beyond the C library, used there only where the machine lacks them), debs/ (the
# Vulkan loader and GL dispatch packages, unpacked over / there when no loader is installed),
# gpu-run.sh (this file) and MANIFEST (the commit and checksums).
set -uo pipefail

mode=${1:-}
here=$(cd "$(dirname "$0")" && pwd)

# ---------------------------------------------------------------------------------------------
# The local half.

prepare() {
  set -e
  cd "$here/.."
  local root=$PWD gpu=${GPU_DIR:-$PWD/.gpu} bin=${ROTBENCH_BINARY:-}
  export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
  if [ -z "$bin" ]; then
    cmake --preset release >/dev/null
    cmake --build --preset release -j "${JOBS:-2}"
    bin=build/release/rotbench
  fi
  mkdir -p "$gpu/bin" "$gpu/debs"
  rm -rf "${gpu:?}/lib" && mkdir -p "$gpu/lib"
  install -m 755 "$bin" "$gpu/bin/rotbench"
  strip "$gpu/bin/rotbench"
  # Every library the binary loads beyond the C library's own (libc, libm, the dynamic loader).
  ldd "$bin" | awk '$3 ~ /^\// {print $3}' | while read -r lib; do
    case "$(basename "$lib")" in
      libc.so.* | libm.so.* | libpthread.so.* | libdl.so.* | librt.so.* | ld-linux*) ;;
      *) cp -L "$lib" "$gpu/lib/" ;;
    esac
  done
  # The loader packages, with an apt state of their own (the system's is left alone): once.
  if ! ls "$gpu"/debs/libvulkan1_*.deb >/dev/null 2>&1; then
    local lists=/tmp/rotbench-gpu-apt
    local o=(-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 "-oDir::State::Lists=$lists")
    mkdir -p "$lists/partial"
    apt-get "${o[@]}" update >/dev/null
    (cd "$gpu/debs" && apt-get "${o[@]}" download libvulkan1 libegl1 libglvnd0 libopengl0 \
      libgl1 libglx0 libgles2 >/dev/null)
  fi
  install -m 755 "$root/scripts/gpu-run.sh" "$gpu/gpu-run.sh"
  {
    echo "commit $(git -C "$root" rev-parse HEAD 2>/dev/null || echo unknown)$(
      git -C "$root" diff --quiet HEAD 2>/dev/null || echo ' (with uncommitted changes)')"
    echo "prepared $(date -u +%Y-%m-%dT%H:%M:%SZ) on $(uname -m)"
    (cd "$gpu" && sha256sum bin/rotbench lib/* debs/*)
  } >"$gpu/MANIFEST"
  local size
  size=$(du -sm "$gpu" | cut -f1)
  echo "gpu-run: $gpu ready ($size MiB)"
  [ "$size" -lt 60 ] || { echo "gpu-run: $gpu is $size MiB, over the 60 MiB it is kept to" >&2; exit 1; }
}

# The runner here on lavapipe into a fresh OUT, which checks every file it wrote; OUT is kept
# when it fails.
self_test() {
  prepare
  local out gpu=${GPU_DIR:-$here/../.gpu}
  out=$(mktemp -d /tmp/gpu-run-test.XXXXXX)
  OUT=$out bash "$gpu/gpu-run.sh" --local || { echo "gpu-run: runner failed; its files: $out" >&2; exit 1; }
  echo "gpu-run: the local run's files:"
  ls -l "$out"
  rm -rf "$out"
}

# ---------------------------------------------------------------------------------------------
# The remote half: the runner.

log() { echo "gpu-run: $*" | tee -a "$OUT/gpu-run.log"; }

# stage NAME SECONDS COMMAND...: runs COMMAND under its limit, its output in the log.
stage() {
  local name=$1 limit=$(($2 * ${GPU_RUN_TIME_PERCENT:-100} / 100))
  [ "$limit" -ge 1 ] || limit=1  # timeout 0 would mean none
  shift 2
  log "stage $name (limit ${limit}s): $*"
  local start=$SECONDS status
  timeout -k 10 "$limit" "$@" >>"$OUT/gpu-run.log" 2>&1
  status=$?
  [ "$status" = 124 ] && log "stage $name: out of time after ${limit}s"
  log "stage $name: exit $status after $((SECONDS - start))s"
  return "$status"
}

# The JSON checks: each file parses, and says how many cases ran, failed or broke their bound.
check_json() {
  python3 - "$@" <<'EOF' | tee -a "$OUT/gpu-run.log"
import json, sys

bad = 0
for path in sys.argv[1:]:
    try:
        with open(path) as f:
            doc = json.load(f)
        ctx = doc["context"]
        runs = [b for b in doc["benchmarks"] if b.get("run_type") == "iteration"]
    except Exception as e:
        print(f"check: {path}: not a rotbench JSON: {e}")
        bad += 1
        continue
    failed = [b["name"] for b in runs if b.get("error_occurred")]
    over = [
        b["name"]
        for b in runs
        if not b.get("error_occurred")
        and b.get("error_bound_eps") is not None
        and b.get("bounded_err", b.get("max_err_eps", 0)) > b["error_bound_eps"]
    ]
    print(
        f"check: {path}: {len(runs)} runs, {len(failed)} failed, {len(over)} over their bound; "
        f"device {ctx.get('rotbench_device')}, memory {ctx.get('rotbench_memory')}, "
        f"timestamp period {ctx.get('rotbench_timestamp_period_ns')} ns, "
        f"subgroup {ctx.get('rotbench_subgroup_size')}"
    )
    for name in (failed + over)[:10]:
        print(f"check:   {name}")
    bad += not runs
sys.exit(1 if bad else 0)
EOF
}

runner() {
  local local_run=$1
  : "${OUT:?set OUT to the folder whose files come back}"
  mkdir -p "$OUT"
  : >"$OUT/gpu-run.log"
  local gpu=$here work
  [ -d "$gpu/bin" ] || gpu=$(cd "$here/.." && pwd)/.gpu  # called as scripts/gpu-run.sh
  local bin=$gpu/bin/rotbench
  [ -x "$bin" ] || { echo "gpu-run: $bin missing (bash scripts/gpu-run.sh prepare)" >&2; exit 2; }
  work=$(mktemp -d /tmp/gpu-run.XXXXXX)
  trap 'rm -rf "$work"' EXIT
  export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
  # No unpacked CPU drivers of this checkout's .deps/ there: the machine's own drivers only.
  export ROTBENCH_DRIVERS=
  log "$(head -n 2 "$gpu/MANIFEST" | tr '\n' ' ')- running on $(uname -n), $(nproc) CPUs"

  if [ "$local_run" = 0 ]; then
    # The loader, where the machine has none.
    if ! ldconfig -p | grep -q 'libvulkan\.so\.1'; then
      for f in "$gpu"/debs/*.deb; do dpkg -x "$f" /; done
      ldconfig
      log "unpacked the loader packages"
    fi
  fi
  # The carried libraries, for those the machine lacks or has too old ("version `GLIBCXX_3.4.30'
  # not found").
  mkdir -p "$work/lib"
  local missing
  missing=$(ldd "$bin" 2>&1 | awk '/not found/ {
    if ($2 == "=>") { print $1; next }
    for (i = 1; i <= NF; i++) if ($i ~ /\/lib[^\/]*\.so/) {
      n = split($i, a, "/"); sub(/:$/, "", a[n]); print a[n]; break
    }
  }' | sort -u)
  for lib in $missing; do
    [ -e "$gpu/lib/$lib" ] && ln -sf "$gpu/lib/$lib" "$work/lib/$lib"
  done
  [ -n "$missing" ] && log "carried libraries used: $(echo "$missing" | tr '\n' ' ')"
  export LD_LIBRARY_PATH=$work/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
  if [ "$local_run" = 1 ]; then
    # Here every library is found on the system: check that the carried set alone would do.
    local unresolved
    unresolved=$(LD_LIBRARY_PATH=$gpu/lib ldd "$bin" |
      awk -v carried="$gpu/lib/" '$3 ~ /^\// && index($3, carried) != 1 {print $1}' |
      grep -Ev '^(libc|libm|libpthread|libdl|librt)\.so|ld-linux' || true)
    if [ -n "$unresolved" ]; then
      log "carried libraries incomplete: $(echo "$unresolved" | tr '\n' ' ')"
      exit 1
    fi
    log "carried libraries complete ($(find "$gpu/lib" -type f | wc -l) files)"
  fi

  # A GPU, or NVIDIA's ICD where the loader found none.
  local pick='import json,sys; d=[x for x in json.load(sys.stdin) if x["type"]!="cpu"]; print(d[0]["index"] if d else "")'
  local device=""
  if [ "$local_run" = 0 ]; then
    device=$("$bin" devices --json 2>>"$OUT/gpu-run.log" | python3 -c "$pick" 2>/dev/null)
    if [ -z "$device" ]; then
      export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
      export __EGL_VENDOR_LIBRARY_FILENAMES=/usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json
      log "no GPU found by the loader: VK_DRIVER_FILES=$VK_DRIVER_FILES"
      device=$("$bin" devices --json 2>>"$OUT/gpu-run.log" | python3 -c "$pick" 2>/dev/null)
    fi
  fi
  stage devices 20 "$bin" devices
  if [ "$local_run" = 0 ] && [ -z "$device" ]; then
    log "no GPU device found (the log above says what the loader saw): nothing run"
    exit 1
  fi

  # Sizes: the run's, or the local test's (lavapipe on two cores).
  local small=16Mi large=256Mi records=4Mi reps=5 record_reps=3
  if [ "$local_run" = 1 ]; then
    small=64Ki large=256Ki records=16Ki reps=2 record_reps=1
  fi
  # The kernels the reports measure, as the committed results' scripts name them.
  local point_kernels catalogue
  point_kernels=$("$bin" kernels --names points)
  catalogue=$("$bin" kernels --names records)
  # Google Benchmark sizes each case's iterations from the device time alone; staged arrays
  # cross PCIe twice a run outside it, so its default 0.5 s would cost a minute per case.
  local run=("$bin" run ${device:+--device "$device"} --no-cpu --benchmark_min_time=0.01)
  [ "$local_run" = 1 ] && run+=(--validation)
  local jsons=()
  # points NAME LIMIT ARGS...: one `rotbench run` stage writing $work/NAME.json.
  points() {
    local name=$1 limit=$2
    shift 2
    stage "$name" "$limit" "${run[@]}" "$@" --json "$work/$name.json"
    jsons+=("$work/$name.json")
  }
  points "points-$small" 150 --kernels "$point_kernels" --points "$small" \
    --repetitions "$reps"
  # The catalogue with the copy its bandwidth is measured against and its compute-only builds,
  # as scripts/catalogue-reports.sh runs it, and `rotbench claims`: CATALOGUE.md's two
  # inputs.
  points "catalogue-$records" 120 --kernels "copy,$catalogue" --layouts packed --rooflines \
    --points "$records" --repetitions "$record_reps"
  stage claims 30 "$bin" claims ${device:+--device "$device"} --out "$work/claims" &&
    tar -C "$work" -czf "$OUT/claims.tar.gz" claims
  # The memory path the default did not take: mapped host memory on a discrete GPU (read by the
  # kernels over PCIe), staged on unified memory.
  local memory=mapped
  grep -q '"rotbench_memory": "mapped"' "$work/points-$small.json" 2>/dev/null && memory=staged
  points "memory-$small" 30 --memory "$memory" --kernels copy,quat_fast \
    --layouts soa --points "$small" --repetitions "$reps"
  # Each case at 2^28 points costs the host tens of seconds (inputs, the float64 oracle, staged
  # arrays over PCIe each iteration): the 3D copy and three rotations, in two layouts.
  points "points-$large" 150 --kernels copy,mat3,quat_fast,quat_sandwich --layouts padded,soa \
    --points "$large" --repetitions "$reps"

  # Into $OUT: each finished JSON, and the journals of the stages that ran out of time.
  local done_jsons=()
  for j in "${jsons[@]}"; do
    if [ -s "$j" ]; then cp "$j" "$OUT/" && done_jsons+=("$OUT/$(basename "$j")"); fi
  done
  local partials
  partials=$(cd "$work" && ls ./*.partial 2>/dev/null)
  if [ -n "$partials" ]; then
    # shellcheck disable=SC2086
    tar -C "$work" -czf "$OUT/partial.tar.gz" $partials
    log "journals of unfinished stages in partial.tar.gz: $(echo "$partials" | tr '\n' ' ')"
  fi
  local status=0
  if [ "${#done_jsons[@]}" -gt 0 ]; then
    check_json "${done_jsons[@]}" || status=1
  else
    log "no stage finished"
    status=1
  fi
  [ "${#done_jsons[@]}" = "${#jsons[@]}" ] || status=1
  log "done in ${SECONDS}s: $(cd "$OUT" && echo *)"
  exit "$status"
}

case "$mode" in
  prepare) prepare ;;
  test) self_test ;;
  --device) runner 0 ;;
  --local) runner 1 ;;
  *)
    echo "usage: bash scripts/gpu-run.sh prepare|test, or OUT=dir bash .gpu/gpu-run.sh --device|--local" >&2
    exit 2
    ;;
esac
