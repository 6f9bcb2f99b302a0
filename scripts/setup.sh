#!/usr/bin/env bash
# Installs what rotbench needs on Debian 12, idempotently: Debian packages (skipped when
# present), and four more CPU Vulkan implementations unpacked into .deps/ beside the system's
# Mesa 22.3.6 (Mesa 25.0.7, 26.1.6 and 26.2.6's lavapipe, and SwiftShader), listed in
# .deps/drivers.json.
# --lint also installs clang-format, clang-tidy, black and flake8, and actionlint from npm into
# .deps/npm (scripts/lint.sh), and ccache, which CI's builds go through (.ci/run); --package dpkg-dev and file, which cpack's DEB generator runs, and
# leaves the other drivers out: the package runs on the system's (scripts/package.sh).
# --upgrade first refreshes apt's lists and brings every package of the list that is installed
# in another version to the one Debian serves now, one line each: what a fresh machine would
# install today, which CI tests (.ci/run; docs/drivers.md, "What a fresh machine gets").
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake ninja-build g++ pkg-config git
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  glslang-tools spirv-tools libglm-dev libbenchmark-dev libgtest-dev libgmock-dev
  libcli11-dev nlohmann-json3-dev libstb-dev glslang-dev libtomlplusplus-dev libssl-dev libeigen3-dev
  python3-matplotlib python3-numpy python3-scipy
  python3-pytest python3-venv python3-pip python3-setuptools
  valgrind)
lint=0
drivers=1
upgrade=0
for option in "$@"; do
  case "$option" in
    --lint)
      lint=1
      packages+=(clang-format clang-tidy black flake8 ccache)
      # A node of the system's own (here NodeSource's, which brings npm) is kept.
      command -v npm >/dev/null || packages+=(nodejs npm)
      ;;
    --package) packages+=(dpkg-dev file); drivers=0 ;;
    --upgrade) upgrade=1 ;;
    *)
      echo "setup: unknown argument '$option' (the options are --lint, --package and --upgrade)" >&2
      exit 2
      ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

as_root() {
  if [ "$(id -u)" = 0 ]; then "$@"
  elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then sudo "$@"
  else
    echo "setup: not root and no sudo: run '$*' as root, then retry" >&2
    exit 1
  fi
}

# The installed packages of the list whose version is not the one apt serves now.
outdated() {
  local p installed candidate
  for p in "${packages[@]}"; do
    installed=$(dpkg-query -W -f='${Version}' "$p" 2>/dev/null) || continue
    [ -n "$installed" ] || continue
    candidate=$(apt-cache policy "$p" 2>/dev/null | awk '$1 == "Candidate:" {print $2}')
    if [ -n "$candidate" ] && [ "$candidate" != "(none)" ] && [ "$candidate" != "$installed" ]; then
      echo "$p $installed $candidate"
    fi
  done
}

