# stage NAME COMMAND...: runs COMMAND, then says on stderr what it took, as
# "$stage_by: NAME took N s", for the budget CI keeps (docs/ci-gate.md, "Cost and spread").
# Usage: stage_by=WHO; source scripts/stage.sh
stage() {
  local name=$1 start=$SECONDS
  shift
  "$@"
  echo "$stage_by: $name took $((SECONDS - start)) s" >&2
}
