#!/usr/bin/env bash
# README's Quick start, walked as a newcomer walks it on a clean clone
# (.ci/run runs it first). Its two commands: the first, as README writes
# it, whose output must end with the ```text block README shows, line for
# line; the second must be tools/test-all.sh, which .ci/run then runs.
set -euo pipefail
cd "$(dirname "$0")/../.."

section=$(awk '/^## Quick start/{q=1; next} q && /^## /{exit} q' README.md)
commands=$(printf '%s\n' "$section" | awk '/^```sh$/{f=1; next} f && /^```$/{f=0} f')
expected=$(printf '%s\n' "$section" | awk '/^```text$/{f=1; next} f && /^```$/{exit} f')
mapfile -t lines < <(printf '%s\n' "$commands" | grep -v '^$')
if [ "${#lines[@]}" -ne 2 ] || [ -z "$expected" ]; then
  echo "quick start: FAIL: README's Quick start is not two commands and the output they show" >&2
  exit 1
fi
if [ "${lines[1]}" != "tools/test-all.sh" ]; then
  echo "quick start: FAIL: its second command is '${lines[1]}', not tools/test-all.sh (what .ci/run runs)" >&2
  exit 1
fi

out=$(mktemp)
trap 'rm -f "$out"' EXIT
echo "quick start: \$ ${lines[0]}"
# As typed at a shell: no pipefail, so `| head` closing the pipe is fine.
if ! bash -c "${lines[0]}" > "$out"; then
  cat "$out"
  echo "quick start: FAIL: its first command exited non-zero" >&2
  exit 1
fi
cat "$out"
lines_shown=$(printf '%s\n' "$expected" | wc -l)
# The UART ends its lines CR LF; what the terminal shows has none.
if ! diff -u <(printf '%s\n' "$expected") <(tr -d '\r' < "$out" | tail -n "$lines_shown"); then
  echo "quick start: FAIL: the first command's output does not end as README shows" >&2
  exit 1
fi
echo "quick start: ok: the output ends as README shows, line for line"
