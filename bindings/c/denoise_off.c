/* Denoises an OFF mesh with libmeshdenoise's default method (gradient-nlm, its defaults).
 *   cc -std=c11 denoise_off.c $(pkg-config --cflags --libs meshdenoise) -o denoise_off
 *   ./denoise_off in.off out.off
 * Faces with more than 3 corners are fanned into triangles. SPDX-License-Identifier: BSD-3-Clause
 */
#include <meshdenoise/meshdenoise.h>

#include <stdio.h>
#include <stdlib.h>

/* Reads the next number, skipping white space and '#' comments. Returns 1 on success. */
static int next_number(FILE *in, double *value) {
    int c;
    while ((c = fgetc(in)) != EOF) {
        if (c == '#') {
            while ((c = fgetc(in)) != EOF && c != '\n')
                continue;
        } else if (c != ' ' && c != '\t' && c != '\r' && c != '\n') {
            ungetc(c, in);
            return fscanf(in, "%lf", value) == 1;
        }
    }
    return 0;
}

/* Reads an OFF file into *xyz / *tri (malloc'ed). Returns 0, or -1 with a message printed. */
static int read_off(const char *path, double **xyz, size_t *nv, uint32_t **tri, size_t *nt) {
    FILE *in = fopen(path, "r");
    char magic[4] = {0};
    double counts[3], value;
    size_t capacity = 0;
    if (!in) {
        perror(path);
        return -1;
    }
    *xyz = NULL, *tri = NULL, *nt = 0;
    if (fscanf(in, " %3s", magic) != 1 || magic[0] != 'O' || magic[1] != 'F' || magic[2] != 'F' ||
        !next_number(in, &counts[0]) || !next_number(in, &counts[1]) ||
        !next_number(in, &counts[2]) || counts[0] < 1 || counts[1] < 1 ||
        counts[0] > 2147483647.0 || counts[1] > 2147483647.0) {
        fprintf(stderr, "%s: not an OFF file with vertex and face counts\n", path);
        goto fail;
    }
    *nv = (size_t)counts[0];
    *xyz = malloc(*nv * 3 * sizeof **xyz);
    if (!*xyz) goto oom;
    for (size_t i = 0; i < 3 * *nv; ++i)
        if (!next_number(in, &(*xyz)[i])) {
            fprintf(stderr, "%s: vertex %zu: expected 3 numbers\n", path, i / 3);
            goto fail;
        }
    for (size_t f = 0; f < (size_t)counts[1]; ++f) {
        uint32_t first = 0, previous = 0;
        if (!next_number(in, &value) || value < 3) {
            fprintf(stderr, "%s: face %zu: expected at least 3 corners\n", path, f);
            goto fail;
        }
        for (long k = 0, corners = (long)value; k < corners; ++k) {
            if (!next_number(in, &value) || value < 0 || value >= 4294967296.0) {
                fprintf(stderr, "%s: face %zu: bad vertex index\n", path, f);
                goto fail;
            }
            uint32_t index = (uint32_t)value;
            if (k == 0) first = index;
            if (k >= 2) { /* fan: (first, previous, index) */
                if (*nt == capacity) {
                    capacity = capacity ? 2 * capacity : 1024;
                    uint32_t *grown = realloc(*tri, capacity * 3 * sizeof *grown);
                    if (!grown) goto oom;
                    *tri = grown;
                }
                uint32_t *t = *tri + 3 * (*nt)++;
                t[0] = first, t[1] = previous, t[2] = index;
            }
            previous = index;
        }
        /* a face line may end with a colour: skip the rest of the line */
        int c;
        while ((c = fgetc(in)) != EOF && c != '\n')
            continue;
    }
    fclose(in);
    return 0;
oom:
    fprintf(stderr, "%s: out of memory\n", path);
fail:
    fclose(in);
    free(*xyz), free(*tri);
    return -1;
}

static int write_off(const char *path, const double *xyz, size_t nv, const uint32_t *tri,
                     size_t nt) {
    FILE *out = fopen(path, "w");
    if (!out) {
        perror(path);
        return -1;
    }
    fprintf(out, "OFF\n%zu %zu 0\n", nv, nt);
    for (size_t v = 0; v < nv; ++v)
        fprintf(out, "%.17g %.17g %.17g\n", xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
    for (size_t t = 0; t < nt; ++t)
        fprintf(out, "3 %u %u %u\n", (unsigned)tri[3 * t], (unsigned)tri[3 * t + 1],
                (unsigned)tri[3 * t + 2]);
    if (fclose(out) != 0) {
        perror(path);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv) {
    double *xyz;
    uint32_t *tri;
    size_t nv, nt;
    mdn_mesh *mesh = NULL;
    mdn_status status;
    int result = EXIT_FAILURE;
    if (argc != 3) {
        fprintf(stderr, "usage: %s in.off out.off\n", argv[0]);
        return 2;
    }
    if ((mdn_version() >> 16) != MDN_VERSION_MAJOR) {
        fprintf(stderr, "libmeshdenoise %s does not match this program's header %d.%d.%d\n",
                mdn_version_string(), MDN_VERSION_MAJOR, MDN_VERSION_MINOR, MDN_VERSION_PATCH);
        return EXIT_FAILURE;
    }
    if (read_off(argv[1], &xyz, &nv, &tri, &nt) != 0) return EXIT_FAILURE;
    if ((status = mdn_mesh_create(xyz, nv, tri, nt, &mesh)) != MDN_OK)
        fprintf(stderr, "%s: %s: %s\n", argv[1], mdn_status_string(status), mdn_last_error());
    else if ((status = mdn_denoise(mesh, NULL, NULL, NULL)) != MDN_OK)
        fprintf(stderr, "denoising failed: %s: %s\n", mdn_status_string(status), mdn_last_error());
    else if ((status = mdn_mesh_get_vertices(mesh, xyz, nv)) != MDN_OK)
        fprintf(stderr, "%s: %s\n", mdn_status_string(status), mdn_last_error());
    else if (write_off(argv[2], xyz, nv, tri, nt) == 0) {
        printf("denoised %zu vertices, %zu triangles into %s\n", nv, nt, argv[2]);
        result = EXIT_SUCCESS;
    }
    mdn_mesh_destroy(mesh);
    free(xyz), free(tri);
    return result;
}
