#!/usr/bin/env bash
# clang-format on the changed lines (issue 47, item 6): every C++ line changed or added since the
# commit in .clang-format-base (the one this check landed after) is as .clang-format lays it out.
# Lines older than that are left as they are, so that no change reformats what it did not touch.
#   format_check.sh ROOT         the check (exit 1 with clang-format's diff when a line is off;
#                                exit 77, skipped, where ROOT is no git checkout holding the base)
#   format_check.sh --self-test  the check refuses a misformatted line and passes a formatted one
set -euo pipefail

check() {
  local root="$1" base
  base="$(tr -d ' \n' < "$root/.clang-format-base")"
  if ! git -C "$root" rev-parse --git-dir > /dev/null 2>&1 || ! git -C "$root" cat-file -e "$base^{commit}" 2> /dev/null; then
    echo "format_check: $root is no git checkout holding the base commit $base (.clang-format-base): nothing to compare"
    return 77
  fi
  local out
  out="$(cd "$root" && git clang-format --diff --extensions h,cpp "$base" -- sim analysis render tests 2>&1)"
  case "$out" in
  "no modified files to format" | "clang-format did not modify any files")
    echo "format_check: every C++ line changed since ${base:0:12} is as .clang-format lays it out"
    return 0 ;;
  esac
  echo "$out"
  echo "format_check: lines changed since ${base:0:12} are not as .clang-format lays them out (above: clang-format's layout;" \
       "'git clang-format $base' applies it)"
  return 1
}

self_test() {
  local d
  d="$(mktemp -d)"
  trap 'rm -rf "$d"' RETURN
  git -C "$d" init -q
  cp "$(dirname "$0")/../../.clang-format" "$d/"
  mkdir -p "$d/sim"
  printf 'int   old(int a){return a;}\n' > "$d/sim/a.cpp"
  git -C "$d" add . && git -C "$d" -c user.email=t@t -c user.name=t commit -qm base
  git -C "$d" rev-parse HEAD > "$d/.clang-format-base"
  printf 'int   old(int a){return a;}\nint added(int b) {\n  return b;\n}\n' > "$d/sim/a.cpp"
  git -C "$d" -c user.email=t@t -c user.name=t commit -qam formatted
  check "$d" > /dev/null || { echo "self-test: a formatted added line (beside an old misformatted one) was refused"; return 1; }
  printf 'int   old(int a){return a;}\nint added(int b) {\n  return b;\n}\nint   bad(int c){return c;}\n' > "$d/sim/a.cpp"
  git -C "$d" -c user.email=t@t -c user.name=t commit -qam misformatted
  if check "$d" > /dev/null; then echo "self-test: a misformatted added line was passed"; return 1; fi
  echo "self-test: the check passes formatted changes and refuses a misformatted one"
}

if [ "${1:-}" = "--self-test" ]; then self_test; else check "$1"; fi
