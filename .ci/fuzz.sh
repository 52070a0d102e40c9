#!/bin/bash
# Fuzzing stage of CI: fuzz.sh SOURCE_DIR BUILD_DIR [SECONDS_PER_TARGET=60]
# Builds the libFuzzer targets (tests/fuzz, clang, -fsanitize=fuzzer,address,undefined with the
# libraries and tinygltf coverage-instrumented), makes the seed corpora (Debian's assimp glTF2
# models + generated files) and runs each fuzzer for SECONDS from them. Any crash, leak,
# sanitizer report, timeout (> 10 s per input) or out-of-memory (> 2 GiB) fails the stage; the
# input that did it is left in BUILD_DIR/fuzz-artifacts/. Budget: about 5 min on 2 cores with
# the default 60 s (3 targets).
set -euo pipefail
source_dir=$(cd "${1:?usage: fuzz.sh SOURCE_DIR BUILD_DIR [SECONDS]}" && pwd)
build_dir=${2:?usage: fuzz.sh SOURCE_DIR BUILD_DIR [SECONDS]}
seconds=${3:-60}
jobs=${SOFTAO_CI_JOBS:-2}
targets=(fuzz_gltf fuzz_pfm fuzz_cli)
mkdir -p "$build_dir"
build_dir=$(cd "$build_dir" && pwd)

stage() {  # stage NAME COMMAND...: runs it, prints its wall time, stops the script on failure
  local name=$1
  shift
  local start=$SECONDS
  echo "=== fuzz: $name"
  if "$@"; then
    echo "=== fuzz: $name: ok in $((SECONDS - start)) s"
  else
    local status=$?
    echo "=== fuzz: $name: FAILED (exit $status) after $((SECONDS - start)) s"
    exit "$status"
  fi
}

cc=${SOFTAO_FUZZ_CC:-clang}
cxx=${SOFTAO_FUZZ_CXX:-clang++}
stage "configure ($cxx)" cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" -DSOFTAO_FUZZ=ON -DSOFTAO_SANITIZE=address,undefined \
  -DSOFTAO_BUILD_TESTS=ON -DSOFTAO_BUILD_BENCHMARKS=OFF -DSOFTAO_WITH_SDL2=OFF -DSOFTAO_WITH_EMBREE=OFF
stage "build ${targets[*]}" cmake --build "$build_dir" -j "$jobs" --target "${targets[@]}"
stage "seed corpora" cmake --build "$build_dir" --target fuzz_corpus

export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
fuzz_dir="$build_dir/tests/fuzz"
artifacts="$build_dir/fuzz-artifacts"
mkdir -p "$artifacts"
for target in "${targets[@]}"; do
  name=${target#fuzz_}
  seeds="$fuzz_dir/corpus/$name"
  # New inputs go to a scratch corpus; the seeds stay as generated.
  work="$build_dir/fuzz-work/$name"
  rm -rf "$work"
  mkdir -p "$work"
  stage "$target for ${seconds} s" "$fuzz_dir/$target" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/$target-" "$work" "$seeds"
done
echo "=== fuzz: all targets ran clean in $SECONDS s"
