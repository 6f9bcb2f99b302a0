#!/usr/bin/env bash
# Remakes the committed reports (results/reports.toml, results/README.md): the named ones, or
# every stale one (rotbench-tools index: what it ran is not what this tree runs) and those that read
# one, each after the reports it reads, from a committed tree; writes each remade report's
# fingerprint (rotbench-tools fingerprint), then the index, results/README.md. Prints the plan and
# its expected time on this machine first (results/reports.toml's minutes, measured on the
# 2-core CI machine). Resumable: a report finished at this commit is not made again
# (build/reports/COMMIT/NAME.seconds), so after an interrupt the same command goes on with the
# next one; each report's own script replaces the committed files only when its runs complete.
# Commit what it wrote afterwards.
# Usage: reports.sh [--allow-dirty] [NAME ...]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
# The binary every report runs is this commit's, so that the commit its runs name is this one;
# the plan compares each report's fingerprint with this build's.
cmake --preset release >/dev/null
cmake --build --preset release >/dev/null
plan=$(rotbench_tool index --plan "$@")
if [ -z "$plan" ]; then
  echo "reports: every report is current: nothing to make" >&2
  rotbench_tool index
  exit 0
fi
minutes=$(awk -F'\t' '{m += $2} END {print m}' <<<"$plan")
echo "reports: $(cut -f1 <<<"$plan" | paste -sd' ') in this order, about $minutes minutes" >&2
finished=build/reports/$(git rev-parse --short=12 HEAD)
mkdir -p "$finished"
while IFS=$'\t' read -r name expected command; do
  if [ -f "$finished/$name.seconds" ]; then
    echo "reports: $name: made at this commit already ($(cat "$finished/$name.seconds") s)" >&2
    continue
  fi
  echo "reports: $name: $command (about $expected minutes)" >&2
  start=$SECONDS
  bash -c "$command"
  rotbench_tool fingerprint --report "$name"  # what it ran, beside its runs
  echo "$((SECONDS - start))" > "$finished/$name.seconds"
  echo "reports: $name: made in $(( (SECONDS - start + 30) / 60 )) minutes" >&2
done <<<"$plan"
rotbench_tool index
