#!/usr/bin/env bash
# One-stop set-up for PERI-SHPB: system packages, LAMMPS 4Feb2025 (built once into a cache
# outside the clone), then the plugin itself. Every step is skipped when already done, so
# `make run` and `make test` can call this unconditionally.
#
# Environment:
#   PERI_SHPB_CACHE     cache root (default: ${XDG_CACHE_HOME:-$HOME/.cache}/peri-shpb)
#   LAMMPS_SOURCE_DIR   use this LAMMPS source tree instead of the Debian tarball
#   LAMMPS_BUILD_DIR    use this already-built LAMMPS (its lmp executable)
#   JOBS                parallel build jobs (default: nproc)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cache="${PERI_SHPB_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/peri-shpb}"
jobs="${JOBS:-$(nproc)}"
tarball="lammps_20250204+dfsg.1.orig.tar.xz"
sha256="3671165bd52fad36734e0a9136c5bc5ecb225e03988f8c89aa13366a8b53b1c7"
pool_path="pool/main/l/lammps"

say() { printf '[setup] %s\n' "$*"; }

# ---------------------------------------------------------------- system packages
need_pkgs=(cmake ninja-build g++ make libopenmpi-dev openmpi-bin libfftw3-dev libpng-dev
  libjpeg-dev libgtest-dev python3-numpy python3-scipy python3-matplotlib python3-pytest
  python3-pip python3-setuptools python3-wheel python3-sklearn
  xz-utils curl)
missing=()
for p in "${need_pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  say "installing missing system packages: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi

# ---------------------------------------------------------------- LAMMPS
# The mirror is whatever apt is configured with; nothing is hard-wired here.
apt_mirrors() {
  {
    grep -hE '^\s*deb\s' /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null |
      grep -v security | sed -E 's/^\s*deb\s+(\[[^]]*\]\s+)?//' | awk '{print $1}'
    for f in /etc/apt/sources.list.d/*.sources; do
      [ -f "$f" ] || continue
      grep -hE '^\s*URIs:' "$f" | sed -E 's/^\s*URIs:\s*//' | tr ' ' '\n'
    done
  } | grep -v -- '-security' | grep -E '^(https?|file)://' | awk '!seen[$0]++'
}

fetch_lammps_source() {
  local dest="$1" dl="$cache/downloads/$tarball"
  mkdir -p "$cache/downloads"
  if [ ! -f "$dl" ] || ! echo "$sha256  $dl" | sha256sum -c --quiet - 2>/dev/null; then
    rm -f "$dl"
    local ok=0
    for m in $(apt_mirrors); do
      say "fetching $tarball from apt's configured mirror"
      if curl -fsSL --retry 3 -o "$dl.part" "${m%/}/$pool_path/$tarball"; then
        mv "$dl.part" "$dl"
        ok=1
        break
      fi
    done
    [ "$ok" = 1 ] || { say "ERROR: could not fetch $tarball from any apt mirror"; exit 1; }
  fi
  echo "$sha256  $dl" | sha256sum -c --quiet - || { say "ERROR: sha256 mismatch for $dl"; exit 1; }
  say "sha256 of $tarball verified"
  rm -rf "$dest.tmp" && mkdir -p "$dest.tmp"
  tar -xJf "$dl" -C "$dest.tmp" --strip-components=1
  mv "$dest.tmp" "$dest"
}

if [ -n "${LAMMPS_BUILD_DIR:-}" ]; then
  lmp_build="$LAMMPS_BUILD_DIR"
  lmp_src="${LAMMPS_SOURCE_DIR:?LAMMPS_SOURCE_DIR is needed together with LAMMPS_BUILD_DIR}"
else
  if [ -n "${LAMMPS_SOURCE_DIR:-}" ]; then
    lmp_src="$LAMMPS_SOURCE_DIR"
    lmp_build="$cache/lammps-build-$(echo "$lmp_src" | sha256sum | cut -c1-12)"
  else
    lmp_src="$cache/lammps-20250204"
    lmp_build="$cache/lammps-20250204-build"
    [ -f "$lmp_src/cmake/CMakeLists.txt" ] || fetch_lammps_source "$lmp_src"
  fi
  if [ ! -f "$lmp_build/.peri-shpb-built" ]; then
    say "configuring LAMMPS in $lmp_build (PERI, PLUGIN, MPI, shared library, PNG/JPEG, FFTW3)"
    cmake -S "$lmp_src/cmake" -B "$lmp_build" -G Ninja \
      -DCMAKE_BUILD_TYPE=Release \
      -DBUILD_MPI=on -DBUILD_OMP=off -DBUILD_SHARED_LIBS=on -DLAMMPS_EXCEPTIONS=on \
      -DPKG_PERI=on -DPKG_PLUGIN=on -DPKG_EXTRA-FIX=on -DPKG_MOLECULE=off \
      -DWITH_PNG=on -DWITH_JPEG=on -DWITH_GZIP=on -DWITH_FFMPEG=off \
      -DFFT=FFTW3 -DCMAKE_INSTALL_PREFIX="$lmp_build/install" >"$cache/lammps-configure.log" 2>&1 ||
      { tail -30 "$cache/lammps-configure.log"; exit 1; }
    say "building LAMMPS with $jobs jobs (about 5 minutes on 2 cores; log: $cache/lammps-build.log)"
    cmake --build "$lmp_build" -j "$jobs" >"$cache/lammps-build.log" 2>&1 ||
      { tail -30 "$cache/lammps-build.log"; exit 1; }
    touch "$lmp_build/.peri-shpb-built"
  fi
fi

# ---------------------------------------------------------------- the plugin
plugin_build="$here/build"
# configure every time: cheap, and it picks up new test files
mkdir -p "$plugin_build"
say "configuring PERI-SHPB against $lmp_src"
cmake -S "$here" -B "$plugin_build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DLAMMPS_SOURCE_DIR="$lmp_src/src" -DLAMMPS_BUILD_DIR="$lmp_build" >"$plugin_build/setup-configure.log" 2>&1 ||
  { cat "$plugin_build/setup-configure.log"; exit 1; }
say "building PERI-SHPB"
cmake --build "$plugin_build" -j "$jobs" >"$plugin_build/setup-build.log" 2>&1 ||
  { grep -E "error|Error" -A3 "$plugin_build/setup-build.log" | head -40; say "ERROR: plugin build failed"; exit 1; }
test -f "$plugin_build/plugins/perishpbplugin.so" || { say "ERROR: plugin build failed"; exit 1; }
say "ready: bin/lmp runs LAMMPS with the PERI-SHPB plugin loaded"
