#!/usr/bin/python3
"""Trains the fusion's model (src/methods/fusion.hpp) and writes it as C++.

Data: every mesh of bench/fusion/training_meshes.txt (CGAL's data meshes, disjoint from the
benchmark's and the held-out meshes of bench/ablation.py, and shapes made in code) under noise
of levels --levels x mean edge of the kinds isotropic, normal and scanner (the CLI's
--noise-direction), plus the clean mesh itself. For each case the library's own tool
meshdenoise-fusion-data runs the candidates and computes the face features exactly as the
default does, with the clean face normals. The meshes listed under "# validation" are never
trained on: their error is the model's validation error on meshes it never saw.

Model: features standardised, an MLP (--hidden units, two hidden layers, ReLU), a softmax
over the candidates; the fused normal of a face is the normalised weighted sum of the
candidates' normals, and the loss is its mean angle to the clean normal (the benchmark's
MSAE), each case weighted by 1 / (its best candidate's error + 0.5 deg). Trained in float64 with torch (Debian's python3-torch) by Adam, deterministic for a
seed. The freeform shape's fixed weights are fitted the same way on the freeform training
meshes, as five logits.

Writes src/methods/fusion_model_weights.cpp (the model) and tests/fusion_model_reference.hpp
(features of validation faces and torch's weights for them: tests/test_fusion.cpp checks the
C++ inference against them), and bench/results/fusion_training.md (the data, the validation
table, the time).

usage: bench/train_fusion.py [--meshes DIR] [--tool build/src/tools/meshdenoise-fusion-data]
                             [--levels 0.05,0.1,0.2,0.3,0.45,0.6] [--faces 3000] [--epochs 40]
                             [--hidden 32] [--batch 4096] [--rate 0.01] [--jobs 2]
                             [--cache DIR]
"""
import argparse
import concurrent.futures
import hashlib
import os
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LIST = os.path.join(ROOT, "bench/fusion/training_meshes.txt")
MODEL_CPP = os.path.join(ROOT, "src/methods/fusion_model_weights.cpp")
REFERENCE_HPP = os.path.join(ROOT, "tests/fusion_model_reference.hpp")
REPORT = os.path.join(ROOT, "bench/results/fusion_training.md")
CANDIDATES = ["input", "adapted filter", "first round", "taubin", "laplacian"]
KINDS = ["isotropic", "normal", "scanner"]


def read_list(path):
    """{'freeform': [...], 'prismatic': [...], 'validation': [...]} from the sectioned list."""
    sections, current = {}, None
    for line in open(path):
        line = line.strip()
        if line.startswith("# ") and line[2:].split()[0] in ("freeform", "prismatic", "validation"):
            current = line[2:].split()[0]
            sections[current] = []
        elif line and not line.startswith("#"):
            sections[current].append(line)
    return sections


def source_of(name, meshes):
    return name if name.startswith("generate:") else os.path.join(meshes, name + ".off")


def run_case(tool, source, level, kind, seed, out):
    if not os.path.exists(out):
        subprocess.run([tool, source, str(level), kind, str(seed), out + ".part"], check=True,
                       capture_output=True)
        os.replace(out + ".part", out)
    with open(out, "rb") as f:
        faces, width, count = np.frombuffer(f.read(12), dtype=np.int32)
        features = np.frombuffer(f.read(4 * faces * width), dtype=np.float32).reshape(faces, width)
        normals = np.frombuffer(f.read(4 * faces * count * 3), dtype=np.float32).reshape(
            faces, count, 3)
        clean = np.frombuffer(f.read(4 * faces * 3), dtype=np.float32).reshape(faces, 3)
    return features, normals, clean


def cases(names, levels):
    for name in names:
        yield name, 0.0, "isotropic"
        for kind in KINDS:
            for level in levels:
                yield name, level, kind


def gather(args, names, faces_per_case):
    """Features, candidate normals, clean normals and a case index, faces sampled per case."""
    jobs = []
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        for name, level, kind in cases(names, args.levels):
            seed = int(hashlib.sha1(f"{name}{level}{kind}".encode()).hexdigest()[:8], 16)
            out = os.path.join(args.cache, f"{name.replace(':', '_')}-{kind}-{level}.bin")
            jobs.append(((name, level, kind), pool.submit(
                run_case, args.tool, source_of(name, args.meshes), level, kind, seed, out)))
        parts = []
        for index, (case, job) in enumerate(jobs):
            features, normals, clean = job.result()
            rng = np.random.default_rng(index)
            keep = np.arange(len(features))
            if faces_per_case and len(keep) > faces_per_case:
                keep = np.sort(rng.choice(len(keep), faces_per_case, replace=False))
            parts.append((case, features[keep], normals[keep], clean[keep]))
    return parts


