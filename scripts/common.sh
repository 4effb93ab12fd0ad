# Shared by run.sh, test.sh, bench.sh and fuzz.sh: install what is missing, configure, build.
# shellcheck shell=bash
set -euo pipefail

ALLANITE_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ALLANITE_BUILD="${ALLANITE_BUILD:-$ALLANITE_ROOT/build}"

ALLANITE_PACKAGES=(
  build-essential cmake pkg-config
  qt6-base-dev qt6-tools-dev qt6-tools-dev-tools qt6-l10n-tools qt6-svg-dev qt6-translations-l10n
  libqcustomplot-dev libeigen3-dev libboost-math-dev libgtest-dev libgmock-dev libfftw3-dev zlib1g-dev
  fonts-dejavu-core locales xvfb xauth poppler-utils
  libsqlite3-dev libzstd-dev liblz4-dev libbz2-dev libhdf5-dev libmatio-dev
  python3-rosbag python3-sensor-msgs python3-geometry-msgs python3-h5py python3-scipy python3-numpy
)

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

install_missing() {
  local missing=()
  local p
  for p in "${ALLANITE_PACKAGES[@]}" "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "allanite: installing ${missing[*]}"
    as_root apt-get update -qq
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
  # The suite checks that results do not depend on the process locale.
  if ! locale -a 2>/dev/null | grep -qi '^de_DE\.utf-\?8$'; then
    echo "allanite: generating the de_DE.UTF-8 locale"
    as_root sed -i 's/^# *\(de_DE.UTF-8 UTF-8\)/\1/' /etc/locale.gen
    grep -q '^de_DE.UTF-8 UTF-8' /etc/locale.gen || echo 'de_DE.UTF-8 UTF-8' | as_root tee -a /etc/locale.gen >/dev/null
    as_root locale-gen >/dev/null
  fi
}

configure_and_build() {
  local type="${1:-Release}"
  shift || true
  if [ ! -f "$ALLANITE_BUILD/CMakeCache.txt" ]; then
    cmake -S "$ALLANITE_ROOT" -B "$ALLANITE_BUILD" -DCMAKE_BUILD_TYPE="$type" "$@"
  fi
  cmake --build "$ALLANITE_BUILD" --parallel "$(nproc)"
}
