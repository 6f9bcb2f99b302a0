# The Python tools (tools/rotbench_tools/, a package: pyproject.toml) run from this checkout as
# the one command `pip install .` gives: `rotbench_tool compare A.json B.json` runs what an
# installed `rotbench-tools compare A.json B.json` runs, with Debian's Python (its numpy, scipy
# and matplotlib). The name is also what a tree's gate and its judge share: scripts/ci-gate.sh
# and record-landing.sh reach another commit's tools through that commit's own copy of this
# file, whatever its tools run as. Usage: source scripts/tools.sh
rotbench_tools_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../tools" && pwd)

# rotbench_tool COMMAND ARGUMENTS...: `rotbench-tools COMMAND ARGUMENTS...`.
rotbench_tool() {
  PYTHONPATH="$rotbench_tools_dir${PYTHONPATH:+:$PYTHONPATH}" /usr/bin/python3 -m rotbench_tools "$@"
}
