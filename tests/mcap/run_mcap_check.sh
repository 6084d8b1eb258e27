#!/usr/bin/env bash
# CTest label mcap: a short episode with a bump, `cera export`, and the independent reader
# (check_mcap.mjs, @mcap/core) on the file and on a truncated copy, which must be refused with
# one line and exit code 2. Usage: run_mcap_check.sh CERA WORK_DIR
set -euo pipefail
cera="$1"
work="$2"
here="$(cd "$(dirname "$0")" && pwd)"
if [[ ! -d "$here/node_modules/@mcap/core" ]]; then
  echo "run_mcap_check: $here/node_modules is missing: npm ci --prefix $here (scripts/run_tests.sh does)" >&2
  exit 1
fi
rm -rf "$work"
mkdir -p "$work"
"$cera" run "$here/../../scenarios/regression/reflex_bump.xml" --duration 8 --no-video --out "$work/episode" > /dev/null
"$cera" export "$work/episode" --mcap "$work/episode.mcap"
node "$here/check_mcap.mjs" "$work/episode.mcap" "$work/episode"

size=$(stat -c %s "$work/episode.mcap")
head -c $((size * 2 / 3)) "$work/episode.mcap" > "$work/truncated.mcap"
set +e
node "$here/check_mcap.mjs" "$work/truncated.mcap" "$work/episode" > "$work/truncated.out" 2> "$work/truncated.err"
code=$?
set -e
lines=$(wc -l < "$work/truncated.err")
if [[ $code -ne 2 || $lines -ne 1 ]]; then
  echo "run_mcap_check: a truncated MCAP gave exit code $code and $lines lines on stderr (expected 2 and 1):" >&2
  cat "$work/truncated.err" >&2
  exit 1
fi
echo "truncated copy refused: $(cat "$work/truncated.err")"
