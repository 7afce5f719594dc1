#!/usr/bin/env bash
# The meshdenoise command-line tool: help generated from the parameter table, every file format,
# parameter flags, and clear failures with a non-zero exit.
set -euo pipefail
cli=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0
check() { # description, then a command that must succeed
  local what=$1; shift
  if "$@" >"$work/out" 2>"$work/err"; then echo "ok   $what"; else echo "FAIL $what"; cat "$work/out" "$work/err"; fails=$((fails + 1)); fi
}
exit_code() { # description, expected exit code, command
  local what=$1 expected=$2 code=0; shift 2
  "$@" >"$work/out" 2>"$work/err" || code=$?
  if [ "$code" -eq "$expected" ]; then echo "ok   $what"; else echo "FAIL $what (exit $code, not $expected)"; cat "$work/err"; fails=$((fails + 1)); fi
}
must_fail() { # description, expected message fragment (not empty), command
  local what=$1 message=$2; shift 2
  [ -n "$message" ] || { echo "FAIL $what: must_fail needs a message to look for"; fails=$((fails + 1)); return; }
  if "$@" >"$work/out" 2>"$work/err"; then echo "FAIL $what (exit 0)"; fails=$((fails + 1));
  elif ! grep -q -- "$message" "$work/err"; then echo "FAIL $what (message)"; cat "$work/err"; fails=$((fails + 1));
  else echo "ok   $what"; fi
}

"$cli" --help >"$work/help"
for flag in iterations lambda mu weights fix_boundary threads sigma_c sigma_s sigma_d patch_samples \
            search_radius h_scale normal_sigma reproject domain_smoothing reuse_domain barycenter_weight; do
  check "help lists --$flag" grep -q -- "--$flag" "$work/help"
done
for method in gradient-nlm bilateral vertex-nlm taubin laplacian; do
  check "help lists $method" grep -q "^  $method\$" "$work/help"
  check "$method runs" "$cli" --generate sphere --add-noise 0.2 --method "$method" -q
done
check "OMP_NUM_THREADS is not read: nothing printed for a bad value" bash -c "OMP_NUM_THREADS=abc '$cli' --generate sphere --add-noise 0.2 -q 2>'$work/omp' && [ ! -s '$work/omp' ]"
check "paper preset" "$cli" --generate box --add-noise 0.2 --method gradient-nlm --preset paper -q
check "help shows bounds" grep -q 'default 0.5, in \[1e-06, 1\]' "$work/help"
check "help lines fit 80 columns" bash -c "! sed -n '1,/^methods/p' '$work/help' | grep -q '.\{80\}'"

# The man page is written from the same tables: every parameter of every method, the options,
# the version, and troff that groff renders without a warning.
"$cli" --man-page >"$work/man"
"$cli" --parameters-markdown | sed -n 's/^| `\([a-z_0-9]*\)`.*/\1/p' | sort -u >"$work/parameters"
check "the parameter table has parameters" test "$(wc -l <"$work/parameters")" -gt 20
missing=$(while read -r p; do grep -q -- "--$p" <(sed 's/\\-/-/g' "$work/man") || echo "$p"; done <"$work/parameters")
check "man page lists every parameter" test -z "$missing"
check "man page lists --vertex-weights" grep -q 'vertex\\-weights' "$work/man"
check "man page names the version" grep -q "^\.TH MESHDENOISE 1 .*meshdenoise $("$cli" --version | head -1 | cut -d' ' -f2)" "$work/man"
if command -v groff >/dev/null; then
  check "groff renders the man page without warnings" \
    bash -c "groff -man -Tutf8 -ww -z '$work/man' 2>&1 | (! grep .)"
fi

check "generate and write OFF" "$cli" --generate sphere --add-noise 0.2 --seed 3 --method taubin -o "$work/a.off" -q
for ext in obj ply stl off; do
  check "read OFF, write $ext" "$cli" "$work/a.off" --method laplacian --iterations 2 -o "$work/b.$ext"
  check "read $ext back" "$cli" "$work/b.$ext" --method taubin --iterations 1 -o "$work/c.off"
