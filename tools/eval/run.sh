#!/usr/bin/env bash
# Regenerates the evaluation: builds the optimised host tools, runs every
# scenario in tools/streams/scenarios/ through compass-replay in raw, paper
# and vector modes plus the accelerometer and gyro baselines, and rewrites
# README's evaluation table and docs/img/*.png; then the sea grid's chart
# (sea_grid.py), the accuracy estimate's rates on its check seas
# (accuracy.py, issue 35) and the status table that quotes them (tools/status.py).
set -euo pipefail
cd "$(dirname "$0")/../.."
tools/install-deps.sh
dpkg-query -W python3-matplotlib >/dev/null 2>&1 || {
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends python3-matplotlib; }
cmake --preset bench >/dev/null && cmake --build --preset bench >/dev/null
/usr/bin/python3 tools/eval/evaluate.py
/usr/bin/python3 tools/eval/sea_grid.py
/usr/bin/python3 tools/eval/accuracy.py run --checks
# score exits 1 when a check sea misses a target: the table says which, and
# the status table still follows it.
/usr/bin/python3 tools/eval/accuracy.py score --firmware build/eval/accuracy --readme --plot ||
  echo "run.sh: the accuracy estimate misses a target on a check sea (README's accuracy table)"
exec /usr/bin/python3 tools/status.py  # the status table quotes the tables above
