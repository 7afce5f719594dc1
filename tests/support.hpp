// Helpers shared by the cmocka tests: meshes made in code, handles, and fetching results.
#pragma once

#include "core/buffers.hpp"
#include "core/parallel.hpp"
#include "tools/mesh_data.hpp"

#include <meshdenoise/meshdenoise.h>

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
// clang-format off: cmocka.h needs the headers above first
#include <cmocka.h>
// clang-format on
}

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace test {

using mdn::tools::MeshData;

// The library's internal mesh of the data, in the caller's order (validated like
// mdn_mesh_create; throws mdn::Error), for tests of internal components.
// Thread-count determinism cannot be shown on one processor (the library never runs more
// threads than the machine offers, core/parallel.hpp): such a test skips and says so.
#define MDN_REQUIRE_THREADS()                                                                      \
    do {                                                                                           \
        if (mdn::resolve_threads(0) < 2) {                                                         \
            print_message("one processor: one thread only, determinism not testable\n");           \
            skip();                                                                                \
        }                                                                                          \
    } while (0)

// The path of a real mesh from scripts/fetch_data.sh. Absent, the test skips locally, but
// fails in CI (CI set in the environment), where the test command fetches the data first.
inline std::string data_mesh(const char *name) {
    const std::string path = std::string(MDN_DATA_DIR) + "/" + name;
    if (FILE *f = std::fopen(path.c_str(), "rb")) {
        std::fclose(f);
        return path;
    }
    if (std::getenv("CI") != nullptr)
        fail_msg("%s is missing in CI (scripts/fetch_data.sh)", path.c_str());
    print_message("no %s: run scripts/fetch_data.sh to enable this test\n", path.c_str());
    skip();
    return {};
}

inline mdn::Mesh to_mesh(const MeshData &data) {
    return mdn::import_mesh({data.xyz.data(), MDN_FLOAT64, 0, data.vertex_count()},
                            {data.triangles.data(), MDN_UINT32, 0, data.triangle_count()});
}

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

// Faces of the clean box: does each touch a cube edge (two coordinates at +-h)?
inline bool on_cube_edge(const MeshData &clean, std::uint32_t v, double h) {
    int extreme = 0;
    for (int k = 0; k < 3; ++k)
        extreme += std::abs(std::abs(clean.xyz[3 * v + k]) - h) < 1e-12;
    return extreme >= 2;
}

inline Eigen::Vector3d face_normal(const MeshData &m, std::size_t t) {
    const auto p = [&](int k) {
        const std::uint32_t v = m.triangles[3 * t + k];
        return Eigen::Vector3d(m.xyz[3 * v], m.xyz[3 * v + 1], m.xyz[3 * v + 2]);
    };
    return (p(1) - p(0)).cross(p(2) - p(0)).normalized();
}

struct BoxQuality {
    double flat_error_deg;    // mean normal error of faces away from the cube's edges
    double edge_dihedral_deg; // mean angle between the normals across the cube's edges
};

// Quality on a box made by mdn::tools::box(n, size).
inline BoxQuality box_quality(const MeshData &clean, const MeshData &result, double size) {
    const double h = 0.5 * size, rad = 180.0 / std::acos(-1.0);
    const mdn::Mesh mesh = test::to_mesh(clean);
    double flat = 0, dihedral = 0;
    int flat_count = 0, edge_count = 0;
    for (std::size_t t = 0; t < clean.triangle_count(); ++t) {
        bool touches = false;
        for (int k = 0; k < 3; ++k)
            touches = touches || on_cube_edge(clean, clean.triangles[3 * t + k], h);
        if (touches) continue;
        flat += std::acos(std::min(1.0, face_normal(clean, t).dot(face_normal(result, t)))) * rad;
        ++flat_count;
    }
    // Mesh edges on cube edges: both ends on a cube edge and the two faces on different sides.
    const mdn::Adjacency &ff = mesh.topology.face_neighbours;
    for (int t = 0; t < mesh.triangle_count(); ++t)
        for (int s = ff.begin(t); s < ff.end(t); ++s) {
            const int f = ff.items[s];
            if (f < t || face_normal(clean, t).dot(face_normal(clean, f)) > 0.5) continue;
            dihedral +=
                std::acos(std::max(
                    -1.0, std::min(1.0, face_normal(result, t).dot(face_normal(result, f))))) *
                rad;
            ++edge_count;
        }
    return {flat / flat_count, dihedral / edge_count};
}

} // namespace test
