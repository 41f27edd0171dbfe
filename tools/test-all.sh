#!/usr/bin/env bash
# The whole test suite on a fresh machine: installs what it needs, compiles
# the core and the AVR proxy images with avr-g++ (16-bit int, GCC 5.4),
# builds the host preset with ASan and UBSan, and runs every test, the
# proxy-against-host comparisons under simavr among them. ctest's summary
# is last.
#
#   tools/test-all.sh           everything (CI runs this)
#   tools/test-all.sh --quick   a developer's loop: the host build and the
#                               tests not labelled long, fuzz, avr-proxy or
#                               xc16 (README: "Running the tests")
set -euo pipefail
cd "$(dirname "$0")/.."

quick=0
case "${1:-}" in
  "") ;;
  --quick) quick=1 ;;
  -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "test-all.sh: unknown option '$1' (--quick or nothing)" >&2; exit 2 ;;
esac

tools/install-deps.sh

if [ "$quick" -eq 0 ]; then
  echo "== the core and the AVR proxy images under avr-g++ $(avr-g++ -dumpversion) (16-bit int)"
  cmake --preset avr-proxy >/dev/null
  cmake --build --preset avr-proxy
fi

echo "== host build (ASan + UBSan, warnings as errors)"
cmake --preset host >/dev/null
cmake --build --preset host

echo "== tests"
if [ "$quick" -eq 1 ]; then
  ctest --preset host --label-exclude 'long|fuzz|avr-proxy|xc16'
else
  ctest --preset host
fi
