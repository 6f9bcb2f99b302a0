# Sourced by the scripts that compare builds on the four lavapipes of this machine
# (vector-access.sh, plain-shader.sh).
# lavapipe_rounds OUT ROUNDS "ADDRESSING..." RUN-ARGUMENTS...: one `rotbench run` per lavapipe
# and addressing, once per round for ROUNDS rounds, so that drift between processes falls on
# every setting alike, each into OUT/mesa-<version>-<addressing>-r<round>.json. The committed
# runs in OUT are replaced only when every run of the sweep completed.
lavapipe_rounds() {
  local out=$1 rounds=$2 addressings=$3 round mesa addressing
  shift 3
  rounds_tmp=$(mktemp -d "$out/.rounds-XXXXXX")
  trap 'rm -rf "$rounds_tmp"' EXIT
  for round in $(seq 1 "$rounds"); do
    for mesa in 22.3.6 25.0.7 26.1.6 26.2.6; do
      for addressing in $addressings; do
        build/release/rotbench run --device "Mesa $mesa" --addressing "$addressing" \
          --json "$rounds_tmp/mesa-$mesa-$addressing-r$round.json" "$@" >/dev/null
      done
    done
  done
  rm -f "$out"/*.json
  mv "$rounds_tmp"/*.json "$out"/
}