def stack(parts):
    """Features, candidate normals, clean normals, and per face its case's weight in the loss:
    1 / (the case's error of its best denoiser + 0.5 deg), so that every case counts by its
    error relative to what the candidates reach (as the benchmark compares methods case by
    case), not heavy noise's large angles alone."""
    x = np.concatenate([p[1] for p in parts]).astype(np.float64)
    n = np.concatenate([p[2] for p in parts]).astype(np.float64)
    c = np.concatenate([p[3] for p in parts]).astype(np.float64)
    weight = []
    for _, _, normals, clean in parts:
        dots = np.clip(np.einsum("fkc,fc->fk", normals, clean), -1.0, 1.0)
        best = np.arccos(dots).mean(0)[1:].min()
        weight.append(np.full(len(clean), 1.0 / (best + np.radians(0.5))))
    return x, n, c, np.concatenate(weight)


def angles(torch, weights, normals, clean):
    fused = (weights.unsqueeze(-1) * normals).sum(1)
    cross = torch.linalg.cross(fused, clean).norm(dim=1)
    return torch.atan2(cross + 1e-12, (fused * clean).sum(1))


class Mlp:
    def __init__(self, torch, inputs, hidden, outputs, mean, scale):
        torch.manual_seed(1)
        self.torch = torch
        self.mean = torch.tensor(mean)
        self.scale = torch.tensor(scale)
        sizes = [inputs, hidden, hidden, outputs]
        self.layers = [torch.nn.Linear(a, b, dtype=torch.float64) for a, b in zip(sizes, sizes[1:])]
        with torch.no_grad():  # start at the adapted filter alone
            self.layers[-1].weight.mul_(0.1)
            self.layers[-1].bias.zero_()
            self.layers[-1].bias[1] = 2.0

    def parameters(self):
        return [p for layer in self.layers for p in layer.parameters()]

    # --ablate: a candidate left out gets no weight (its logit pushed to -inf).
    dropped = None

    def __call__(self, x):
        h = (x - self.mean) * self.scale
        for i, layer in enumerate(self.layers):
            h = layer(h)
            if i + 1 < len(self.layers):
                h = self.torch.relu(h)
        if self.dropped is not None:
            h = h.clone()
            h[:, self.dropped] = -1e30
        return self.torch.softmax(h, dim=1)


def train(torch, model, parameters, x, n, c, weight, epochs, batch, rate):
    optimiser = torch.optim.Adam(parameters, lr=rate)
    schedule = torch.optim.lr_scheduler.CosineAnnealingLR(optimiser, epochs)
    generator = torch.Generator().manual_seed(2)
    for epoch in range(epochs):
        order = torch.randperm(len(x), generator=generator)
        total = 0.0
        for start in range(0, len(x), batch):
            pick = order[start:start + batch]
            loss = (angles(torch, model(x[pick]), n[pick], c[pick]) * weight[pick]).mean()
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            total += loss.item() * len(pick)
        schedule.step()
        print(f"epoch {epoch + 1:3d}: weighted loss {total / len(x):.4f}",
              file=sys.stderr, flush=True)


def per_case_errors(torch, model, parts):
    """Per case: the fused MSAE, each candidate's, and the per-face oracle's, in degrees."""
    rows = []
    with torch.no_grad():
        for case, features, normals, clean in parts:
            x = torch.tensor(features.astype(np.float64))
            n = torch.tensor(normals.astype(np.float64))
            c = torch.tensor(clean.astype(np.float64))
            fused = angles(torch, model(x), n, c).mean().item()
            each = [angles(torch, torch.nn.functional.one_hot(
                torch.full((len(x),), k), len(CANDIDATES)).double(), n, c) for k in range(len(CANDIDATES))]
            oracle = torch.stack(each).min(0).values.mean().item()
            rows.append((case, np.degrees(fused), [np.degrees(e.mean().item()) for e in each],
                         np.degrees(oracle)))
    return rows


def c_array(name, values):
    body = ", ".join(f"{v:.17g}" for v in np.asarray(values, dtype=np.float64).ravel())
    return f"const double {name}[{np.asarray(values).size}] = {{{body}}};\n"


