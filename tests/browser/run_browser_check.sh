#!/usr/bin/env bash
# CTest label browser: episodes, a sweep and their report pages, checked in Debian's headless
# chromium by check_report.mjs (puppeteer-core; scripts/run_tests.sh installs tests/browser's
# node_modules with `npm ci`). Usage: run_browser_check.sh CERA WORK_DIR
#   - a 201 s episode of the default scenario with its video, so that the page can be set to
#     t = 200 s (320x240 at 10 frames per second: rendering is most of an episode's cost);
#   - the reflex scenario for 6 s with --no-video;
#   - a sweep of two models x three seeds of 1 s episodes, seed 2's crashed (the test hook
#     CERA_TEST_CRASH_SEED), so that its paired table has one row of two pairs.
# The screenshot at t = 200 s goes to WORK_DIR/report.png (docs/report.png is one of them).
set -euo pipefail
cera="$1"
work="$2"
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
if [[ ! -d "$here/node_modules/puppeteer-core" ]]; then
  echo "run_browser_check: $here/node_modules is missing: npm ci --prefix $here (scripts/run_tests.sh does)" >&2
  exit 1
fi
chromium="${CHROMIUM:-/usr/bin/chromium}"
if [[ ! -x "$chromium" ]]; then
  echo "run_browser_check: $chromium is missing: apt-get install chromium (scripts/setup.sh does)" >&2
  exit 1
fi
rm -rf "$work"
mkdir -p "$work"
start=$SECONDS
"$cera" run "$root/scenarios/default.xml" --duration 201 --set video.width=320 --set video.height=240 --set video.fps=10 --out "$work/episode" > /dev/null
"$cera" run "$root/scenarios/regression/reflex_bump.xml" --duration 6 --no-video --out "$work/no_video" > /dev/null
cat > "$work/short.xml" <<XML
<scenario name="short"><world mjcf="$root/models/mjcf/worlds/office.xml"/><run duration_s="1"/><video enabled="false"/></scenario>
XML
cat > "$work/sweep.xml" <<XML
<sweep name="browser"><scenario file="short.xml"/><seeds values="1-3"/><vary path="model.name" values="null, frontier"/></sweep>
XML
set +e
CERA_TEST_CRASH_SEED=2 "$cera" sweep "$work/sweep.xml" -j 2 --out "$work/sweep" > "$work/sweep.out" 2>&1
code=$?
set -e
if [[ $code -ne 3 ]]; then  # 3: an episode failed (the crashed ones)
  echo "run_browser_check: the test sweep exited $code (expected 3: crashed episodes):" >&2
  cat "$work/sweep.out" >&2
  exit 1
fi
echo "episodes and sweep: $((SECONDS - start)) s; episode report $(stat -c %s "$work/episode/report.html") bytes"
node "$here/check_report.mjs" "$cera" "$work/episode" "$work/no_video" "$work/sweep" "$work/report.png"
