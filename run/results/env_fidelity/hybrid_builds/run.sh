#!/bin/bash
# The hybrid-arm suites (test_env_hybrid_arm, _p1.._p4) in one build: release (build/release),
# avx2 (-O3 -march=haswell) or sanitizer (make sanitize's flags). Builds only util, env and the
# five suites (not the whole program their CMake targets depend on), runs them from the repo root
# and keeps their per-task lines in run/results/env_fidelity/hybrid_builds/<build>.txt.
# usage: bash run/results/env_fidelity/hybrid_builds/run.sh release|avx2|sanitizer
set -euo pipefail
build=${1:?usage: run.sh release|avx2|sanitizer}
cd "$(dirname "$0")/../../../.."
# the sanitizer flags are the Makefile's own (its SAN_FLAGS, as `make sanitize` uses them)
san=$(make -s --no-print-directory --eval 'print-san-flags: ; @echo $(SAN_FLAGS)' print-san-flags)
# configure the build folder
case $build in
  release) dir=build/release; cmake -S . -B $dir -DCMAKE_BUILD_TYPE=Release > /dev/null ;;
  avx2) dir=build/avx2
    cmake -S . -B $dir -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O3 -march=haswell" > /dev/null ;;
  sanitizer) dir=build/asan
    cmake -S . -B $dir -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$san" \
      -DCMAKE_EXE_LINKER_FLAGS="$san" > /dev/null ;;
  *) echo "run.sh: unknown build '$build' (release, avx2 or sanitizer)" >&2; exit 2 ;;
esac
suites="test_env_hybrid_arm test_env_hybrid_arm_p1 test_env_hybrid_arm_p2 test_env_hybrid_arm_p3
        test_env_hybrid_arm_p4"
# the libraries, then each suite's object and link line as CMake wrote them
cmake --build $dir --target paco_env paco_doctest_main -j "$(nproc)"
for t in $suites; do
  (cd $dir && make -s -f CMakeFiles/$t.dir/build.make CMakeFiles/$t.dir/test/$t.cpp.o &&
     bash -c "$(cat CMakeFiles/$t.dir/link.txt)")
done
# run them; keep the per-task lines and each suite's exit status and seconds
out=run/results/env_fidelity/hybrid_builds/$build.txt
: > "$out"
for t in $suites; do
  start=$(date +%s); rc=0
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    $dir/$t > "$out.log" 2>&1 || rc=$?
  grep '^hybrid' "$out.log" >> "$out" || true
  echo "suite $t rc $rc $(( $(date +%s) - start )) s" >> "$out"
  rm -f "$out.log"
done
cat "$out"
