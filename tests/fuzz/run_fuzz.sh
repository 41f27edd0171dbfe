#!/usr/bin/env bash
# Builds the libFuzzer targets (commands, the calibration session, the
# heading chain with the sea compensation, the stream parser) with clang (ASan + UBSan) and runs each for
# SECONDS (default 20) from the seed corpus in tests/fuzz/corpus/. A crash
# fails the run and leaves the input as crash-* in the work directory.
#   tests/fuzz/run_fuzz.sh [SECONDS]
# A long run: tests/fuzz/run_fuzz.sh 3600
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${1:-20}
out=${FUZZ_OUT:-$src/build/fuzz}
mkdir -p "$out"
flags=(-std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
       -I"$src/include" -I"$src/hal/host" -I"$src/tests/support")
core=("$src"/src/*.cpp)
clang++ "${flags[@]}" "$src/tests/fuzz/fuzz_commands.cpp" "${core[@]}" -o "$out/fuzz_commands"
clang++ "${flags[@]}" "$src/tests/fuzz/fuzz_calibration.cpp" "${core[@]}" -o "$out/fuzz_calibration"
clang++ "${flags[@]}" "$src/tests/fuzz/fuzz_chain.cpp" "${core[@]}" -o "$out/fuzz_chain"
clang++ "${flags[@]}" "$src/tests/fuzz/fuzz_stream.cpp" "$src/hal/host/stream.cpp" -o "$out/fuzz_stream"
for target in commands calibration chain stream; do
  work="$out/corpus-$target"
  mkdir -p "$work"
  cp -n "$src/tests/fuzz/corpus/$target/"* "$work/" 2>/dev/null || true
  (cd "$out" && ./fuzz_$target -max_total_time="$seconds" -max_len=512 -print_final_stats=1 "$work" \
     2> "$out/fuzz_$target.log") || { tail -30 "$out/fuzz_$target.log"; echo "FAIL: fuzz_$target found a crash"; exit 1; }
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/fuzz_$target.log")
  echo "fuzz_$target: $runs executions in ${seconds} s, no crash"
done
