#!/usr/bin/env bash
# The Debian package (packaging/CMakeLists.txt) as a user meets it, from a build's CPack config:
# built, extracted into an empty root (dpkg-deb -x), and from that root alone (no build tree on
# any path, no user site-packages): the three programs' --version and --help, a 0.05 s demo run,
# an analysis, a render and `import tumble`; every man page renders (man -l) and names every
# option its program's --help prints; lintian reports no error.
#   tests/scripts/package_check.sh BUILD_DIR
set -euo pipefail
BUILD=$(cd "$1" && pwd)
T=$(mktemp -d "${TMPDIR:-/tmp}/tumble-package.XXXXXX")
trap 'rm -rf "$T"' EXIT
fail() { echo "package_check: $*" >&2; exit 1; }

cpack -G DEB --config "$BUILD/CPackConfig.cmake" -B "$T/pkg" > "$T/cpack.log" 2>&1 || { cat "$T/cpack.log"; fail "cpack failed"; }
deb=$(ls "$T"/pkg/tumble_*_amd64.deb) || fail "no tumble_<version>_amd64.deb"
version=$(dpkg-deb -f "$deb" Version)
echo "package: $(basename "$deb"), $(du -k "$deb" | cut -f1) kB, Depends: $(dpkg-deb -f "$deb" Depends)"
mkdir "$T/root" "$T/run"
dpkg-deb -x "$deb" "$T/root"
R="$T/root"
for f in usr/bin/tumble-sim usr/bin/tumble-analyze usr/bin/tumble-render usr/share/tumble/cases/demo.toml \
         usr/share/man/man1/tumble-sim.1.gz usr/share/man/man5/tumble-case.5.gz usr/share/doc/tumble/copyright; do
  [ -e "$R/$f" ] || fail "the package has no /$f"
done
ls "$R"/usr/lib/python3/dist-packages/tumble*.so > /dev/null || fail "the package has no Python module in /usr/lib/python3/dist-packages"
# From the root alone: only the system's folders besides it on the paths, no user site-packages.
in_root() { env -i HOME="$T/run" PATH="$R/usr/bin:/usr/bin:/bin" PYTHONPATH="$R/usr/lib/python3/dist-packages" \
              PYTHONNOUSERSITE=1 LANG=C.UTF-8 "$@"; }
for p in tumble-sim tumble-analyze tumble-render; do
  out=$(in_root "$p" --version) || fail "$p --version failed"
  [[ "$out" == *"$version"* ]] || fail "$p --version says '$out', the package $version"
  in_root "$p" --help > "$T/$p.help" || fail "$p --help failed"
  man -l "$R/usr/share/man/man1/$p.1.gz" 2> "$T/man.err" | col -b > "$T/$p.man" || fail "man -l $p.1 failed"
  [ ! -s "$T/man.err" ] || { cat "$T/man.err"; fail "man -l $p.1 warned"; }
  for option in $(grep -oE -- '--[a-z][a-z0-9-]+' "$T/$p.help" | sort -u); do
    grep -qF -- "$option" "$T/$p.man" || fail "man page $p.1 lacks $option, which $p --help prints"
  done
done
man -l "$R/usr/share/man/man5/tumble-case.5.gz" 2> "$T/man.err" | col -b > "$T/case.man"
[ ! -s "$T/man.err" ] || { cat "$T/man.err"; fail "man -l tumble-case.5 warned"; }
grep -q "time.duration_s" "$T/case.man" || fail "tumble-case.5 lacks the key time.duration_s"
cd "$T/run"
in_root tumble-sim "$R/usr/share/tumble/cases/demo.toml" --out demo.h5 --duration 0.05 --threads 1 --quiet ||
  fail "the demo run failed"
in_root tumble-analyze demo.h5 --csv indices.csv --quiet || fail "the analysis failed"
grep -q "^log,frame,time_s" indices.csv || fail "the analysis wrote no index table"
in_root tumble-render demo.h5 --frame last --out frame.png --quiet || fail "the render failed"
[ -s frame.png ] || fail "the render wrote no image"
where=$(in_root /usr/bin/python3 -c "import tumble; t = tumble.open('demo.h5').indices(); assert len(t['time_s']) > 0; print(tumble.__file__)") ||
  fail "import tumble from the package failed"
[[ "$where" == "$R/"* ]] || fail "import tumble took $where, not the package's"
lintian --no-tag-display-limit "$deb" > "$T/lintian.log" 2>&1 || true
if grep -q "^E:" "$T/lintian.log"; then grep "^E:" "$T/lintian.log"; fail "lintian reports errors"; fi
echo "package_check: $(basename "$deb") works from an empty root; lintian: $(grep -c '^W:' "$T/lintian.log" || true) warnings, no error"
