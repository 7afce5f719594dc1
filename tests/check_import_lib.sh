#!/usr/bin/env bash
# The MSVC import library names exactly the functions the DLL exports, which are exactly the
# header's mdn_* functions (tests/check_exports.sh checks the DLL against the header): every
# one as the call thunk NAME and the import pointer __imp_NAME, and nothing else.
# Usage: check_import_lib.sh meshdenoise.lib meshdenoise.dll [TOOL_PREFIX]
set -euo pipefail
lib=$1 dll=$2 prefix=${3:-x86_64-w64-mingw32-}
exported=$("${prefix}objdump" -p "$dll" | sed -n '/\[Ordinal\/Name Pointer\] Table/,/^$/p' |
           sed '1d' | awk 'NF {print $NF}' | sort -u)
thunks=$("${prefix}nm" --defined-only "$lib" 2>/dev/null | awk '$2 == "T" {print $3}' | sort -u)
# The other I symbols are the import descriptor's (_head_meshdenoise_lib, ..._iname).
pointers=$("${prefix}nm" --defined-only "$lib" 2>/dev/null | awk '$2 == "I" {print $3}' |
           sed -n 's/^__imp_//p' | sort -u)
status=0
if [ "$thunks" != "$exported" ]; then
  echo "thunks of $lib differ from the exports of $dll:"; diff <(echo "$exported") <(echo "$thunks") || true
  status=1
fi
if [ "$pointers" != "$exported" ]; then
  echo "__imp_ pointers of $lib differ from the exports of $dll:"
  diff <(echo "$exported") <(echo "$pointers") || true
  status=1
fi
[ "$status" -eq 0 ] && echo "import library ok: $(wc -l <<<"$exported") mdn_* functions, each with __imp_"
exit "$status"
