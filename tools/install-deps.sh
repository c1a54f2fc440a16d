#!/usr/bin/env bash
# Installs every Debian package that Strata's build, tests and cross build need.
# Idempotent: apt-get skips what is already installed. Only Debian's own archive is used.
#   tools/install-deps.sh            native build + tests
#   tools/install-deps.sh --cross    also the aarch64 cross toolchain, arm64 libraries and qemu-user
set -euo pipefail

want_cross=0
for arg in "$@"; do
  case "$arg" in
    --cross) want_cross=1 ;;
    -h|--help) sed -n '2,6p' "$0"; exit 0 ;;
    *) echo "install-deps: unknown option '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)

native_packages=(
  build-essential cmake ninja-build ccache pkg-config git file dpkg-dev
  clang libclang-rt-14-dev         # libFuzzer targets and the sanitizer runtimes
  libgtest-dev libgmock-dev libbenchmark-dev
  libboost-dev                     # boost::lockfree::spsc_queue, the queue benchmark's baseline
  libyaml-cpp-dev                  # stratad configuration
  libgpiod-dev libusb-1.0-0-dev libhidapi-dev
  libeigen3-dev libgeographiclib-dev  # estimator: fixed-size linear algebra, ENU/UTM/WGS84
  libzstd-dev liblz4-dev           # MCAP chunk compression
  libisal-dev                      # fast CRC-32 of MCAP chunks (optional at build time)
  libopencv-dev                    # estimator stereo front end: SIFT/ORB/AKAZE, stereoRectify, PNG (optional at build time)
  libceres-dev                     # survey bundle adjustment (optional at build time)
  libexiv2-dev                     # estimator survey input: EXIF/XMP tags of geotagged JPEGs (optional at build time, with OpenCV)
  libgdal-dev libsqlite3-dev       # map exports: GeoTIFF/COG and PNG web tiles (GDAL), MBTiles (SQLite)
  gdal-bin python3-gdal            # tests: gdalinfo and the COG validator check every GeoTIFF export
)
cross_packages=(
  crossbuild-essential-arm64 qemu-user
  libgtest-dev:arm64 libgmock-dev:arm64
  libyaml-cpp0.7:arm64             # runtime only: libyaml-cpp-dev is not co-installable across architectures
  libgpiod-dev:arm64 libusb-1.0-0-dev:arm64 libhidapi-dev:arm64
  libzstd-dev:arm64 liblz4-dev:arm64
  libgeographiclib23:arm64         # runtime only, as yaml-cpp: the -dev package is single-architecture
)

export DEBIAN_FRONTEND=noninteractive

missing_from() {
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || printf '%s\n' "$p"
  done
}

updated=0
install_set() {
  local -a missing
  mapfile -t missing < <(missing_from "$@")
  [ ${#missing[@]} -gt 0 ] || return 0
  echo "install-deps: installing ${missing[*]}"
  if [ "$updated" -eq 0 ]; then "${sudo_cmd[@]}" apt-get update -qq; updated=1; fi
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

install_set "${native_packages[@]}"
# The log tests read Strata's files with independent npm readers; any Node.js >= 18 will do.
command -v npm >/dev/null 2>&1 || install_set nodejs npm
repo_root="$(cd "$(dirname "$0")/.." && pwd)"
for js_dir in tests/js tests/estimator/mavlink/js; do
  # Exact versions from the committed lock files; node_modules stay out of git.
  npm ci --prefix "$repo_root/$js_dir" --no-audit --no-fund --loglevel=error
done
if [ "$want_cross" -eq 1 ]; then
  if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    "${sudo_cmd[@]}" dpkg --add-architecture arm64
    updated=0
  fi
  # A separate transaction: arm64 libraries must match the native versions installed just above.
  install_set "${cross_packages[@]}"
fi
echo "install-deps: done"
