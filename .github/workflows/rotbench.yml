# rotbench's CI for GitHub Actions, for a project to copy (docs/ci-gate.md, "On GitHub Actions"):
# the README's test command, then the benchmark gate against the pull request's merge-base (or,
# on a push, against the newest landing of results/baseline/landings.json), measured and judged by
# that commit's own gate (`.ci/run gate`, docs/ci-gate.md, "The judge"). The gate writes its
# markdown summary to the job's page itself (scripts/ci-gate.sh appends build/gate/summary.md to
# $GITHUB_STEP_SUMMARY). Both run as root in a Debian 12 container, the system the scripts set
# up (scripts/setup.sh installs what is missing with apt-get).
name: rotbench

on:
  pull_request:
  push:
    branches: [main]

permissions:
  contents: read

concurrency:
  group: rotbench-${{ github.ref }}
  cancel-in-progress: true

jobs:
  test-and-gate:
    runs-on: ubuntu-latest
    container: debian:12
    timeout-minutes: 300
    steps:
      # Without git in the container, actions/checkout downloads a tarball with no history,
      # and the gate builds its reference from that history.
      - name: Install git
        run: |
          apt-get update -qq
          apt-get install -y -qq --no-install-recommends git ca-certificates >/dev/null

      - uses: actions/checkout@v4
        with:
          fetch-depth: 0

      # The workspace belongs to another user than the container's root.
      - name: Trust the workspace
        run: git config --global --add safe.directory "$GITHUB_WORKSPACE"

      - name: Test (README command 2)
        run: bash scripts/run-tests.sh

      - name: Gate against the merge-base
        if: github.event_name == 'pull_request'
        env:
          BASE_SHA: ${{ github.event.pull_request.base.sha }}
          HEAD_SHA: ${{ github.event.pull_request.head.sha }}
        # The merge-base's own gate and judge measure and judge the pull request (.ci/run gate).
        run: bash .ci/run gate --base "$(git merge-base "$BASE_SHA" "$HEAD_SHA")"

      - name: Gate against the newest landing
        if: github.event_name == 'push'
        run: bash .ci/run gate

      - name: Keep the gate's runs
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: gate
          path: build/gate/*.md
          if-no-files-found: ignore
