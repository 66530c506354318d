#!/usr/bin/env bash
# Configures Kolsky with subsets of KOLSKY_MODULES (no build) and checks what
# each leaves out: a subset whose dependencies are listed configures with the
# scenes its modules allow; a module whose dependency is not listed is left out
# with one message naming it; an unknown module name is an error.
# Usage: module_subsets.sh SOURCE_DIR WORK_DIR
set -u
source_dir=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
failures=0

# configure NAME MODULES EXPECTED_RC PATTERN...: every PATTERN must occur in the output.
configure() {
  local name=$1 modules=$2 expected_rc=$3
  shift 3
  local log="$work/$name.log"
  cmake -S "$source_dir" -B "$work/$name" -DCMAKE_BUILD_TYPE=Release "-DKOLSKY_MODULES=$modules" >"$log" 2>&1
  local rc=$?
  if { [ "$expected_rc" -eq 0 ] && [ $rc -ne 0 ]; } || { [ "$expected_rc" -ne 0 ] && [ $rc -eq 0 ]; }; then
    echo "FAIL $name: cmake exited $rc (expected $( [ "$expected_rc" -eq 0 ] && echo 0 || echo non-zero )); see $log"
    failures=$((failures + 1))
    return
  fi
  local pattern
  for pattern in "$@"; do
    if ! grep -qE -- "$pattern" "$log"; then
      echo "FAIL $name: no line matching '$pattern' in $log"
      failures=$((failures + 1))
    fi
  done
  if [ "$expected_rc" -eq 0 ] && grep -q "CMake Error" "$log"; then
    echo "FAIL $name: CMake errors in $log"
    failures=$((failures + 1))
  fi
  echo "ok   $name ($modules)"
}

configure without-core "io;dem;fem;scenes" 0 \
  "Module dem left out: it needs module core \(add it to KOLSKY_MODULES\)" \
  "Module fem left out: it needs module core" \
  "Module scenes left out: it needs module core" \
  "Kolsky modules: io$"
configure dem-only "io;core;dem;analysis;scenes" 0 "Kolsky scenes: analyze_shpb;dem_lattice$" "Kolsky modules: io;core;dem;analysis;scenes$"
configure fem-only "io;core;fem;scenes" 0 "Kolsky scenes: bar_wave$"
configure coupling-without-fem "io;core;dem;coupling" 0 \
  "Module coupling left out: it needs module fem \(add it to KOLSKY_MODULES\)"
configure unknown-module "io;core;foo" 1 "KOLSKY_MODULES names 'foo', which is not a module"

if [ $failures -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "all module subsets configure as expected"
