#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, `fuzz` preset) and runs each for a bounded time on a copy of
# its seed corpus in tests/fuzz/corpus/<target>/. Usage: tools/fuzz.sh [seconds per target, default 30]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target $(tr "\n" " " < build/fuzz/fuzz_targets.txt)
work="build/fuzz/runs"
rm -rf "$work" && mkdir -p "$work"
for target in $(cat build/fuzz/fuzz_targets.txt); do
  name="${target#fuzz_}"
  mkdir -p "$work/$name"
  cp -r "tests/fuzz/corpus/$name/." "$work/$name/" 2>/dev/null || true
  echo "== $target for ${seconds}s"
  "build/fuzz/tests/fuzz/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 "$work/$name" 2>&1 | grep -E "^(#|stat::|==|SUMMARY|Done)" | tail -6
done
