#!/usr/bin/env bash
# Installs what rotbench needs on Debian 12, idempotently: Debian packages (skipped when
# present), and Mesa 25.0.7's lavapipe from bookworm-backports unpacked into .deps/ beside the
# system's Mesa 22.3.6, with its own ICD manifest (src/vk/context.cpp adds it to the loader).
# --lint also installs clang-format, clang-tidy, black and flake8 (scripts/lint.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake ninja-build g++ pkg-config git
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  glslang-tools spirv-tools libglm-dev libbenchmark-dev libgtest-dev libgmock-dev
  libcli11-dev nlohmann-json3-dev libstb-dev python3-matplotlib python3-numpy python3-scipy
  valgrind)
case "${1:-}" in
  "") ;;
  --lint) packages+=(clang-format clang-tidy black flake8) ;;
  *) echo "setup: unknown argument '$1' (the one option is --lint)" >&2; exit 2 ;;
esac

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

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  as_root apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The URI this system's apt sources fetch Debian's bookworm suite from: the other suites come
# from the same mirror, whichever it is.
debian_uri() {
  apt-cache policy 2>/dev/null | awk '$3 == "bookworm/main" {print $2; exit}'
}
if [ -z "$(debian_uri)" ]; then as_root apt-get update -qq; fi
uri=$(debian_uri)
if [ -z "$uri" ]; then
  echo "setup: the system's apt sources have no bookworm suite to take a mirror from" >&2
  exit 1
fi

# The second lavapipe: downloaded as a .deb with a private apt state (the system's sources are
# not changed), unpacked with dpkg -x into .deps/, never installed.
mesa_version=25.0.7-2~bpo12+1
mesa_dir=.deps/mesa-25.0.7
if [ ! -f "$mesa_dir/icd.json" ]; then
  state=$(mktemp -d)
  trap 'rm -rf "$state"' EXIT
  mkdir -p "$state/lists/partial" "$mesa_dir"
  echo "deb $uri bookworm-backports main" > "$state/sources.list"
  apt_opts=(-o "Dir::Etc::SourceList=$state/sources.list" -o Dir::Etc::SourceParts=/dev/null
            -o "Dir::State::Lists=$state/lists" -o Debug::NoLocking=1)
  if apt-get "${apt_opts[@]}" update -qq 2>/dev/null &&
     (cd "$state" && apt-get "${apt_opts[@]}" download -qq "mesa-vulkan-drivers=$mesa_version" 2>/dev/null); then
    dpkg -x "$state"/mesa-vulkan-drivers_*.deb "$mesa_dir/root"
    lib="$PWD/$mesa_dir/root/usr/lib/x86_64-linux-gnu/libvulkan_lvp.so"
    api=$(sed -n 's/.*"api_version": *"\([^"]*\)".*/\1/p' "$mesa_dir/root/usr/share/vulkan/icd.d/lvp_icd.json")
    printf '{\n  "file_format_version": "1.0.0",\n  "ICD": {"library_path": "%s", "api_version": "%s"}\n}\n' \
      "$lib" "$api" > "$mesa_dir/icd.json.tmp"
    mv "$mesa_dir/icd.json.tmp" "$mesa_dir/icd.json"
    echo "setup: Mesa $mesa_version lavapipe in $mesa_dir" >&2
  else
    echo "setup: bookworm-backports unreachable; only the system lavapipe (Mesa 22.3.6) is available" >&2
  fi
fi
