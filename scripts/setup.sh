# Sourced by scripts/test, scripts/demo and scripts/bench: installs the Debian packages tumble
# needs when they are missing, then configures and builds (incrementally) in build/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TUMBLE_BUILD_DIR:-$ROOT/build}"

# Debian 12 packages. --no-install-recommends: libvtk9-dev's python3-vtk9 conflicts with
# python3-paraview, which recommendations would pull in (design.md, platform notes).
# ffmpeg: movies; libxdmf-dev: the XDMF 3 reader the sidecar is tested with; python3-h5py and
# python3-numpy: the Python example (docs/python.md); chromium: the run report's page test;
# libopenmpi-dev and openmpi-bin: the MPI build of tumble-sim and its tests (sim/parallel);
# snakemake: the campaigns (scripts/campaign); python3-matplotlib: the sweep's figure;
# pybind11-dev, python3-dev and python3-pytest: the Python module (analysis/python/) and its tests;
# clang-format and git: the suite checks the layout of changed C++ lines (tests/scripts/format_check.sh);
# mkdocs: the documentation site (scripts/site); python3-pandas: the tables' DataFrames (Table.to_pandas);
# help2man, man-db, dpkg-dev and lintian: the man pages and the Debian package (packaging/);
# jupyter-nbconvert and python3-ipykernel: the notebook tutorial (docs/tutorials/first-run.ipynb).
TUMBLE_PACKAGES=(cmake ninja-build g++ pkg-config libeigen3-dev libhdf5-dev libvtk9-dev
  libosmesa6-dev catch2 libtomlplusplus-dev libcli11-dev clang libclang-rt-14-dev
  ffmpeg libxdmf-dev python3-h5py python3-numpy chromium libopenmpi-dev openmpi-bin snakemake
  python3-matplotlib pybind11-dev python3-dev python3-pytest clang-format git mkdocs python3-pandas
  help2man man-db dpkg-dev lintian jupyter-nbconvert python3-ipykernel)

tumble_install_packages() {
  local missing=()
  for p in "${TUMBLE_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "tumble: installing Debian packages: ${missing[*]}"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "tumble: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -q
  "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
}

tumble_build() {
  if [ ! -f "$BUILD/build.ninja" ]; then
    cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
  fi
  cmake --build "$BUILD" --parallel "$(nproc)"
  tumble_python_path
}

# The Python module (build/python/tumble*.so) made importable by /usr/bin/python3 after the build,
# as an editable install does: a .pth file in the user's site-packages naming this build's folder
# (the last build set up wins; not a sanitized build). A file of that name that this script did
# not write is left alone.
# `sudo cmake --install build` installs the module itself instead.
tumble_python_path() {
  compgen -G "$BUILD/python/tumble*.so" > /dev/null || return 0
  grep -q -- "-fsanitize" "$BUILD/CMakeCache.txt" 2> /dev/null && return 0 # a sanitized module loads only under ASan
  local site pth tmp marker="# tumble: written by scripts/setup.sh for the module of the build below"
  site=$(/usr/bin/python3 -m site --user-site 2> /dev/null) || return 0
  pth="$site/tumble-build.pth"
  if [ -e "$pth" ] && [ "$(head -n 1 "$pth")" != "$marker" ]; then
    echo "tumble: $pth was not written by tumble: left as it is (PYTHONPATH=$BUILD/python for the module)" >&2
    return 0
  fi
  mkdir -p "$site"
  tmp=$(mktemp "$site/.tumble-build.pth.XXXXXX") || return 0
  printf '%s\n%s\n' "$marker" "$BUILD/python" > "$tmp" && chmod 644 "$tmp" && mv "$tmp" "$pth"
}
