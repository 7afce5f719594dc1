#!/usr/bin/env bash
# docs/parameters.md is generated from the library's parameter table by the CLI, as the man page
# is: it must equal `meshdenoise --parameters-markdown` byte for byte. After changing the table:
#   build/src/tools/meshdenoise --parameters-markdown > docs/parameters.md
# Usage: check_parameters_doc.sh CLI PARAMETERS_MD
set -euo pipefail
cli=$1 doc=$2
if ! diff -u "$doc" <("$cli" --parameters-markdown); then
  echo "FAIL: $doc is stale; regenerate it: $cli --parameters-markdown > $doc" >&2
  exit 1
fi
echo "ok   $doc is the library's parameter table ($(grep -c '^| `' "$doc") rows)"
