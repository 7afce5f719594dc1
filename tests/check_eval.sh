#!/usr/bin/env bash
# meshdenoise-eval on meshes made by the CLI: the JSON parses, a mesh is at distance 0 from
# itself, gradient-nlm brings the noisy box closer to the clean surface, volumes stay near 1,
# and meshes with other connectivity are refused with a clear message.
# usage: check_eval.sh MESHDENOISE MESHDENOISE_EVAL
set -euo pipefail
cli=$1 eval_tool=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$cli" --generate box --add-noise 0.2 --seed 1 --clean-output "$work/clean.off" \
       --noisy-output "$work/noisy.off" -o "$work/denoised.off" -q >/dev/null
"$eval_tool" "$work/clean.off" "$work/clean.off" --json >"$work/self.json"
"$eval_tool" "$work/clean.off" "$work/noisy.off" --json >"$work/noisy.json"
"$eval_tool" "$work/clean.off" "$work/denoised.off" --noisy "$work/noisy.off" --json >"$work/denoised.json"
text=$("$eval_tool" "$work/clean.off" "$work/denoised.off" --noisy "$work/noisy.off") # no pipe: SIGPIPE
grep -q "point to surface" <<<"$text"

python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
self_, noisy, denoised = (json.load(open(f"{work}/{n}.json")) for n in ("self", "noisy", "denoised"))
checks = [
    ("self: p2s 0", self_["p2s_mean"] == 0 and self_["p2s_max"] == 0),
    ("self: vertex distance 0", self_["vertex_distance_max"] == 0),
    ("self: volume ratio 1", self_["volume_ratio"] == 1),
    ("self: normal error 0", self_["normal_error_deg"] == 0),
    ("noisy: p2s > 0", noisy["p2s_mean"] > 0),
    ("p2s never above the vertex distance", denoised["p2s_mean"] <= denoised["vertex_distance_mean"]),
    ("max vertex distance >= mean", denoised["vertex_distance_max"] >= denoised["vertex_distance_mean"]),
    ("denoised closer to the clean surface than noisy", denoised["p2s_mean"] < noisy["p2s_mean"]),
    ("denoised normals better than noisy", denoised["normal_error_deg"] < noisy["normal_error_deg"]),
    ("volume ratio near 1", abs(denoised["volume_ratio"] - 1) < 0.01),
    ("method noise against the noisy input", denoised["method_noise_against"] == "noisy"
     and denoised["method_noise"] > 0),
    ("diagonal of the unit box", abs(denoised["bbox_diagonal"] - 3 ** 0.5) < 1e-6),
]
failed = [name for name, ok in checks if not ok]
for name, ok in checks:
    print(("ok   " if ok else "FAIL ") + name)
sys.exit(1 if failed else 0)
PY

"$cli" --generate sphere -o "$work/sphere.off" --method taubin -q >/dev/null
if "$eval_tool" "$work/clean.off" "$work/sphere.off" 2>"$work/err"; then
  echo "FAIL other connectivity accepted"; exit 1
fi
grep -q "do not share their connectivity" "$work/err" && echo "ok   other connectivity refused"
