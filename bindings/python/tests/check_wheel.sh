#!/usr/bin/env bash
# Builds the wheel with scripts/build_wheel.sh, then, for each PYTHON that can make a venv with
# pip: a fresh venv without the system's site packages (so no numpy: the numpy tests must skip),
# pip install --no-index of the wheel, a denoise run from an empty folder with LD_LIBRARY_PATH,
# MESHDENOISE_LIBRARY and PYTHONPATH unset that must load the library inside the installed
# package, and the unittest suite on the installed package.
# Usage: check_wheel.sh BUILD_DIR WORK_DIR PYTHON_SOURCE_DIR PYTHON...
set -euo pipefail
build=$1 work=$2 source=$3
shift 3
root=$(cd "$source/../.." && pwd)

rm -rf "$work"
mkdir -p "$work/run"
wheel=$("$root/scripts/build_wheel.sh" "$build" "$work/dist")
echo "built $wheel"
# The licences travel with the wheel: LICENSE and THIRD-PARTY.md (the C++ runtime and Eigen in
# the bundled library) in its .dist-info, beside the library itself.
if command -v unzip >/dev/null; then listing=$(unzip -l "$wheel"); else listing=$(python3 -m zipfile -l "$wheel"); fi
for member in 'meshdenoise-[0-9.]*\.dist-info/LICENSE' 'meshdenoise-[0-9.]*\.dist-info/THIRD-PARTY\.md' \
              'meshdenoise/libmeshdenoise\.so\.0' 'meshdenoise/libmeshdenoise-io\.so\.0'; do
  grep -Eq "(^|[[:space:]])$member([[:space:]]|$)" <<<"$listing" ||
    { echo "$listing" >&2; echo "FAIL: the wheel has no $member" >&2; exit 1; }
done
echo "wheel carries LICENSE and THIRD-PARTY.md in its .dist-info"
# The tests and the example they run, apart from the sources (no in-place package beside them).
mkdir "$work/src"
cp -r "$source/tests" "$source/example.py" "$work/src/"

unset LD_LIBRARY_PATH MESHDENOISE_LIBRARY PYTHONPATH
export PIP_NO_INDEX=1 PIP_DISABLE_PIP_VERSION_CHECK=1 PYTHONDONTWRITEBYTECODE=1

denoise='
import os, meshdenoise
bundled = os.path.join(os.path.dirname(meshdenoise.__file__), "libmeshdenoise.so.0")
assert meshdenoise.library_path() == bundled, (meshdenoise.library_path(), bundled)
v = [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0], [-1.0, -1.0, -1.0]]
t = [[0, 1, 2], [0, 3, 1], [1, 3, 2], [0, 2, 3]]
out = meshdenoise.denoise(v, t, "taubin")
assert len(out) == 4 and out != v
from meshdenoise import _capi
io = os.path.join(os.path.dirname(meshdenoise.__file__), "libmeshdenoise-io.so.0")
assert _capi.io_lib()._name == io, (_capi.io_lib()._name, io)
print("wheel package", meshdenoise.__file__, "loaded", meshdenoise.library_path(), "and", io)
'

checked=0 index=0
for python in "$@"; do
  index=$((index + 1))
  venv=$work/venv-$index
  if ! "$python" -m venv "$venv" >/dev/null 2>&1; then
    echo "note: $python cannot create a venv with pip (Debian: python3-venv); skipped"
    continue
  fi
  echo "== $python ($("$python" --version 2>&1)) in a fresh venv"
  grep -qx 'include-system-site-packages = false' "$venv/pyvenv.cfg" ||
    { echo "FAIL: $venv sees the system's site packages" >&2; exit 1; }
  if "$venv/bin/python" -c 'import numpy' 2>/dev/null; then
    echo "FAIL: numpy is importable in the fresh venv $venv" >&2
    exit 1
  fi
  "$venv/bin/python" -m pip install --no-index -q "$wheel"
  (cd "$work/run" && "$venv/bin/python" -c "$denoise")
  log=$work/unittest-$index.log
  if ! (cd "$work/run" && "$venv/bin/python" -m unittest discover -s "$work/src/tests" -v) \
       >"$log" 2>&1; then
    cat "$log" >&2
    echo "FAIL: the unit tests failed on the wheel in $venv" >&2
    exit 1
  fi
  tail -n 3 "$log"
  grep -q "skipped 'numpy is not installed" "$log" ||
    { echo "FAIL: the numpy tests did not report skipping ($log)" >&2; exit 1; }
  checked=$((checked + 1))
done
[ "$checked" -gt 0 ] || { echo "FAIL: none of [$*] could create a venv" >&2; exit 1; }
echo "python wheel ok ($checked interpreters)"
