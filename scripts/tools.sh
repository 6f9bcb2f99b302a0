# The Python tools (tools/rotbench_tools/, a package: pyproject.toml) run from this checkout by
# the names `pip install .` gives them: `rotbench_tool compare A.json B.json` runs what an
# installed `rotbench-compare A.json B.json` runs, with Debian's Python (its numpy, scipy and
# matplotlib). Usage: source scripts/tools.sh
rotbench_tools_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../tools" && pwd)

# rotbench_tool NAME ARGUMENTS...: the console script rotbench-NAME.
rotbench_tool() {
  local module=${1//-/_}
  shift
  PYTHONPATH="$rotbench_tools_dir${PYTHONPATH:+:$PYTHONPATH}" /usr/bin/python3 -m "rotbench_tools.$module" "$@"
}
