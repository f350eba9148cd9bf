#!/usr/bin/env bash
# Runs the libFuzzer harnesses of fuzz/ (docs/fuzzing.md); `make fuzz` and `make fuzz-ci` call it
# after building them into FUZZ_DIR.
#
#   scripts/fuzz.sh FUZZ_DIR SECONDS [HARNESS...]   (default: every harness)
#
# Seeds are assembled under FUZZ_DIR/seeds/<harness>/ from shipped files only: scenarios/ and
# vehicles/, the --set lines of fuzz/set_override_seeds.txt, and the first rows of log.csv files
# written by running the CLI of FUZZ_DIR on short scenarios. The regressions of
# tests/fuzz_regressions/<harness>/ are seeds too. What the fuzzer learns goes to
# FUZZ_DIR/corpus/<harness>/ (kept between runs); findings go to FUZZ_DIR/findings/<harness>/.
# Exits non-zero when a harness reported a finding (every harness still runs).
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 FUZZ_DIR SECONDS [HARNESS...]" >&2
  exit 2
fi
FUZZ_DIR=$1
SECONDS_EACH=$2
shift 2
HARNESSES=("$@")
if [ ${#HARNESSES[@]} -eq 0 ]; then HARNESSES=(scenario vehicle set_override log_csv); fi
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"

seeds() {
  local h=$1 dir=$FUZZ_DIR/seeds/$1
  rm -rf "$dir"
  mkdir -p "$dir"
  case "$h" in
    scenario)
      local f
      while IFS= read -r f; do cp "$f" "$dir/$(echo "${f#scenarios/}" | tr / _)"; done < <(find scenarios -name '*.yaml') ;;
    vehicle)
      cp vehicles/*.yaml "$dir"/ ;;
    set_override)
      local i=0
      while IFS= read -r line; do
        i=$((i + 1))
        printf '%s' "$line" > "$dir/line_$i"
      done < fuzz/set_override_seeds.txt
      head -n 8 fuzz/set_override_seeds.txt > "$dir/several_lines" ;;
    log_csv)
      local cli=$FUZZ_DIR/apps/uvtrack/uvtrack runs=$FUZZ_DIR/seed_runs
      for s in default remus100_helix_autopilot bluerov2_helix_ptdo; do
        if [ ! -f "$runs/$s/log.csv" ]; then
          "$cli" compare "scenarios/$s.yaml" --set simulation.duration=2 --set "metrics={}" --no-plots -q --out "$runs/$s" > /dev/null
        fi
        local first=
        for log in "$runs/$s"/*/log.csv; do
          first=${first:-$log}
          head -n 30 "$log" > "$dir/${s}_$(basename "$(dirname "$log")").csv"
        done
        head -n 1 "$first" > "$dir/${s}_header_only.csv"
        { printf '\xef\xbb\xbf'; head -n 5 "$first" | sed 's/$/\r/'; } > "$dir/${s}_bom_crlf.csv"
      done ;;
    *) echo "fuzz.sh: unknown harness '$h'" >&2; exit 2 ;;
  esac
}

max_len() {
  case "$1" in
    scenario | vehicle) echo 16384 ;;
    set_override) echo 1024 ;;
    log_csv) echo 8192 ;;
  esac
}

# FUZZ_SEED and FUZZ_RUNS (make fuzz-ci sets both): libFuzzer's random seed and a number of runs
# per harness, so that a run from the shipped seeds alone (an empty corpus, as in CI) tries the
# same inputs every time; SECONDS stays the upper bound on each harness's time.
repeatable=()
if [ -n "${FUZZ_SEED:-}" ]; then repeatable+=("-seed=$FUZZ_SEED"); fi
if [ -n "${FUZZ_RUNS:-}" ]; then repeatable+=("-runs=$FUZZ_RUNS"); fi

failed=()
for h in "${HARNESSES[@]}"; do
  seeds "$h"
  corpus=$FUZZ_DIR/corpus/$h
  findings=$FUZZ_DIR/findings/$h
  mkdir -p "$corpus" "$findings"
  dirs=("$corpus" "$FUZZ_DIR/seeds/$h")
  if [ -d "tests/fuzz_regressions/$h" ]; then dirs+=("tests/fuzz_regressions/$h"); fi
  echo "fuzz.sh: $h for ${SECONDS_EACH} s (findings: $findings/)"
  # A hang is an input that takes over 10 s; over 2 GiB of memory (rss) or one allocation of
  # over 1 GiB is a finding too. UBSan reports abort (-fno-sanitize-recover in the build flags).
  if ! ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1} \
    UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    "$FUZZ_DIR/fuzz/${h}_fuzzer" -max_total_time="$SECONDS_EACH" "${repeatable[@]}" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=1024 -max_len="$(max_len "$h")" -print_final_stats=1 \
    -artifact_prefix="$findings/" "${dirs[@]}" > "$FUZZ_DIR/$h.log" 2>&1; then
    failed+=("$h")
    echo "fuzz.sh: $h: FINDING (log: $FUZZ_DIR/$h.log, input: $findings/)"
    grep -E 'ERROR|SUMMARY|fuzz finding|internal error|Test unit written' "$FUZZ_DIR/$h.log" | head -n 8 || true
  fi
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$FUZZ_DIR/$h.log" |
    sed "s/^/fuzz.sh: $h: /" || true
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in: ${failed[*]}"
  exit 1
fi
echo "fuzz.sh: no findings"
