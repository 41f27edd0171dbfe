#!/usr/bin/env bash
# The dsPIC30F4012's RAM, estimated (no XC-DSC map file can be made here):
# the image's static RAM in the dsPIC's layout (tools/bench/dspic_static_ram.py,
# clang for MSP430: 16-bit int and pointers, even alignment) plus the
# deeper of two stack estimates: the deepest the AVR proxy paints on any of
# its images, and the static call graph on 16-bit frames with the dsPIC's
# calls and interrupts (tools/bench/dspic_stack_estimate.py). Prints the
# sum against the budgets; fails only when it would not fit the part.
#   dspic_ram_estimate.sh AVR_RUN PROXY_BUILD_DIR
set -euo pipefail
avr_run=$1 proxy_dir=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

static=$(/usr/bin/python3 "$root/tools/bench/dspic_static_ram.py" | sed -n 's/.*: \([0-9]*\) B$/\1/p')
[ -n "$static" ] || { echo "FAIL: no static RAM figure"; exit 1; }
stack=0 deepest=
for image in "$proxy_dir"/compass-proxy-*.elf; do
  "$avr_run" --mcu atmega1284p --report "$work/report.txt" "$image" > /dev/null 2> "$work/log" \
    || { echo "FAIL: $image did not run"; cat "$work/log"; exit 1; }
  s=$(sed -n 's/^stack_bytes=//p' "$work/report.txt")
  if [ "$s" -gt "$stack" ]; then stack=$s deepest=$(basename "$image" .elf); fi
done
graph=$(/usr/bin/python3 "$root/tools/bench/dspic_stack_estimate.py" | sed -n 's/^dsPIC stack estimate: \([0-9]*\) B$/\1/p')
[ -n "$graph" ] || { echo "FAIL: no call-graph stack figure"; exit 1; }
echo "stack: AVR high-water $stack B ($deepest), call graph $graph B"
if [ "$graph" -gt "$stack" ]; then stack=$graph deepest="call graph"; fi
total=$((static + stack))
echo "dsPIC RAM, estimated: static $static B (dsPIC layout) + stack $stack B ($deepest) = $total B"
for budget in 1536 1792 2048; do
  case $budget in
    1536) what="budget";;
    1792) what="budget for a model-based estimator";;
    2048) what="part's RAM";;
  esac
  if [ "$total" -le "$budget" ]; then
    echo "  within the $what ($budget B), $((budget - total)) B to spare"
  else
    echo "  OVER the $what ($budget B) by $((total - budget)) B"
  fi
done
[ "$total" -le 2048 ] || { echo "FAIL: the estimate does not fit the dsPIC30F4012's 2048 bytes"; exit 1; }
