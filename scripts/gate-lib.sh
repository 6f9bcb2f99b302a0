# The CI gate's measurements, sourced by scripts/ci-gate.sh and the detection matrix's scripts:
# one side's exact counts and one timed process (scripts/gate-judge.sh judges them). A side is a
# name and a rotbench binary; its files go to $GATE_DIR/<name>-*.
source "$(dirname "${BASH_SOURCE[0]}")/tools.sh"

# What the rotbench binary is built from, as folders and files (bench/CMakeLists.txt): the
# library and the suite (src/), the shaders, the build, and the program's own folders. The search
# programs (bench/search/) and the Python tools are not part of it.
gate_program_sources=(src shaders cmake CMakeLists.txt CMakePresets.json bench/CMakeLists.txt
                      bench/cli bench/output)

# gate_kernels NEW_BINARY BASE_BINARY [--kernel-file K]...: the point kernels both sides have, of
# those the new side's table has the gate measure (`rotbench kernels --names points`: all but the
# diagnostic builds), the declared kernels of the files among them.
# A kernel the baseline lacks is gated from the next baseline on.
gate_kernels() {
  local theirs new=$1 base=$2
  shift 2
  theirs=$("$base" kernels --json "$@" | /usr/bin/python3 -c \
    'import json, sys; print(" ".join(k["name"] for k in json.load(sys.stdin) if k["table"] == "points"))')
  local kept=()
  for k in $("$new" kernels --names points "$@" | tr , ' '); do
    [[ " $theirs " == *" $k "* ]] && kept+=("$k")
  done
  (IFS=,; echo "${kept[*]}")
}

# gate_build COMMIT: builds COMMIT's rotbench (git archive into build/gate/reference-<commit>,
# kept for the next gate) unless it is built there already, and prints the binary's path. Its
# build folder lies as deep in its sources as the release preset's (build/release), so that
# ccache, which keys an object on its paths relative to the build folder (.ci/run), serves the
# reference every object the tree's build compiled from the same source.
gate_build() {
  local commit=$1 builds=build/gate src build
  src=$builds/reference-${1:0:12}
  build=$src/build/release
  if [ ! -x "$build/rotbench" ]; then
    echo "gate: building ${commit:0:12} in $src" >&2
    rm -rf "$src" && mkdir -p "$src"
    git archive "$commit" | tar -x -C "$src"
    # The archive has no history: keep git from finding this clone's around it.
    GIT_CEILING_DIRECTORIES=$PWD/$builds cmake -S "$src" -B "$build" -G Ninja \
      -DCMAKE_BUILD_TYPE=Release -DROTBENCH_GIT_COMMIT="${commit:0:12}" \
      -DROTBENCH_DRIVERS="$PWD/.deps/drivers.json" >/dev/null
    GIT_CEILING_DIRECTORIES=$PWD/$builds cmake --build "$build" --target rotbench >/dev/null
  fi
  echo "$build/rotbench"
}

# gate_suite_of KERNELS [--kernel-file K]...: the quick suite's arguments, on GATE_DEVICE
# (default Mesa 25.0.7: both sides must run the same driver, and the newest lavapipes need a
# process of their own, which valgrind follows but older baselines cannot start).
gate_suite_of() {
  gate_suite=(run --quick --no-cpu --device "${GATE_DEVICE:-Mesa 25.0.7}" --kernels "$1" "${@:2}")
}

# gate_count NAME BINARY [rotbench flags]: callgrind's counts (<name>-counts.json) and the static
# counts of the native JIT code (<name>-jit.json) of the quick suite. Neither depends on what
# else the machine runs, so sides may count at once.
gate_count() {
  local name=$1 bin=$2
  shift 2
  "$bin" "${gate_suite[@]}" --count-instructions --json "$GATE_DIR/$name-counts.json" "$@" \
    >/dev/null 2>"$GATE_DIR/$name-counts.log" &&
  GALLIVM_DEBUG=asm MESA_SHADER_CACHE_DISABLE=true "$bin" "${gate_suite[@]}" --repetitions 1 \
    --benchmark_min_time=0.001 --json "$GATE_DIR/$name-jit-run.json" "$@" \
    >/dev/null 2>"$GATE_DIR/$name-jit.txt" &&
  rotbench_tool codegen --dump "$GATE_DIR/$name-jit.txt" \
    --run "$GATE_DIR/$name-jit-run.json" --json "$GATE_DIR/$name-jit.json" >/dev/null
}

# gate_time NAME BINARY INDEX [rotbench flags]: timed process INDEX of a side (<name>-INDEX.json);
# on failure the end of its stderr is shown.
gate_time() {
  local name=$1 bin=$2 index=$3
  shift 3
  if ! "$bin" "${gate_suite[@]}" --json "$GATE_DIR/$name-$index.json" "$@" >/dev/null \
       2>"$GATE_DIR/$name-$index.log"; then
    echo "gate: timed process $index of $name failed:" >&2
    tail -n 3 "$GATE_DIR/$name-$index.log" >&2
    return 1
  fi
}
