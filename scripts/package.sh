#!/usr/bin/env bash
# The Debian package (docs/install.md): builds the release preset and runs cpack's DEB generator
# on it (cmake/Install.cmake declares the package), writing build/package/rotbench_<version>_<arch>.deb.
#
# --check then installs it as a user would, `dpkg -i` and `apt-get -f install` for its Depends,
# and runs what it installed, from PATH, in an empty folder, with no driver list: `rotbench
# --version`, `rotbench devices`, `rotbench run --quick` on the system's lavapipe with the
# validation layer on (its JSON must name the package's version and that lavapipe), and
# tests/consumer/ against /usr. It then removes the package and whatever apt-get installed for
# it, so that the installed packages are as they were. --check needs root, and refuses to run
# where a rotbench package is installed already.
set -euo pipefail
cd "$(dirname "$0")/.."
check=0
case "${1:-}" in
  "") ;;
  --check) check=1 ;;
  *) echo "package: unknown argument '$1' (the one option is --check)" >&2; exit 2 ;;
esac
installed() { dpkg-query -W -f='${Status} ${Package}\n' | awk '$3 == "installed" {print $4}' | sort; }
if [ "$check" = 1 ]; then
  if [ "$(id -u)" != 0 ]; then
    echo "package: --check installs the package: run it as root" >&2
    exit 2
  fi
  if installed | grep -qx rotbench; then
    echo "package: a rotbench package is installed already (dpkg -r rotbench first)" >&2
    exit 2
  fi
fi
bash scripts/setup.sh --package
cmake --preset release >/dev/null
cmake --build --preset release
rm -rf build/package
cpack --config build/release/CPackConfig.cmake -B "$PWD/build/package" >/dev/null
deb=$(echo build/package/rotbench_*.deb)
echo "package: $deb"
dpkg-deb -f "$deb" Package Version Architecture Depends Recommends
[ "$check" = 1 ] || exit 0

work=$(mktemp -d)
installed > "$work/before"
cleanup() {
  dpkg -r rotbench >/dev/null || true
  mapfile -t added < <(installed | comm -13 "$work/before" -)
  if [ ${#added[@]} -gt 0 ]; then
    echo "package: removing what apt-get installed for it: ${added[*]}" >&2
    apt-get purge -y -qq "${added[@]}" >/dev/null
  fi
  rm -rf "$work"
}
trap cleanup EXIT
# dpkg -i stops at Depends it does not find; apt-get -f install brings them and configures it.
dpkg -i "$deb" >/dev/null 2>&1 || true
DEBIAN_FRONTEND=noninteractive apt-get -f install -y -qq >/dev/null
version=$(dpkg-deb -f "$deb" Version)
mesa=$(dpkg-query -W -f='${Version}' mesa-vulkan-drivers)
source=$PWD
(
  cd "$work"
  unset ROTBENCH_DRIVERS VK_DRIVER_FILES VK_ICD_FILENAMES VK_ADD_DRIVER_FILES
  export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
  [ "$(command -v rotbench)" = /usr/bin/rotbench ] || { echo "package: rotbench on PATH is not /usr/bin/rotbench" >&2; exit 1; }
  rotbench --version
  rotbench devices
  rotbench run --quick --validation --json quick.json
  /usr/bin/python3 - quick.json "$version" "${mesa%%-*}" <<'PY'
import json, sys
context = json.load(open(sys.argv[1]))["context"]
assert context["rotbench_version"] == sys.argv[2], context["rotbench_version"]
# "Mesa 22.3.6 (LLVM 15.0.6)": the system's lavapipe, not another driver's.
assert context["rotbench_driver_info"].split(" (")[0] == "Mesa " + sys.argv[3], context
print(f"package: the run's context: rotbench {context['rotbench_version']} on {context['rotbench_device']}")
PY
  cmake -S "$source/tests/consumer" -B consumer -G Ninja >/dev/null
  cmake --build consumer >/dev/null
  consumer/rotbench_consumer /usr/share/doc/rotbench
)
echo "package: $deb installed, ran, and is removed again"