done
check "summary printed" bash -c "'$cli' '$work/a.off' --method taubin --weights cotangent --lambda 0.4 | grep -q 'volume ratio'"
check "noise summary against clean mesh" bash -c "'$cli' --generate box --add-noise 0.2 --method taubin | grep -q 'face normal error deg'"
check "seeded noise is reproducible" bash -c "'$cli' --generate torus --add-noise 0.3 --seed 5 --method taubin --noisy-output '$work/n1.off' -q >/dev/null && '$cli' --generate torus --add-noise 0.3 --seed 5 --method taubin --noisy-output '$work/n2.off' -q >/dev/null && cmp '$work/n1.off' '$work/n2.off'"

must_fail "unreadable file" "cannot open mesh file" "$cli" "$work/missing.off" --method taubin

# Hostile files (issue #13): each ends in bounded time with a non-zero exit, a message naming the
# line or element, and no output; an existing output file is left as it was.
tri='0 0 0\n1 0 0\n0 1 0\n'
hostile() { # name, expected message, file contents (printf format)
  printf "$3" >"$work/$1"
  echo keep >"$work/out.off"
  must_fail "hostile $1" "$2" timeout 20 "$cli" "$work/$1" --method taubin -o "$work/out.off"
  check "hostile $1 leaves the output alone" grep -qx keep "$work/out.off"
}
hostile index-too-large.off "line 6: face 0: vertex index 3 is outside 0..2" "OFF\n3 1 0\n${tri}3 0 1 3\n"
hostile index-minus-one.off "vertex index -1 is outside" "OFF\n3 1 0\n${tri}3 0 1 -1\n"
hostile index-2-32.off "vertex index 4294967295 is outside" "OFF\n3 1 0\n${tri}3 0 1 4294967295\n"
hostile repeated-corner.off "repeat" "OFF\n3 1 0\n${tri}3 0 1 1\n"
hostile truncated-faces.off "the file ends after 1 of 4 faces" "OFF\n3 4 0\n${tri}3 0 1 2\n# a comment long enough to make room for the missing faces\n"
hostile face-count-2-31.off "face count 2147483648 is more than the file holds" "OFF\n3 2147483648 0\n${tri}3 0 1 2\n"
hostile face-count-1e12.off "face count 1000000000000 is more than the file holds" "OFF\n3 1000000000000 0\n${tri}3 0 1 2\n"
hostile corners-2-31.off "face 0 declares 2147483647 corners" "OFF\n3 1 0\n${tri}2147483647 0 1 2\n"
hostile corners-minus-3.off "face 0 declares -3 corners" "OFF\n3 1 0\n${tri}-3 0 1 2\n"
hostile nan-coordinate.off "line 3: coordinate 'nan' is not finite" "OFF\n3 1 0\nnan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
ply_head='ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n'
hostile no-end-header.ply "no end_header" "${ply_head}${tri}3 0 1 2\n"
hostile list-2-31.ply "face 0: list count 2147483647" "${ply_head}end_header\n${tri}2147483647 0 1 2\n"
hostile list-minus-5.ply "face 0: list count -5" "${ply_head}end_header\n${tri}-5 0 1 2\n"
hostile ply-bad-index.ply "face 0: vertex index 3 is outside" "${ply_head}end_header\n${tri}3 0 1 3\n"
hostile empty-element-2-31.ply "element nothing count 2147483647 is more than the file holds" "ply\nformat ascii 1.0\nelement nothing 2147483647\nend_header\n"
# Fuzzer find: a binary element without properties holds no bytes, so its count costs no time.
printf 'ply\nformat binary_little_endian 1.0\nelement nothing 2147483647\nelement vertex 3\nproperty uchar x\nproperty uchar y\nproperty uchar z\nelement face 1\nproperty list uchar uchar vertex_indices\nend_header\n\0\0\0\1\0\0\0\1\0\3\0\1\2' >"$work/empty-binary.ply"
check "binary element without properties is skipped at once" timeout 20 "$cli" "$work/empty-binary.ply" --method taubin --iterations 1 -o "$work/empty-binary.off" -q
hostile nan.stl "line 4: coordinate 'nan' is not finite" "solid x\nfacet normal 0 0 1\nouter loop\nvertex nan 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n"
hostile obj-index-zero.obj "vertex index 0" "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"
must_fail "subdivide out of memory is an error, not an abort" "out of memory" bash -c "ulimit -v 300000; exec '$cli' --generate sphere --subdivide 8 --method taubin -q"
check "--version" bash -c "'$cli' --version | head -1 | grep -qE '^meshdenoise [0-9]+\.[0-9]+\.[0-9]+$'"
check "--version names the kernels" bash -c "'$cli' --version | grep -qxE 'kernels (baseline|avx2|avx512)'"
check "MDN_ISA=baseline chooses the baseline kernels" bash -c "MDN_ISA=baseline '$cli' --version | grep -qx 'kernels baseline'"
exit_code "exit 2 for a usage error" 2 "$cli" "$work/a.off" --method taubin --sigma 2
exit_code "exit 2 for a bad parameter value" 2 "$cli" "$work/a.off" --method taubin --lambda 3
exit_code "exit 2 for an empty --vertex-weights" 2 "$cli" "$work/a.off" --vertex-weights ''
check "a parameter in either spelling: --stop-ratio is --stop_ratio" bash -c "'$cli' '$work/a.off' --stop-ratio 0.5 -o '$work/dash.off' -q && '$cli' '$work/a.off' --stop_ratio 0.5 -o '$work/under.off' -q && cmp '$work/dash.off' '$work/under.off' && ! cmp -s '$work/dash.off' '$work/a.off'"
check "an option in either spelling: --noise_direction" "$cli" --generate sphere --add_noise 0.1 --noise_direction normal --method taubin -q -o "$work/spelt.off"
exit_code "exit 3 for an unreadable input" 3 "$cli" "$work/missing.off" --method taubin
exit_code "exit 3 for a bad index" 3 "$cli" "$work/index-too-large.off" --method taubin
must_fail "unknown output format found before the work" "unknown mesh format '.xyz'" "$cli" --generate sphere --add-noise 0.2 -o "$work/out.xyz"
exit_code "exit 4 for an output that cannot be written" 4 "$cli" --generate sphere --add-noise 0.2 -o "$work/no/such/dir/out.off"
check "no output written for an unknown format" bash -c "[ ! -e '$work/out.xyz' ]"
# Encodings and weights (issue #14): binary in, binary out; --ascii / --binary; STL as exact text;
# per-vertex weights from a file or a PLY vertex property.
check "write binary PLY" "$cli" "$work/a.off" --method taubin --iterations 1 -o "$work/bin.ply" --binary -q
check "binary PLY header" bash -c "head -2 '$work/bin.ply' | grep -q 'format binary_little_endian 1.0'"
check "binary in, binary out" bash -c "'$cli' '$work/bin.ply' --method taubin --iterations 1 -o '$work/bin2.ply' -q && head -2 '$work/bin2.ply' | grep -q binary_little_endian"
check "--ascii overrides" bash -c "'$cli' '$work/bin.ply' --method taubin --iterations 1 -o '$work/asc.ply' --ascii -q && head -2 '$work/asc.ply' | grep -q 'format ascii'"
exit_code "--binary for a text format is an output error" 4 "$cli" "$work/a.off" -o "$work/x.off" --binary
n=$(sed -n 2p "$work/a.off" | cut -d' ' -f1)
awk -v n="$n" 'BEGIN { for (i = 0; i < n; i++) print 0 }' >"$work/zeros.txt"
printf '0\n0\n0\n0\n' >"$work/zeros4.txt"
check "weights 0 keep every vertex exactly (OFF bytes unchanged)" bash -c "'$cli' '$work/a.off' --vertex-weights '$work/zeros.txt' -o '$work/held.off' -q && cmp '$work/a.off' '$work/held.off'"
must_fail "weights file of the wrong length" "holds 3 numbers" bash -c "printf '0 0 0\n' >'$work/three.txt' && exec '$cli' '$work/a.off' --vertex-weights '$work/three.txt'"
printf 'ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float confidence\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$work/conf.ply"
check "weights from a PLY vertex property" bash -c "'$cli' '$work/conf.ply' --method laplacian --vertex-weights confidence -o '$work/conf2.ply' -q && sed -n '/end_header/,\$p' '$work/conf2.ply' | sed -n 2,5p | cut -d' ' -f1-3 | cmp - <(printf '0 0 0\n1 0 0\n0 1 0\n0 0 1\n')"
check "ASCII STL keeps doubles exactly" bash -c "'$cli' '$work/a.off' --method taubin --iterations 1 -o '$work/t.stl' --ascii -q && '$cli' '$work/t.stl' --vertex-weights '$work/zeros.txt' -o '$work/t2.stl' --ascii -q && cmp '$work/t.stl' '$work/t2.stl'"
check "no temporary file is left behind" bash -c "! ls '$work' | grep -q 'out.off.'"
printf "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n" >"$work/square.off"
check "indices and order kept exactly (OFF round trip)" bash -c "'$cli' '$work/square.off' --method taubin --iterations 1 -o '$work/square2.off' -q && tail -n 2 '$work/square2.off' | cmp - <(printf '3 0 1 2\n3 1 3 2\n')"
# Passthrough (issue #14): colours, scalar properties, texture coordinates, materials and
# groups come back as they were, in their own types; per-vertex normals are recomputed.
tet='0 0 0\n1 0 0\n0 1 0\n0 0 1\n'
printf 'ply\nformat ascii 1.0\ncomment scan\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty float quality\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0 9 9 9 255 0 7 0.25\n1 0 0 9 9 9 1 2 3 0.5\n0 1 0 9 9 9 4 5 6 1.5\n0 0 1 9 9 9 200 100 50 3\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$work/attr.ply"
check "PLY properties come back in their types" bash -c "'$cli' '$work/attr.ply' --method laplacian --iterations 1 -o '$work/attr2.ply' -q && grep -q 'property uchar red' '$work/attr2.ply' && grep -q 'property float quality' '$work/attr2.ply' && sed -n '/end_header/,\$p' '$work/attr2.ply' | sed -n 2,5p | awk '{print \$7, \$8, \$9, \$10}' | cmp - <(printf '255 0 7 0.25\n1 2 3 0.5\n4 5 6 1.5\n200 100 50 3\n')"
check "PLY normals recomputed as unit vectors" bash -c "sed -n '/end_header/,\$p' '$work/attr2.ply' | sed -n 2,5p | awk '{ l = \$4*\$4 + \$5*\$5 + \$6*\$6; if (l < 0.999 || l > 1.001) exit 1 }'"
check "PLY comments and float coordinates come back" bash -c "grep -q '^comment scan\$' '$work/attr2.ply' && grep -q '^property float x\$' '$work/attr2.ply' && ! grep -q 'property double' '$work/attr2.ply'"
# The deviation map: parsed by the project's reader, every colour the scale's colour of its
# value (range from the file's comment), the summary's percentiles in --tsv too.
cat >"$work/check_map.awk" <<'AWK'
/^comment deviation colours:/ { range = substr($5, 2); sub(/,$/, "", range); range += 0 }
/^end_header/ { body = 1; next }
body && NF == 7 {
  t = range > 0 ? $4 / range : 0; if (t > 1) t = 1; if (t < -1) t = -1
  if (t >= 0) { r = 255; g = b = int(255 * (1 - t) + 0.5) } else { r = g = int(255 * (1 + t) + 0.5); b = 255 }
  if ($5 != r || $6 != g || $7 != b) { print "vertex " n ": " $0 " wants " r " " g " " b; bad++ }
  if ($4 > 0) positive++; if ($4 < 0) negative++; n++
}
END { if (!range || bad || !positive || !negative) { print "range " range ", " bad " bad of " n; exit 1 } }
AWK
check "the deviation map's colours match its values" bash -c "'$cli' --generate sphere --add-noise 0.3 --method taubin -q --ascii -o '$work/dev.ply' --deviation-map '$work/map.ply' && '$cli' '$work/map.ply' --method taubin --iterations 1 -q -o '$work/map2.ply' && awk -f '$work/check_map.awk' '$work/map.ply' && grep -q 'property float deviation' '$work/map2.ply'"
check "the deviation percentiles in --tsv" bash -c "'$cli' --generate sphere --add-noise 0.3 --method taubin --tsv | grep -q 'deviation_p99=[0-9.e-]*	deviation_p99_edges=[0-9.]*	deviation_max='"
exit_code "a deviation map must be PLY (exit 2)" 2 "$cli" --generate sphere --deviation-map "$work/map.off"
check "PLY properties through binary" bash -c "'$cli' '$work/attr.ply' --method laplacian --iterations 1 --binary -o '$work/attr.bin.ply' -q && grep -aq 'property uchar red' '$work/attr.bin.ply' && '$cli' '$work/attr.bin.ply' --vertex-weights '$work/zeros4.txt' --ascii -o '$work/attr3.ply' -q && sed -n '/end_header/,\$p' '$work/attr3.ply' | sed -n 2,5p | awk '{print \$7, \$8, \$9, \$10}' | cmp - <(printf '255 0 7 0.25\n1 2 3 0.5\n4 5 6 1.5\n200 100 50 3\n')"
check "a note names what another format cannot hold" bash -c "'$cli' '$work/attr.ply' --method laplacian --iterations 1 -o '$work/attr.off' 2>&1 >/dev/null | grep -q 'not written: nx, ny, nz, red, green, blue, quality, comments (.off is not the input'"
printf 'mtllib scan.mtl\no part\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 0 0 1 0.5 0.5 0.5\nvt 0 0\nvt 1 0\nvt 0 1\nvn 9 9 9\nusemtl skin\nf 1/1 3/3 2/2\nf 1/1 2/2 4/3\nusemtl bone\ng back\nf 1/1/1 4/2/1 3/3/1\nf 2/1 3/2 4/3\n' >"$work/attr.obj"
check "OBJ colours, vt, materials and groups come back" bash -c "'$cli' '$work/attr.obj' --method laplacian --iterations 1 -o '$work/attr2.obj' -q && grep -c '' '$work/attr2.obj' | grep -qx 20 && head -2 '$work/attr2.obj' | cmp - <(printf 'mtllib scan.mtl\no part\n') && grep '^v ' '$work/attr2.obj' | awk '{print \$5, \$6, \$7}' | cmp - <(printf '1 0 0\n0 1 0\n0 0 1\n0.5 0.5 0.5\n') && grep -A1 'usemtl bone' '$work/attr2.obj' | tail -1 | grep -qx 'g back' && grep -c '^vn ' '$work/attr2.obj' | grep -qx 4 && grep '^f' '$work/attr2.obj' | cmp - <(printf 'f 1/1/1 3/3/3 2/2/2\nf 1/1/1 2/2/2 4/3/4\nf 1/1/1 4/2/4 3/3/3\nf 2/1/2 3/2/3 4/3/4\n')"
must_fail "OBJ texture index out of range" "texture index 4 is outside the 3 vt lines" bash -c "printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/4\n' >'$work/badvt.obj' && exec '$cli' '$work/badvt.obj' --method taubin"
printf "COFF\n4 4 0\n${tet}" | awk 'NR <= 2 { print; next } { print $0, NR * 10, NR * 20, NR * 30, 255 }' >"$work/attr.off"
printf '3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >>"$work/attr.off"
check "COFF colours come back" bash -c "'$cli' '$work/attr.off' --method laplacian --iterations 1 -o '$work/attr2.off' -q && head -1 '$work/attr2.off' | grep -qx COFF && sed -n 3,6p '$work/attr2.off' | awk '{print \$4, \$5, \$6, \$7}' | cmp - <(printf '30 60 90 255\n40 80 120 255\n50 100 150 255\n60 120 180 255\n')"
check "upper-case extension" "$cli" "$work/a.off" --method taubin --iterations 1 -o "$work/upper.STL" -q
check "upper-case extension reads as binary STL" bash -c "[ \$(stat -c %s '$work/upper.STL') -eq \$((84 + 50 * \$(sed -n 2p '$work/a.off' | cut -d' ' -f2))) ]"
must_fail "unknown method" "unknown method 'gauss'" "$cli" "$work/a.off" --method gauss
must_fail "unknown parameter" "unknown option --sigma" "$cli" "$work/a.off" --method taubin --sigma 2
must_fail "out of bounds" "must lie in" "$cli" "$work/a.off" --method taubin --lambda 3
must_fail "not a number" "expects a number" "$cli" "$work/a.off" --method taubin --lambda abc
must_fail "bad choice" "valid options: uniform, cotangent" "$cli" "$work/a.off" --method taubin --weights fancy
must_fail "no preset" "has no preset" "$cli" "$work/a.off" --method taubin --preset paper
must_fail "no input" "give one input file" "$cli" --method taubin
must_fail "noise level not a number" "--add-noise expects a number, got 'abc'" "$cli" --generate box --add-noise abc
must_fail "integer with a suffix" "--iterations expects an integer, got '2x'" "$cli" --generate box --method taubin --iterations 2x
must_fail "negative seed" "--seed expects an integer in \[0," "$cli" --generate box --add-noise 0.1 --seed -1
must_fail "empty number" "--lambda expects a number, got ''" "$cli" --generate box --method taubin --lambda ''
check "choice by index" "$cli" --generate box --method taubin --weights 1 -q
check "help names the library's default method" grep -q "default: the library's, gradient-nlm" "$work/help"

echo "$fails failed"
[ "$fails" -eq 0 ]