def write_model(model, freeform, summary):
    layers = model.layers
    lines = ["// clang-format off\n",
             "// Generated by bench/train_fusion.py: do not edit (re-run the script).\n",
             "// " + summary.replace("\n", "\n// ") + "\n",
             '#include "methods/fusion_model.hpp"\n\nnamespace mdn::fusion_model {\nnamespace {\n\n',
             c_array("kMean", model.mean.numpy()), c_array("kScale", model.scale.numpy())]
    for i, layer in enumerate(layers):
        lines.append(c_array(f"kWeights{i}", layer.weight.detach().numpy()))
        lines.append(c_array(f"kBias{i}", layer.bias.detach().numpy()))
    lines.append(c_array("kFreeform", freeform))
    lines.append(f"const Layer kLayers[{len(layers)}] = {{" + ", ".join(
        f"{{{l.in_features}, {l.out_features}, kWeights{i}, kBias{i}}}"
        for i, l in enumerate(layers)) + "};\n\n} // namespace\n\n")
    text = summary.replace("\\", "\\\\").replace('"', '\\"').replace("\n", " ")
    lines.append(f"const Model kModel = {{{layers[0].in_features}, kMean, kScale, {len(layers)}, "
                 f"kLayers, {layers[-1].out_features}, kFreeform,\n"
                 f"                       \"{text}\"}};\n\n}} // namespace mdn::fusion_model\n"
                 "// clang-format on\n")
    with open(MODEL_CPP, "w") as f:
        f.write("".join(lines))


def write_reference(torch, model, features):
    with torch.no_grad():
        weights = model(torch.tensor(features.astype(np.float64))).numpy()
    inputs = ", ".join(f"{v:.9g}" for v in features.ravel())
    outputs = ", ".join(f"{v:.17g}" for v in weights.ravel())
    with open(REFERENCE_HPP, "w") as f:
        f.write("// Generated by bench/train_fusion.py: do not edit. Faces of validation meshes\n"
                "// (their features, float32) and the weights torch's float64 forward pass gives\n"
                "// them: tests/test_fusion.cpp checks the C++ inference against these.\n"
                "#pragma once\n\n// clang-format off\n"
                f"constexpr int kReferenceFaces = {len(features)};\n"
                f"constexpr float kReferenceFeatures[] = {{{inputs}}};\n"
                f"constexpr double kReferenceWeights[] = {{{outputs}}};\n"
                "// clang-format on\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--meshes", default=os.path.join(ROOT, ".cache/data/training"))
    ap.add_argument("--tool", default=os.path.join(ROOT, "build/src/tools/meshdenoise-fusion-data"))
    ap.add_argument("--levels", default="0.05,0.1,0.2,0.3,0.45,0.6")
    ap.add_argument("--faces", type=int, default=3000, help="faces sampled per training case")
    ap.add_argument("--epochs", type=int, default=40)
    ap.add_argument("--hidden", type=int, default=32)
    ap.add_argument("--batch", type=int, default=4096)
    ap.add_argument("--rate", type=float, default=1e-2, help="Adam's initial learning rate")
    ap.add_argument("--jobs", type=int, default=os.cpu_count())
    ap.add_argument("--cache", default=os.path.join(ROOT, ".cache/fusion"))
    ap.add_argument("--ablate", action="store_true",
                    help="what each candidate buys: a model trained once without each "
                         "(bench/results/fusion_ablation.md); writes no model")
    ap.add_argument("--untrained", action="store_true",
                    help="write a model that always picks the adapted filter (bootstrapping)")
    args = ap.parse_args()
    args.levels = [float(v) for v in args.levels.split(",")]
    import torch
    torch.set_num_threads(args.jobs)
    width = 57
    if args.untrained:
        model = Mlp(torch, width, args.hidden, len(CANDIDATES), np.zeros(width), np.ones(width))
        for layer in model.layers:
            torch.nn.init.zeros_(layer.weight)
        write_model(model, [0, 2, 0, 0, 0], "untrained: the adapted filter alone")
        return
    os.makedirs(args.cache, exist_ok=True)
    sections = read_list(LIST)
    started = time.time()
    training = gather(args, sections["freeform"] + sections["prismatic"], args.faces)
    validation = gather(args, sections["validation"], 0)
    data_seconds = time.time() - started
    x, n, c, weight = stack(training)
    mean, scale = x.mean(0), 1.0 / np.maximum(x.std(0), 1e-6)
    if args.ablate:
        ablate(torch, args, x, n, c, weight, mean, scale, validation)
        return
    model = Mlp(torch, x.shape[1], args.hidden, n.shape[1], mean, scale)
    tx, tn, tc = torch.tensor(x), torch.tensor(n), torch.tensor(c)
    train(torch, model, model.parameters(), tx, tn, tc, torch.tensor(weight), args.epochs,
          args.batch, args.rate)

    # Freeform: five logits, fitted on the freeform training meshes' noisy cases.
    free = [p for p in training if p[0][0] in sections["freeform"]]
    fx, fn, fc, _ = stack(free)
    pick = np.random.default_rng(4).choice(len(fn), min(len(fn), 200000), replace=False)
    fn, fc = fn[pick], fc[pick]
    logits = torch.zeros(len(CANDIDATES), dtype=torch.float64, requires_grad=True)
    constant = lambda rows: torch.softmax(logits, 0).expand(len(rows), -1)
    ftn, ftc = torch.tensor(fn), torch.tensor(fc)
    optimiser = torch.optim.Adam([logits], lr=0.05)
    for _ in range(200):
        loss = angles(torch, constant(ftn), ftn, ftc).mean()
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
    train_seconds = time.time() - started - data_seconds

    rows = per_case_errors(torch, model, validation)
    summary = (f"Trained on {len(sections['freeform']) + len(sections['prismatic'])} meshes "
               f"(bench/fusion/training_meshes.txt), {len(training)} cases, {len(x)} faces; "
               f"validated on {len(sections['validation'])} meshes it never saw. "
               f"Command: bench/train_fusion.py --levels {','.join(map(str, args.levels))} "
               f"--faces {args.faces} --epochs {args.epochs} --hidden {args.hidden} --batch {args.batch} --rate {args.rate}.")
    write_model(model, logits.detach().numpy(), summary)
    rng = np.random.default_rng(3)
    vx = np.concatenate([p[1] for p in validation])
    write_reference(torch, model, vx[rng.choice(len(vx), 16, replace=False)])
    write_report(rows, summary, data_seconds, train_seconds, logits)


