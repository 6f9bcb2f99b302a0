#!/usr/bin/env bash
# The repository's style and static checks: clang-format (.clang-format) must leave every tracked
# C++ file unchanged, black (pyproject.toml) every Python file, flake8 (.flake8) and actionlint
# (the GitHub workflows: scripts/actionlint.cjs) must report nothing, and clang-tidy (.clang-tidy,
# on the release build's compile_commands.json) must report nothing. Exits 1 on any finding. --quick leaves out clang-tidy, which takes about 5 minutes on
# two cores: the rest takes seconds, and CI runs it (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0
case "${1:-}" in
  "") ;;
  --quick) quick=1 ;;
  *) echo "lint: unknown argument '$1' (the one option is --quick)" >&2; exit 2 ;;
esac
bash scripts/setup.sh --lint
status=0
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
if ! clang-format --dry-run --Werror "${files[@]}"; then
  echo "lint: clang-format would change the files above (run clang-format -i on them)" >&2
  status=1
fi
mapfile -t python < <(git ls-files '*.py')
if ! black --check --quiet "${python[@]}"; then
  echo "lint: black would reformat the files above (run black on them)" >&2
  status=1
fi
if ! flake8 "${python[@]}"; then
  echo "lint: flake8 findings above" >&2
  status=1
fi
mapfile -t workflows < <(git ls-files '.github/workflows/*.yml')
if [ ${#workflows[@]} -gt 0 ] && ! node scripts/actionlint.cjs "${workflows[@]}"; then
  echo "lint: actionlint findings above" >&2
  status=1
fi
if [ "$quick" = 0 ]; then
  cmake --preset release >/dev/null
  cmake --build --preset release  # the generated SPIR-V headers the sources include
  mapfile -t units < <(git ls-files '*.cpp')  # every translation unit: the program, the searches, the tests
  findings=$(run-clang-tidy -quiet -p build/release -j "$(nproc)" "${units[@]}" 2>/dev/null |
    sed 's/\x1b\[[0-9;]*m//g' | grep -E "^$PWD/.*: (warning|error):" | sort -u || true)
  if [ -n "$findings" ]; then
    echo "$findings"
    echo "lint: clang-tidy: $(echo "$findings" | wc -l) findings" >&2
    status=1
  fi
fi
[ "$status" = 0 ] && echo "lint: clean (${#files[@]} C++ files, ${#python[@]} Python files, ${#workflows[@]} workflows$([ "$quick" = 1 ] && echo ", clang-tidy left out"))"
exit "$status"
