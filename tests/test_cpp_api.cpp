// The C++ header (include/meshdenoise/meshdenoise.hpp) as a C++ application sees it: built with
// only the public include directory and linked against the shared library, nothing internal.
#include <meshdenoise/meshdenoise.hpp>

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
// clang-format off: cmocka.h needs the headers above first
#include <cmocka.h>
// clang-format on
}

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace {

struct Shape {
    std::vector<double> xyz;
    std::vector<std::uint32_t> triangles;
    std::size_t vertices() const { return xyz.size() / 3; }
    std::size_t faces() const { return triangles.size() / 3; }
};

// A bumpy torus grid: deterministic "noise" without any helper library.
Shape torus(int nu, int nv) {
    Shape s;
    const double pi = std::acos(-1.0); // M_PI is POSIX, not C++
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double a = 2 * pi * i / nu, b = 2 * pi * j / nv;
            const double r = 0.4 + 0.01 * std::sin(37.0 * i + 11.0 * j);
            s.xyz.insert(s.xyz.end(), {(1 + r * std::cos(b)) * std::cos(a),
                                       (1 + r * std::cos(b)) * std::sin(a), r * std::sin(b)});
        }
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const auto id = [&](int u, int v) {
                return static_cast<std::uint32_t>((u % nu) * nv + v % nv);
            };
            s.triangles.insert(s.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            s.triangles.insert(s.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return s;
}

void test_denoise_matches_the_c_api(void **) {
    const Shape s = torus(40, 20);
    meshdenoise::Mesh mesh(s.xyz.data(), s.vertices(), s.triangles.data(), s.faces());
    assert_int_equal(mesh.vertex_count(), s.vertices());
    assert_int_equal(mesh.triangle_count(), s.faces());
    meshdenoise::Params params(meshdenoise::Method::Taubin);
    params.set("iterations", 7).set("weights", "cotangent").set("lambda", 0.4);
    assert_int_equal(params.get_int("iterations"), 7);
    assert_string_equal(params.get_choice("weights").c_str(), "cotangent");
    assert_true(params.get_double("lambda") == 0.4);
    assert_true(params.method() == meshdenoise::Method::Taubin);
    mesh.denoise(params);
    const std::vector<double> cpp = mesh.vertices();

    // The same through the C functions.
    mdn_mesh *c_mesh = nullptr;
    assert_int_equal(
        mdn_mesh_create(s.xyz.data(), s.vertices(), s.triangles.data(), s.faces(), &c_mesh),
        MDN_OK);
    assert_int_equal(mdn_denoise(c_mesh, params.handle(), nullptr, nullptr), MDN_OK);
    std::vector<double> c(3 * s.vertices());
    assert_int_equal(mdn_mesh_get_vertices(c_mesh, c.data(), s.vertices()), MDN_OK);
    mdn_mesh_destroy(c_mesh);
    assert_memory_equal(cpp.data(), c.data(), c.size() * sizeof(double));
    assert_memory_not_equal(cpp.data(), s.xyz.data(), c.size() * sizeof(double));

    meshdenoise::Mesh moved = std::move(mesh); // the handle moves; both destruct cleanly
    moved.denoise();                           // the default method and its defaults
    assert_true(moved.estimate_noise() >= 0.0);
}

void test_errors_carry_status_and_message(void **) {
    const Shape s = torus(20, 10);
    meshdenoise::Params params(meshdenoise::Method::Taubin);
    try {
        params.set("lambda", 3.0);
        fail_msg("no exception");
    } catch (const meshdenoise::Error &e) {
        assert_int_equal(e.status(), MDN_ERROR_INVALID_ARGUMENT);
        assert_non_null(std::strstr(e.what(), "lambda"));
    }
    Shape bad = s;
    bad.xyz[4] = std::nan("");
    try {
        meshdenoise::Mesh mesh(bad.xyz.data(), bad.vertices(), bad.triangles.data(), bad.faces());
        fail_msg("no exception");
    } catch (const meshdenoise::Error &e) {
        assert_int_equal(e.status(), MDN_ERROR_INVALID_MESH);
        assert_non_null(std::strstr(e.what(), "vertex 1"));
    }
    try {
        meshdenoise::method_from_name("gaussian");
        fail_msg("no exception");
    } catch (const meshdenoise::Error &e) {
        assert_non_null(std::strstr(e.what(), "taubin"));
    }
    assert_string_equal(meshdenoise::method_name(meshdenoise::default_method()).c_str(),
                        mdn_method_name(mdn_default_method()));
    assert_true(meshdenoise::method_from_name("laplacian") == meshdenoise::Method::Laplacian);
    assert_string_equal(meshdenoise::version().c_str(), mdn_version_string());
}

void test_progress_lambda_cancels_and_rethrows(void **) {
    const Shape s = torus(40, 20);
    meshdenoise::Mesh mesh(s.xyz.data(), s.vertices(), s.triangles.data(), s.faces());
    int calls = 0;
    try {
        mesh.denoise([&](double, const char *stage) {
            assert_non_null(stage);
            return ++calls >= 2;
        });
        fail_msg("no exception");
    } catch (const meshdenoise::Error &e) {
        assert_int_equal(e.status(), MDN_ERROR_CANCELLED);
    }
    assert_int_equal(calls, 2);
    assert_memory_equal(mesh.vertices().data(), s.xyz.data(), s.xyz.size() * sizeof(double));

    struct Stop {
        int code;
    };
    try {
        mesh.denoise(meshdenoise::Params(meshdenoise::Method::Laplacian),
                     [](double, const char *) -> bool { throw Stop{42}; });
        fail_msg("no exception");
    } catch (const Stop &stop) {
        assert_int_equal(stop.code, 42); // the lambda's own exception, after the call returned
    }
    assert_memory_equal(mesh.vertices().data(), s.xyz.data(), s.xyz.size() * sizeof(double));
}

void test_weights_and_new_vertices(void **) {
    const Shape s = torus(30, 15);
    meshdenoise::Mesh mesh(s.xyz.data(), s.vertices(), s.triangles.data(), s.faces());
    std::vector<double> weights(s.vertices(), 1.0);
    weights[0] = 0.0;
    mesh.set_vertex_weights(weights.data(), weights.size());
    mesh.denoise(meshdenoise::Params(meshdenoise::Method::Laplacian));
    assert_memory_equal(mesh.vertices().data(), s.xyz.data(), 3 * sizeof(double));
    mesh.clear_vertex_weights();
    mesh.set_vertices(s.xyz.data(), s.vertices());
    assert_memory_equal(mesh.vertices().data(), s.xyz.data(), s.xyz.size() * sizeof(double));
    try {
        mesh.set_vertices(s.xyz.data(), s.vertices() - 1);
        fail_msg("no exception");
    } catch (const meshdenoise::Error &e) {
        assert_int_equal(e.status(), MDN_ERROR_INVALID_ARGUMENT);
    }
}

} // namespace

void test_denoise_tiled_matches_the_c_api(void **) {
    const Shape s = torus(40, 20);
    meshdenoise::Params params(meshdenoise::Method::GradientNlm);
    params.set("iterations", 1);
    meshdenoise::Mesh mesh(s.xyz.data(), s.vertices(), s.triangles.data(), s.faces());
    mesh.denoise_tiled(params, 300);
    mdn_mesh *c_mesh = nullptr;
    assert_int_equal(
        mdn_mesh_create(s.xyz.data(), s.vertices(), s.triangles.data(), s.faces(), &c_mesh),
        MDN_OK);
    assert_int_equal(mdn_denoise_tiled(c_mesh, params.handle(), 300, nullptr, nullptr), MDN_OK);
    std::vector<double> c(3 * s.vertices());
    assert_int_equal(mdn_mesh_get_vertices(c_mesh, c.data(), s.vertices()), MDN_OK);
    mdn_mesh_destroy(c_mesh);
    assert_memory_equal(mesh.vertices().data(), c.data(), c.size() * sizeof(double));
    meshdenoise::Params taubin(meshdenoise::Method::Taubin);
    bool refused = false;
    try {
        mesh.denoise_tiled(taubin, 300);
    } catch (const meshdenoise::Error &e) {
        refused = e.status() == MDN_ERROR_INVALID_ARGUMENT;
    }
    assert_true(refused);
}

// 0 core vertices is an error, as in C (not a whole-mesh run); the mesh is unchanged.
void test_denoise_tiled_rejects_zero(void **) {
    const Shape s = torus(40, 20);
    meshdenoise::Mesh mesh(s.xyz.data(), s.vertices(), s.triangles.data(), s.faces());
    meshdenoise::Params params(meshdenoise::Method::GradientNlm);
    bool refused = false;
    try {
        mesh.denoise_tiled(params, 0);
    } catch (const meshdenoise::Error &e) {
        refused = e.status() == MDN_ERROR_INVALID_ARGUMENT;
    }
    assert_true(refused);
    assert_memory_equal(mesh.vertices().data(), s.xyz.data(), s.xyz.size() * sizeof(double));
}

// A progress lambda that changes the mesh it is denoising gets an Error; the run goes on.
void test_progress_cannot_change_its_mesh(void **) {
    const Shape s = torus(40, 20);
    meshdenoise::Mesh mesh(s.xyz.data(), s.vertices(), s.triangles.data(), s.faces());
    int refusals = 0;
    mesh.denoise([&](double, const char *) {
        try {
            mesh.set_vertices(s.xyz.data(), s.vertices());
        } catch (const meshdenoise::Error &e) {
            refusals += e.status() == MDN_ERROR_INVALID_ARGUMENT &&
                        std::strstr(e.what(), "mesh is being denoised") != nullptr;
        }
        return false;
    });
    assert_true(refusals > 0);
    meshdenoise::Mesh fresh(s.xyz.data(), s.vertices(), s.triangles.data(), s.faces());
    fresh.denoise();
    assert_memory_equal(mesh.vertices().data(), fresh.vertices().data(),
                        s.xyz.size() * sizeof(double));
}

// Tiling: every tile run as a Mesh of its own, stitched and finished equals
// Mesh::denoise_tiled().
void test_tiling_by_hand(void **) {
    const Shape s = torus(40, 20);
    meshdenoise::Params params(meshdenoise::Method::GradientNlm);
    params.set("iterations", 1);
    meshdenoise::Mesh mesh(s.xyz.data(), s.vertices(), s.triangles.data(), s.faces());
    const meshdenoise::Tiling tiling(mesh, params, 300);
    assert_true(tiling.size() >= 3);
    assert_true(tiling.halo_width() > 0.0);
    std::vector<double> xyz = s.xyz;
    for (std::size_t k = 0; k < tiling.size(); ++k) {
        const meshdenoise::Tile tile = tiling.tile(k);
        assert_true(tile.core_count > 0 && tile.core_count < tile.vertices.size());
        std::vector<double> tile_xyz;
        for (std::uint32_t v : tile.vertices)
            tile_xyz.insert(tile_xyz.end(), &s.xyz[3 * v], &s.xyz[3 * v] + 3);
        meshdenoise::Mesh piece(tile_xyz.data(), tile.vertices.size(), tile.triangles.data(),
                                tile.triangles.size() / 3);
        piece.set_vertex_weights(tile.weights.data(), tile.weights.size());
        piece.denoise(tile.params);
        tiling.stitch(k, piece.vertices().data(), tile.vertices.size(), xyz.data(), s.vertices());
    }
    tiling.finish(xyz.data(), s.vertices());
    mesh.denoise_tiled(params, 300);
    assert_memory_equal(mesh.vertices().data(), xyz.data(), xyz.size() * sizeof(double));
    bool refused = false;
    try {
        tiling.tile(tiling.size());
    } catch (const meshdenoise::Error &e) {
        refused = e.status() == MDN_ERROR_INVALID_ARGUMENT;
    }
    assert_true(refused);
}

int main() {
    const CMUnitTest tests[] = {
        cmocka_unit_test(test_denoise_matches_the_c_api),
        cmocka_unit_test(test_denoise_tiled_matches_the_c_api),
        cmocka_unit_test(test_denoise_tiled_rejects_zero),
        cmocka_unit_test(test_progress_cannot_change_its_mesh),
        cmocka_unit_test(test_tiling_by_hand),
        cmocka_unit_test(test_errors_carry_status_and_message),
        cmocka_unit_test(test_progress_lambda_cancels_and_rethrows),
        cmocka_unit_test(test_weights_and_new_vertices),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
