/* A C program built against the installed library with pkg-config:
 *   cc consumer.c $(pkg-config --cflags --libs meshdenoise)
 * It denoises a noisy octahedron-like sphere and checks that it moved towards the sphere. */
#include <meshdenoise/meshdenoise.h>

#include <math.h>
#include <stdio.h>

int main(void) {
    enum { RINGS = 24, SEGMENTS = 48 };
    static double xyz[3 * (2 + (RINGS - 1) * SEGMENTS)];
    static uint32_t tris[3 * (2 * SEGMENTS * (RINGS - 1))];
    size_t nv = 0, nt = 0;
    const double pi = acos(-1.0);
    xyz[3 * nv + 2] = 1.0, nv++;  /* north pole */
    xyz[3 * nv + 2] = -1.0, nv++; /* south pole */
    for (int r = 1; r < RINGS; ++r)
        for (int s = 0; s < SEGMENTS; ++s) {
            double theta = pi * r / RINGS, phi = 2 * pi * s / SEGMENTS;
            double bump = 1.0 + 0.02 * (((r * 7 + s * 13) % 5) - 2); /* deterministic noise */
            xyz[3 * nv] = bump * sin(theta) * cos(phi);
            xyz[3 * nv + 1] = bump * sin(theta) * sin(phi);
            xyz[3 * nv + 2] = bump * cos(theta);
            nv++;
        }
#define V(r, s) (uint32_t)(2 + ((r)-1) * SEGMENTS + ((s) % SEGMENTS))
    for (int s = 0; s < SEGMENTS; ++s) {
        tris[3 * nt] = 0, tris[3 * nt + 1] = V(1, s), tris[3 * nt + 2] = V(1, s + 1), nt++;
        tris[3 * nt] = 1, tris[3 * nt + 1] = V(RINGS - 1, s + 1),
                 tris[3 * nt + 2] = V(RINGS - 1, s), nt++;
    }
    for (int r = 1; r < RINGS - 1; ++r)
        for (int s = 0; s < SEGMENTS; ++s) {
            tris[3 * nt] = V(r, s), tris[3 * nt + 1] = V(r + 1, s),
                     tris[3 * nt + 2] = V(r + 1, s + 1), nt++;
            tris[3 * nt] = V(r, s), tris[3 * nt + 1] = V(r + 1, s + 1),
                     tris[3 * nt + 2] = V(r, s + 1), nt++;
        }
    mdn_mesh *mesh = NULL;
    mdn_params *params = NULL;
    if (mdn_mesh_create(xyz, nv, tris, nt, &mesh) != MDN_OK ||
        mdn_params_create(MDN_METHOD_TAUBIN, &params) != MDN_OK ||
        mdn_denoise(mesh, params, NULL, NULL) != MDN_OK ||
        mdn_mesh_get_vertices(mesh, xyz, nv) != MDN_OK) {
        fprintf(stderr, "meshdenoise failed: %s\n", mdn_last_error());
        return 1;
    }
    double error = 0;
    for (size_t v = 2; v < nv; ++v)
        error += fabs(sqrt(xyz[3 * v] * xyz[3 * v] + xyz[3 * v + 1] * xyz[3 * v + 1] +
                           xyz[3 * v + 2] * xyz[3 * v + 2]) -
                      1.0);
    error /= (double)(nv - 2);
    mdn_params_destroy(params);
    mdn_mesh_destroy(mesh);
    printf("consumer: %zu vertices, mean distance to the sphere %.5f (noise was ~0.024)\n", nv,
           error);
    return error < 0.015 ? 0 : 2;
}