updated=0
if [ ${#missing[@]} -gt 0 ] || [ "$upgrade" = 1 ]; then
  as_root apt-get update -qq
  updated=1
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
mapfile -t stale < <(outdated)
if [ ${#stale[@]} -gt 0 ]; then
  if [ "$upgrade" = 1 ]; then
    for line in "${stale[@]}"; do
      read -r p installed candidate <<<"$line"
      echo "setup: $p $installed installed, $candidate served: upgrading" >&2
    done
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      --only-upgrade "${stale[@]%% *}" >/dev/null
  else
    for line in "${stale[@]}"; do
      read -r p installed candidate <<<"$line"
      echo "setup: $p $installed installed, $candidate served (--upgrade takes it)" >&2
    done
  fi
fi

# actionlint, compiled to WebAssembly (scripts/actionlint.cjs runs it): the version is pinned so
# that a check passes or fails the same on every machine.
actionlint_version=2.0.6
if [ "$lint" = 1 ] && ! grep -qs "\"version\": \"$actionlint_version\"" \
    .deps/npm/node_modules/actionlint/package.json; then
  mkdir -p .deps/npm
  npm install --prefix .deps/npm --no-audit --no-fund --silent "actionlint@$actionlint_version"
fi
[ "$drivers" = 1 ] || exit 0

# The URI this system's apt sources fetch Debian's bookworm suite from: the other suites come
# from the same mirror, whichever it is.
debian_uri() {
  apt-cache policy 2>/dev/null | awk '$3 == "bookworm/main" {print $2; exit}'
}
if [ -z "$(debian_uri)" ] && [ "$updated" = 0 ]; then as_root apt-get update -qq; fi
uri=$(debian_uri)
if [ -z "$uri" ]; then
  echo "setup: the system's apt sources have no bookworm suite to take a mirror from" >&2
  exit 1
fi

# The other Vulkan implementations, beside the system's Mesa 22.3.6: each unpacked into
# .deps/<name>/root with its own ICD manifest, all listed in .deps/drivers.json, which rotbench reads
# (src/vk/drivers.cpp). Nothing is installed: the .debs come from a private apt state whose sources
# line reuses the system's URI, and are unpacked with dpkg-deb -x. A driver built against a newer C
# library than bookworm's also brings its dependency closure, and runs in a process of its own
# under the dynamic loader of that closure (ld-linux-x86-64.so.2 --library-path ...). One that
# cannot be fetched is named in one line, and the others are still set up.
fetched=()
fetch() {  # DIR "SUITES" PACKAGE[=VERSION] CLOSURE(0|1); SUITES "system": the system's sources
  local dir=$1 suites=$2 package=$3 closure=$4
  [ -f "$dir/.complete" ] && return 0
  local state
  state=$(mktemp -d)
  mkdir -p "$state/lists/partial" "$state/debs"
  local opts=()
  if [ "$suites" != system ]; then
    for suite in $suites; do echo "deb $uri $suite main"; done > "$state/sources.list"
    # The last suite is preferred (a backport over its release), for the closure too.
    opts=(-o "Dir::Etc::SourceList=$state/sources.list" -o Dir::Etc::SourceParts=/dev/null
          -o "Dir::State::Lists=$state/lists" -o Debug::NoLocking=1
          -o "APT::Default-Release=${suites##* }")
    if ! apt-get "${opts[@]}" update -qq 2>"$state/err"; then
      echo "setup: $dir: cannot read the suites $suites: $(tail -n 1 "$state/err")" >&2
      rm -rf "$state"; return 1
    fi
  fi
  local names=("$package")
  if [ "$closure" = 1 ]; then
    mapfile -t names < <(apt-cache "${opts[@]}" depends --recurse --no-recommends --no-suggests \
      --no-conflicts --no-breaks --no-replaces --no-enhances "${package%%=*}" |
      grep -v '^[ <]' | sort -u | sed "s/^${package%%=*}\$/$package/")
  fi
  if ! (cd "$state/debs" && apt-get "${opts[@]}" download -qq "${names[@]}") 2>"$state/err"; then
    echo "setup: $dir: cannot download $package: $(tail -n 1 "$state/err")" >&2
    rm -rf "$state"; return 1
  fi
  rm -rf "$dir" && mkdir -p "$dir/root"
  for deb in "$state"/debs/*.deb; do dpkg-deb -x "$deb" "$dir/root"; done
  dpkg-deb -f "$state/debs/${package%%=*}_"*.deb Version > "$dir/version"
  rm -rf "$state"
  touch "$dir/.complete"
  fetched+=("$dir")
}
start=$SECONDS
fetch .deps/mesa-25.0.7 "bookworm-backports" "mesa-vulkan-drivers=25.0.7-2~bpo12+1" 0 || true
fetch .deps/mesa-26.1.6 "trixie trixie-backports" "mesa-vulkan-drivers=26.1.6-1~bpo13+1" 1 || true
fetch .deps/mesa-26.2.6 "sid" "mesa-vulkan-drivers=26.2.6-1" 1 || true
# SwiftShader, Google's CPU Vulkan implementation, as Debian's Chromium ships it.
fetch .deps/swiftshader system chromium-common 0 || true
/usr/bin/python3 scripts/drivers.py .deps
[ ${#fetched[@]} -gt 0 ] && echo "setup: fetched ${fetched[*]} in $((SECONDS - start)) s" >&2
exit 0
