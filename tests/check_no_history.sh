#!/usr/bin/env bash
# No tracked file speaks of how the project was developed: a numbered work session ("session"
# followed by a number, either case) is history, which belongs in CHANGELOG.md under a version,
# and even there in terms of what changed, not when. Outside a git checkout, the source tree is
# searched instead.
# Usage: check_no_history.sh SOURCE_DIR
set -euo pipefail
root=$1
pattern='[Ss][Ee][Ss][Ss][Ii][Oo][Nn][Ss]? [0-9]'
if git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  found=$(git -C "$root" grep -n -I -E "$pattern" -- . || true)
else
  found=$(grep -rn -I -E "$pattern" --exclude-dir='build*' --exclude-dir=.cache \
            --exclude-dir=dist --exclude-dir=target --exclude-dir=.git "$root" || true)
fi
if [ -n "$found" ]; then
  echo "$found" | head -40
  echo "FAIL: $(wc -l <<<"$found") lines speak of development sessions (above); say what the" \
       "code does and what was measured on what, not when" >&2
  exit 1
fi
echo "ok   no tracked file speaks of development sessions"
