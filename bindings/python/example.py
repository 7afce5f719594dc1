import math
import random

import meshdenoise

# A UV sphere of radius 1: two poles and n - 1 rings of m vertices; v(i, j) is vertex j of ring i.
n, m = 24, 48
rings = [(math.sin(math.pi * i / n), math.cos(math.pi * i / n)) for i in range(1, n)]
vertices = [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]] + [
    [s * math.cos(2 * math.pi * j / m), s * math.sin(2 * math.pi * j / m), c]
    for s, c in rings for j in range(m)]
v = lambda i, j: 2 + (i - 1) * m + j % m  # noqa: E731
triangles = [[0, v(1, j), v(1, j + 1)] for j in range(m)]
triangles += [[1, v(n - 1, j + 1), v(n - 1, j)] for j in range(m)]
triangles += [t for i in range(1, n - 1) for j in range(m) for t in (
    [v(i, j), v(i + 1, j), v(i + 1, j + 1)], [v(i, j), v(i + 1, j + 1), v(i, j + 1)])]

random.seed(1)
noisy = [[c + random.gauss(0, 0.01) for c in p] for p in vertices]
smooth = meshdenoise.denoise(noisy, triangles)  # gradient-nlm; or e.g. "taubin", iterations=20

error = lambda points: sum(abs(math.dist(p, (0, 0, 0)) - 1) for p in points) / len(points)  # noqa
print(f"mean distance to the sphere: noisy {error(noisy):.4f}, denoised {error(smooth):.4f}")
