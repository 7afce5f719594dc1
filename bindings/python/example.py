import math
import random

import meshdenoise

# A UV sphere of radius 1: the two poles, then n - 1 rings of m vertices.
n, m = 24, 48
vertices = [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]] + [
    [math.sin(math.pi * i / n) * math.cos(2 * math.pi * j / m),
     math.sin(math.pi * i / n) * math.sin(2 * math.pi * j / m), math.cos(math.pi * i / n)]
    for i in range(1, n) for j in range(m)]
ring = [[2 + (i - 1) * m + j % m for j in range(m + 1)] for i in range(1, n)]  # ring[i - 1][j]
triangles = [[0, ring[0][j], ring[0][j + 1]] for j in range(m)]
triangles += [[1, ring[-1][j + 1], ring[-1][j]] for j in range(m)]
for a, b in zip(ring, ring[1:]):
    triangles += [t for j in range(m) for t in ([a[j], b[j], b[j + 1]], [a[j], b[j + 1], a[j + 1]])]

random.seed(1)
noisy = [[c + random.gauss(0, 0.01) for c in p] for p in vertices]
smooth = meshdenoise.denoise(noisy, triangles)  # gradient-nlm; or e.g. "taubin", iterations=20


def error(points):  # mean distance to the unit sphere
    return sum(abs(math.dist(p, (0, 0, 0)) - 1) for p in points) / len(points)


print(f"mean distance to the sphere: noisy {error(noisy):.4f}, denoised {error(smooth):.4f}")
