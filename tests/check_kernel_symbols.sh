#!/usr/bin/env bash
# The kernels' instruction-set variants (src/kernels/variant.inl) cannot leak into each other or
# into the rest of the library: in each variant's object of the static library, every defined
# symbol lies in the variant's own namespace (mdn::kernels::<isa>::). An inline function or
# template instantiated there (a weak symbol) could otherwise be the copy the linker keeps for
# every caller, and code built for AVX-512 would run on a CPU without it.
# Usage: check_kernel_symbols.sh STATIC_LIBRARY [NM]
set -euo pipefail
lib=$1
nm=${2:-nm}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
members=$(ar t "$lib" | grep -E '^variant_[a-z0-9]+\.cpp\.o(bj)?$' || true)
[ -n "$members" ] || { echo "no kernel variants in $lib"; exit 1; }
status=0
for member in $members; do
  isa=${member#variant_}; isa=${isa%%.*}
  (cd "$work" && ar x "$lib" "$member")
  # Not symbols of code: local labels, sections, and PE's .refptr data pointers (to extern data).
  symbols=$("$nm" -C --defined-only "$work/$member" | sed -E 's/^[0-9a-f]* +[A-Za-z] //' |
            grep -vE '^\.' || true)
  foreign=$(grep -vE "^mdn::kernels::$isa::" <<<"$symbols" || true)
  if [ -n "$foreign" ]; then
    echo "$member defines symbols outside mdn::kernels::$isa::"; echo "$foreign"; status=1
  else
    echo "$member: $(wc -l <<<"$symbols") symbols, all in mdn::kernels::$isa::"
  fi
done
exit "$status"
