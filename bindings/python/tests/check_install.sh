#!/usr/bin/env bash
# Installs the Python package offline with pip and uses the installed copies:
#  1. pip install --target DIR, with MESHDENOISE_LIBRARY naming the built library;
#  2. cmake --install into a prefix, pip install --prefix into the same prefix, and the whole
#     unittest suite run on that installed package with MESHDENOISE_LIBRARY unset, so the
#     binding must find the installed library through its prefix lookup.
# Usage: check_install.sh CMAKE BUILD_DIR WORK_DIR PYTHON_SOURCE_DIR BUILT_LIBRARY PYTHON...
# The first PYTHON with pip, setuptools and wheel is used; if none has them the test fails.
set -euo pipefail
cmake=$1 build=$2 work=$3 source=$4 library=$5
shift 5

python=
for candidate in "$@"; do
  if "$candidate" -m pip --version >/dev/null 2>&1 &&
     "$candidate" -c 'import setuptools, wheel' >/dev/null 2>&1; then
    python=$candidate
    break
  fi
  echo "note: $candidate lacks pip, setuptools or wheel; trying the next interpreter"
done
if [ -z "$python" ]; then
  echo "FAIL: none of [$*] has pip + setuptools + wheel (Debian: python3-pip python3-setuptools python3-wheel)" >&2
  exit 1
fi
echo "using $python ($("$python" --version 2>&1))"

rm -rf "$work"
mkdir -p "$work"
# pip builds in the source tree (build/, *.egg-info): build from a copy, not from the repository.
mkdir "$work/src"
cp -r "$source/meshdenoise" "$source/tests" "$source/pyproject.toml" "$source/README.md" \
      "$source/example.py" "$work/src/"
find "$work/src" -name __pycache__ -prune -exec rm -rf {} +

export PIP_NO_INDEX=1 PIP_DISABLE_PIP_VERSION_CHECK=1 PYTHONDONTWRITEBYTECODE=1
pip_install=("$python" -m pip install --no-build-isolation --no-deps --root-user-action=ignore -q)
unset PYTHONPATH MESHDENOISE_LIBRARY

tiny='
import meshdenoise, sys
assert meshdenoise.__file__.startswith(sys.argv[1]), meshdenoise.__file__
assert meshdenoise.library_path().startswith(sys.argv[2]), meshdenoise.library_path()
v = [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0], [-1.0, -1.0, -1.0]]
t = [[0, 1, 2], [0, 3, 1], [1, 3, 2], [0, 2, 3]]
out = meshdenoise.denoise(v, t, "taubin")
assert len(out) == 4 and out != v
print("installed package", meshdenoise.__file__, "on", meshdenoise.library_path(), "ok")
'

# 1. --target, library named by MESHDENOISE_LIBRARY.
"${pip_install[@]}" --target "$work/target" "$work/src"
(cd "$work" && PYTHONPATH="$work/target" MESHDENOISE_LIBRARY="$library" \
   "$python" -c "$tiny" "$work/target" "$library")

# 2. --prefix next to the installed C library, found through the package's location.
"$cmake" --install "$build" --prefix "$work/prefix" >/dev/null
"${pip_install[@]}" --prefix "$work/prefix" "$work/src"
init=$(find "$work/prefix" -path '*-packages/meshdenoise/__init__.py' -print -quit)
[ -n "$init" ] || { echo "FAIL: pip --prefix installed no meshdenoise package" >&2; exit 1; }
site=$(dirname "$(dirname "$init")")
(cd "$work" && PYTHONPATH="$site" "$python" -c "$tiny" "$site" "$work/prefix")
(cd "$work" && PYTHONPATH="$site" "$python" -m unittest discover -s "$work/src/tests")
echo "python install ok"
