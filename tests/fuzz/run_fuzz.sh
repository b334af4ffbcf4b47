#!/bin/bash
# Runs one fuzz target: run_fuzz.sh EXE NAME SECONDS WORK_DIR MAKE_CORPUS SOURCE_DIR.
# The corpus grows in WORK_DIR/NAME/corpus; a finding is written to WORK_DIR/NAME/ (crash-*,
# timeout-*, oom-*) and ends the run with a non-zero status.
set -euo pipefail
exe=$1 name=$2 seconds=$3 work=$4 make_corpus=$5 source=$6
dir=$work/$name
mkdir -p "$dir/corpus"
AFFORD_CLI=${AFFORD_CLI:-} "$make_corpus" "$name" "$source" "$dir/seeds"
echo "fuzz $name: ${seconds} s, seeds $(ls "$dir/seeds" | wc -l), corpus $(ls "$dir/corpus" | wc -l)"
cd "$dir"
# Leaks inside third-party libraries' own error paths are not findings (see the file).
export LSAN_OPTIONS="suppressions=$(realpath "$source")/tests/fuzz/lsan_suppressions.txt${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
"$exe" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 -max_len=1048576 \
  -print_final_stats=1 -artifact_prefix="$dir/" "$dir/corpus" "$dir/seeds"
