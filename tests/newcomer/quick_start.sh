#!/usr/bin/env bash
# README's Quick start, walked as a newcomer walks it on a clean clone
# (.ci/run runs it first): each line of its ```sh block in order, as README
# writes it, then the last command's output against the ```text block
# README shows under it, line for line.
set -euo pipefail
cd "$(dirname "$0")/../.."

section=$(awk '/^## Quick start/{q=1; next} q && /^## /{exit} q' README.md)
commands=$(printf '%s\n' "$section" | awk '/^```sh$/{f=1; next} f && /^```$/{exit} f')
expected=$(printf '%s\n' "$section" | awk '/^```text$/{f=1; next} f && /^```$/{exit} f')
if [ -z "$commands" ] || [ -z "$expected" ]; then
  echo "quick start: README's Quick start has no \`\`\`sh or no \`\`\`text block" >&2
  exit 1
fi

out=$(mktemp)
trap 'rm -f "$out"' EXIT
while IFS= read -r cmd; do
  [ -n "$cmd" ] || continue
  echo "quick start: \$ $cmd"
  # As typed at a shell: no pipefail, so `| head` closing the pipe is fine.
  if ! bash -c "$cmd" > "$out"; then
    cat "$out"
    echo "quick start: FAIL: '$cmd' exited non-zero" >&2
    exit 1
  fi
  cat "$out"
done <<< "$commands"

if ! diff -u <(printf "%s\n" "$expected") <(tr -d "\r" < "$out"); then  # the UART ends lines CR LF
  echo "quick start: FAIL: the last command's output is not what README shows" >&2
  exit 1
fi
echo "quick start: ok: the output is README's, line for line"
