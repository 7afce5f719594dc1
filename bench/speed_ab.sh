#!/bin/sh
# Two builds of the CLI timed against each other, runs alternated (the VM's spread is up to 20%
# from minute to minute, so only runs side by side compare): the default on the Fandisk (7 runs
# each), Taubin on the armadillo subdivided 3 times (1.66M vertices, 3 runs each), the default
# there (2 runs each, with the whole process's peak RSS and the normal error). Prints one line
# per run: build, seconds (the CLI's `seconds`: the library's time) [, peak KB, normal error].
#
# usage: bench/speed_ab.sh BASE_CLI NEW_CLI [MESHES_DIR]   (e.g. an older commit's build as BASE)
set -eu
base=$1 new=$2 meshes=${3:-$(dirname "$0")/../.cache/data/meshes}
field() { tr '\t' '\n' | grep -E "^$1=" | cut -d= -f2; }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
run_pair() { # count, then the CLI arguments
    count=$1
    shift
    i=0
    while [ "$i" -lt "$count" ]; do
        for build in base new; do
            cli=$base
            [ "$build" = new ] && cli=$new
            /usr/bin/time -o "$scratch/time" -f "%M" "$cli" "$@" --tsv -q > "$scratch/out"
            echo "$build $(field seconds < "$scratch/out") $(cat "$scratch/time") $(field normal_error_deg < "$scratch/out")"
        done
        i=$((i + 1))
    done
}
echo "# Fandisk, default: build seconds peak-KB normal-error"
run_pair 7 "$meshes/fandisk.off" --add-noise 0.2 --seed 1
echo "# armadillo x3 (1.66M vertices), Taubin"
run_pair 3 "$meshes/armadillo.off" --subdivide 3 --add-noise 0.2 --seed 1 --method taubin
echo "# armadillo x3 (1.66M vertices), default"
run_pair 2 "$meshes/armadillo.off" --subdivide 3 --add-noise 0.2 --seed 1
