# Sourced first by every script that writes into results/: a committed result comes from a
# committed tree (commit, then measure), so that the commit its context names can be checked
# out and the result made again. Refuses a tree with uncommitted changes to tracked files
# other than the outputs and their documents (results/, docs/, README.md, CHANGELOG.md: what
# scripts/reports.sh rewrites as it goes; cmake/GitCommit.cmake leaves the same out),
# unless the script's arguments hold --allow-dirty (an experiment that will not be committed);
# the other arguments are left in script_args.
# Usage: source scripts/committed-tree.sh "$@"; set -- "${script_args[@]}"
script_args=()
allow_dirty=0
for argument in "$@"; do
  if [ "$argument" = --allow-dirty ]; then allow_dirty=1; else script_args+=("$argument"); fi
done
outputs=(':!results' ':!docs' ':!README.md' ':!CHANGELOG.md')
if [ "$allow_dirty" = 0 ] && [ -n "$(git status --porcelain --untracked-files=no -- . "${outputs[@]}")" ]; then
  echo "$(basename "$0"): the tree has uncommitted changes, and results/ takes results of a" \
       "committed tree: commit, then measure (--allow-dirty for an experiment not to commit)" >&2
  exit 2
fi
