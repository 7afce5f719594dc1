// Helpers shared by the cmocka tests: meshes made in code, handles, and fetching results.
#pragma once

#include "tools/mesh_data.hpp"

#include <meshdenoise/meshdenoise.h>

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
}

#include <cstring>
#include <string>
#include <vector>

namespace test {

using mdn::tools::MeshData;

inline mdn_mesh *create(const MeshData &data) {
    mdn_mesh *mesh = nullptr;
    const mdn_status status = mdn_mesh_create(data.xyz.data(), data.vertex_count(),
                                              data.triangles.data(), data.triangle_count(), &mesh);
    if (status != MDN_OK) fail_msg("mdn_mesh_create: %s", mdn_last_error());
    return mesh;
}

inline mdn_params *params(mdn_method method) {
    mdn_params *p = nullptr;
    assert_int_equal(mdn_params_create(method, &p), MDN_OK);
    return p;
}

inline MeshData fetch(const mdn_mesh *mesh, const MeshData &like) {
    MeshData out = like;
    assert_int_equal(mdn_mesh_get_vertices(mesh, out.xyz.data(), out.vertex_count()), MDN_OK);
    return out;
}

// Denoises a copy of data with params and returns the result (fails the test on an error).
inline MeshData denoise(const MeshData &data, const mdn_params *p) {
    mdn_mesh *mesh = create(data);
    const mdn_status status = mdn_denoise(mesh, p, nullptr, nullptr);
    if (status != MDN_OK) fail_msg("mdn_denoise: %s", mdn_last_error());
    MeshData out = fetch(mesh, data);
    mdn_mesh_destroy(mesh);
    return out;
}

inline MeshData noisy(MeshData data, double level, unsigned seed) {
    mdn::tools::add_gaussian_noise(data, level, seed);
    return data;
}

// Mean distance of the vertices to the sphere of radius r around the origin.
inline double sphere_error(const MeshData &data, double r) {
    double sum = 0;
    for (std::size_t v = 0; v < data.vertex_count(); ++v) {
        const double *p = &data.xyz[3 * v];
        sum += std::abs(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - r);
    }
    return sum / data.vertex_count();
}

// Mean deviation of the vertices' distances to the origin from their mean: noise on a sphere
// regardless of its radius.
inline double sphere_roughness(const MeshData &data) {
    std::vector<double> radii(data.vertex_count());
    double mean = 0;
    for (std::size_t v = 0; v < radii.size(); ++v) {
        const double *p = &data.xyz[3 * v];
        mean += radii[v] = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    }
    mean /= radii.size();
    return sphere_error(data, mean);
}

inline bool bit_identical(const MeshData &a, const MeshData &b) {
    return a.xyz.size() == b.xyz.size() &&
           std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * sizeof(double)) == 0;
}

inline bool contains(const char *haystack, const char *needle) {
    return std::strstr(haystack, needle) != nullptr;
}

} // namespace test