def relative_error(rows):
    """Mean over the validation cases of (fused error + 0.5 deg) over (the case's best single
    candidate's + 0.5 deg): 1 = as good as choosing the best candidate for the whole mesh by
    looking at the clean one, below 1 = better (the loss's weighting, bench/train_fusion.py)."""
    return np.mean([(fused + 0.5) / (min(each) + 0.5) for _, fused, each, _ in rows])


def ablate(torch, args, x, n, c, weight, mean, scale, validation):
    tensors = [torch.tensor(a) for a in (x, n, c, weight)]
    lines = ["# What each candidate of the fusion buys", "",
             "Each row: a model trained as bench/train_fusion.py trains the default's, with one "
             "candidate left out. Validation (the six meshes never trained on): the fused "
             "normals' error before the reconstruction, mean of the cases' (error + 0.5 deg) over "
             "(their best single candidate's + 0.5 deg), and the mean error in degrees. Command: "
             f"`bench/train_fusion.py --ablate --faces {args.faces} --epochs {args.epochs}`.", "",
             "| left out | error / best candidate | mean deg |", "|---|---|---|"]
    for dropped in [None] + list(range(len(CANDIDATES))):
        model = Mlp(torch, x.shape[1], args.hidden, n.shape[1], mean, scale)
        model.dropped = dropped
        train(torch, model, model.parameters(), *tensors[:3], tensors[3], args.epochs,
              args.batch, args.rate)
        rows = per_case_errors(torch, model, validation)
        name = "nothing" if dropped is None else CANDIDATES[dropped]
        lines.append(f"| {name} | {relative_error(rows):.3f} | {np.mean([r[1] for r in rows]):.2f} |")
        print(lines[-1], flush=True)
    with open(os.path.join(ROOT, "bench/results/fusion_ablation.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def write_report(rows, summary, data_seconds, train_seconds, logits):
    lines = ["# The fusion model's training", "", summary, "",
             f"Data {data_seconds:.0f} s, training {train_seconds:.0f} s (2 cores). "
             "Validation: mean face-normal error (degrees) of the fused normals before the "
             "reconstruction, against each candidate alone and the per-face oracle (the best "
             "candidate of every face, chosen by looking at the clean mesh).", "",
             "| mesh | kind | sigma | fused | " + " | ".join(CANDIDATES) + " | oracle |",
             "|---|---|---|---|" + "---|" * len(CANDIDATES) + "---|"]
    for (name, level, kind), fused, each, oracle in rows:
        lines.append(f"| {name} | {kind} | {level} | {fused:.2f} | " +
                     " | ".join(f"{e:.2f}" for e in each) + f" | {oracle:.2f} |")
    fused = np.mean([r[1] for r in rows])
    each = np.mean([r[2] for r in rows], axis=0)
    best = np.mean([min(r[2][1:]) for r in rows])
    relative = relative_error(rows)
    wins = sum(r[1] <= min(r[2]) for r in rows)
    lines += ["", f"Mean: fused {fused:.3f}, " + ", ".join(
        f"{name} {e:.3f}" for name, e in zip(CANDIDATES, each)) +
        f"; best single denoiser per case {best:.3f}. The fused normals are at or below every "
        f"candidate in {wins} of {len(rows)} cases; (their error + 0.5 deg) over (the case's best "
        f"candidate's + 0.5 deg) is {relative:.3f} on average.", "",
        "Freeform weights: " + ", ".join(f"{name} {w:.3f}" for name, w in zip(
            CANDIDATES, np.exp(logits.detach().numpy()) / np.exp(logits.detach().numpy()).sum()))]
    os.makedirs(os.path.dirname(REPORT), exist_ok=True)
    with open(REPORT, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines[-3:]))


if __name__ == "__main__":
    main()
