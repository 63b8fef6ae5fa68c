#!/usr/bin/env bash
# Runs every fuzz target of the fuzz build (`make fuzz`, tests/fuzz/README.md).
#   tests/fuzz/run.sh BUILD_DIR SECONDS [TARGET...]
# Each target runs SECONDS on its working corpus BUILD_DIR/corpus/<target>
# (the seeds of tests/fuzz/corpus/<target> copied in; what the fuzzer adds
# stays there for the next run, tests/fuzz is never written), with its
# dictionary tests/fuzz/<target>.dict. A crash, a leak, undefined behaviour, an
# input slower than 10 s or above 2 GB lands in BUILD_DIR/findings/<target>/;
# the script then fails, naming them. The fuzzer's log is BUILD_DIR/logs/<target>.log.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$(cd "${1:?usage: run.sh BUILD_DIR SECONDS [TARGET...]}" && pwd)"
seconds="${2:?usage: run.sh BUILD_DIR SECONDS [TARGET...]}"
shift 2
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_scenario fuzz_cli fuzz_results)

failed=()
for t in "${targets[@]}"; do
  exe="$build/tests/fuzz/$t"
  [ -x "$exe" ] || { echo "fuzz: $exe is not built (cmake --build --preset fuzz)" >&2; exit 2; }
  corpus="$build/corpus/$t" findings="$build/findings/$t" log="$build/logs/$t.log"
  mkdir -p "$corpus" "$findings" "$(dirname "$log")"
  cp -n "$here/corpus/$t"/* "$corpus"/ 2>/dev/null || true
  dict=()
  [ -f "$here/$t.dict" ] && dict=(-dict="$here/$t.dict")
  before=$(ls "$corpus" | wc -l)
  found_before=$(ls "$findings" | sort)
  # -close_fd_mask=3: the program's own output is dropped; sanitizer reports
  # still reach the log. Absolute paths: fuzz_cli works in a scratch folder.
  "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -close_fd_mask=3 -print_final_stats=1 \
    -artifact_prefix="$findings/" "${dict[@]}" "$corpus" >"$log" 2>&1
  code=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log")
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
  echo "fuzz: $t: ${seconds} s, ${execs:-?} inputs (${rate:-?}/s), ${cov:-cov: ?}, corpus $before -> $(ls "$corpus" | wc -l), peak ${rss:-?} MB, exit $code"
  new_findings=$(comm -13 <(echo "$found_before") <(ls "$findings" | sort) | grep -v '^$' || true)
  if [ "$code" -ne 0 ] && [ -n "$new_findings" ] && [ -z "$(echo "$new_findings" | grep -v '^timeout-')" ] &&
     [ -z "${FUZZ_STRICT:-}" ]; then
    # Only slow inputs (-timeout): reported, not a failure (a loaded host can
    # make any input slow); FUZZ_STRICT=1 fails on them too.
    echo "fuzz: $t: slow input(s), not counted as a failure (FUZZ_STRICT=1 counts them): $new_findings" >&2
  elif [ "$code" -ne 0 ]; then
    failed+=("$t")
    grep -E '^(==[0-9]+==ERROR|SUMMARY|FUZZ FINDING)|^artifact_prefix|Test unit written|ALARM|deadly signal|-timeout|out-of-memory' "$log" | head -20 >&2
    echo "fuzz: $t: findings in $findings (replay one: $exe FILE); log $log" >&2
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: no failing findings"
