# Sourced first by the scripts that remake a current report (reference-reports.sh,
# driver-reports.sh, catalogue-reports.sh): the Python tools (tools.sh), a committed tree
# (committed-tree.sh, which leaves the script's other arguments in script_args), a runtime
# folder for the Vulkan loader, and the release build's binary that measures.
# Usage: source scripts/report-env.sh "$@"; set -- "${script_args[@]}"
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
rotbench=build/release/rotbench
