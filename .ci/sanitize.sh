#!/bin/bash
# Sanitizer stage of CI: sanitize.sh SOURCE_DIR BUILD_DIR
#   1. ASan + UBSan (-DSOFTAO_SANITIZE=address,undefined): every target, the whole ctest suite.
#   2. TSan (-DSOFTAO_SANITIZE=thread, Embree off: its TBB threads are not instrumented): the
#      tests labelled "threads".
# Both builds leave out the largest-image cases (SOFTAO_SKIP_LARGE_TESTS), which the Release
# build runs. Budgets on 2 cores: ASan+UBSan <= 20 min, TSan <= 10 min (build + tests); ctest's
# own timeout stops a hung test. Prints the time of every stage; exits non-zero on any failure.
set -euo pipefail
source_dir=$(cd "${1:?usage: sanitize.sh SOURCE_DIR BUILD_DIR}" && pwd)
build_root=${2:?usage: sanitize.sh SOURCE_DIR BUILD_DIR}
jobs=${SOFTAO_CI_JOBS:-2}
mkdir -p "$build_root"
build_root=$(cd "$build_root" && pwd)

stage() {  # stage NAME COMMAND...: runs it, prints its wall time, stops the script on failure
  local name=$1
  shift
  local start=$SECONDS
  echo "=== sanitize: $name"
  if "$@"; then
    echo "=== sanitize: $name: ok in $((SECONDS - start)) s"
  else
    local status=$?
    echo "=== sanitize: $name: FAILED (exit $status) after $((SECONDS - start)) s"
    exit "$status"
  fi
}

common=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DSOFTAO_SKIP_LARGE_TESTS=ON -DSOFTAO_BUILD_BENCHMARKS=OFF
        -DSOFTAO_WITH_SDL2=OFF -DSOFTAO_BUILD_TESTS=ON)

# Any report is fatal (SoftaoSanitizers.cmake also compiles with -fno-sanitize-recover=all).
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}

# --- ASan + UBSan: everything --------------------------------------------------------------
asan="$build_root/asan"
stage "asan+ubsan configure" cmake -S "$source_dir" -B "$asan" "${common[@]}" -DSOFTAO_SANITIZE=address,undefined
stage "asan+ubsan build" cmake --build "$asan" -j "$jobs"
stage "asan+ubsan ctest (all tests)" ctest --test-dir "$asan" -j "$jobs" --output-on-failure --timeout 900

# --- TSan: the multithreaded tests ------------------------------------------------------------
tsan="$build_root/tsan"
stage "tsan configure" cmake -S "$source_dir" -B "$tsan" "${common[@]}" -DSOFTAO_SANITIZE=thread -DSOFTAO_WITH_EMBREE=OFF
# Only the executables of the tests labelled "threads" (ctest names them after their targets).
mapfile -t thread_tests < <(ctest --test-dir "$tsan" -N -L threads | sed -n 's/^ *Test *#[0-9]*: *//p')
if [ "${#thread_tests[@]}" -eq 0 ]; then
  echo "=== sanitize: no tests labelled 'threads'"
  exit 1
fi
echo "=== sanitize: TSan tests: ${thread_tests[*]}"
stage "tsan build" cmake --build "$tsan" -j "$jobs" --target "${thread_tests[@]}"
# TSan maps its shadow at fixed addresses; without ASLR it never collides with a randomised
# mapping (old TSan runtimes fail with "unexpected memory mapping" on high-entropy kernels).
run_tsan=(ctest --test-dir "$tsan" -j "$jobs" -L threads --output-on-failure --timeout 600)
if setarch "$(uname -m)" -R true 2>/dev/null; then run_tsan=(setarch "$(uname -m)" -R "${run_tsan[@]}"); fi
stage "tsan ctest (label threads)" "${run_tsan[@]}"
echo "=== sanitize: all stages passed in $SECONDS s"
