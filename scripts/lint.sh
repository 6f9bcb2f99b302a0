#!/usr/bin/env bash
# The repository's style and static checks over every tracked C++ file: clang-format
# (.clang-format) must leave each file unchanged, and clang-tidy (.clang-tidy, on the release
# build's compile_commands.json) must report nothing. Exits 1 on any finding. About 5 minutes
# on two cores, so not part of CI; run it before a commit that touches C++.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --lint
cmake --preset release >/dev/null
cmake --build --preset release  # the generated SPIR-V headers the sources include
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
status=0
if ! clang-format --dry-run --Werror "${files[@]}"; then
  echo "lint: clang-format would change the files above (run clang-format -i on them)" >&2
  status=1
fi
mapfile -t units < <(git ls-files 'src/*.cpp' 'bench/*.cpp' 'tests/*.cpp')
findings=$(run-clang-tidy -quiet -p build/release -j "$(nproc)" "${units[@]}" 2>/dev/null |
  sed 's/\x1b\[[0-9;]*m//g' | grep -E "^$PWD/.*: (warning|error):" | sort -u || true)
if [ -n "$findings" ]; then
  echo "$findings"
  echo "lint: clang-tidy: $(echo "$findings" | wc -l) findings" >&2
  status=1
fi
[ "$status" = 0 ] && echo "lint: clang-format and clang-tidy clean (${#files[@]} files)"
exit "$status"
