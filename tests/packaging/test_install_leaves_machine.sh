#!/usr/bin/env bash
# The Debian install test leaves the machine as it found it (root only):
#  1. scripts/build_deb.sh --install-test installs the packages, runs the consumers against
#     /usr and purges exactly what it brought: the installed package list is the same after;
#  2. with a user's own meshdenoise-tools installed (a stand-in package built here), it does
#     not replace or remove it: it skips, and the user's package is still there, same version.
# Usage: tests/packaging/test_install_leaves_machine.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
installed() {
  dpkg-query -W -f='${binary:Package} ${Version} ${db:Status-Status}\n' 2>/dev/null | awk '$3 == "installed"' | sort
}
installed >"$work/before"
"$root/scripts/build_deb.sh" --install-test
installed >"$work/after"
if ! cmp -s "$work/before" "$work/after"; then
  echo "FAIL: the install test changed the installed packages:"; diff "$work/before" "$work/after"; exit 1
fi
echo "ok   the install test purged exactly what it brought"

mkdir -p "$work/user/DEBIAN" "$work/user/usr/share/doc/meshdenoise-tools"
echo "a user's own build" >"$work/user/usr/share/doc/meshdenoise-tools/marker"
printf 'Package: meshdenoise-tools\nVersion: 0.0.1-user\nArchitecture: all\nMaintainer: a user <user@example.org>\nDescription: a stand-in for a user'"'"'s own package\n' \
  >"$work/user/DEBIAN/control"
dpkg-deb --root-owner-group --build "$work/user" "$work/user.deb" >/dev/null
dpkg -i "$work/user.deb" >/dev/null
cleanup_user() { dpkg --purge meshdenoise-tools >/dev/null 2>&1 || true; rm -rf "$work"; }
trap cleanup_user EXIT
installed >"$work/with-user"
"$root/scripts/build_deb.sh" --install-test | tee "$work/log"
grep -q "install-test skipped" "$work/log" || { echo "FAIL: the install test did not skip"; exit 1; }
installed >"$work/after-user"
if ! cmp -s "$work/with-user" "$work/after-user"; then
  echo "FAIL: the install test touched a user's packages:"; diff "$work/with-user" "$work/after-user"; exit 1
fi
[ -f /usr/share/doc/meshdenoise-tools/marker ] || { echo "FAIL: the user's package lost its files"; exit 1; }
echo "ok   a user's own meshdenoise package is kept"
