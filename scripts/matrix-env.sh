# Sourced first by the scripts that measure the gate's detection matrix (measure-gate.sh,
# measure-landings.sh): a committed tree (committed-tree.sh, which leaves the script's other
# arguments in script_args), a runtime folder for the Vulkan loader, and the gate's own
# measurements and judge (gate-lib.sh, gate-judge.sh), so that the matrix measures and judges
# as the gate does.
# Usage: source scripts/matrix-env.sh "$@"; set -- "${script_args[@]}"
source scripts/committed-tree.sh "$@"
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
source scripts/gate-lib.sh
source scripts/gate-judge.sh
