// Behaviour of the Laplacian and Taubin smoothers on meshes made in code.
#include "support.hpp"

#include "geometry/measures.hpp"

using test::MeshData;

namespace {

double volume(const MeshData &m) {
    const mdn::Mesh mesh = test::to_mesh(m);
    return mdn::signed_volume(mesh, mesh.positions);
}

void test_sphere_taubin_keeps_volume_laplacian_shrinks(void **) {
    const MeshData clean = mdn::tools::icosphere(4, 1.0);
    const MeshData noisy = test::noisy(clean, 0.2, 11);
    const double clean_volume = volume(clean);

    mdn_params *taubin = test::params(MDN_METHOD_TAUBIN);
    mdn_params *laplacian = test::params(MDN_METHOD_LAPLACIAN);
    const MeshData t = test::denoise(noisy, taubin), l = test::denoise(noisy, laplacian);

    const double taubin_ratio = volume(t) / clean_volume,
                 laplacian_ratio = volume(l) / clean_volume;
    print_message("volume ratio: taubin %.4f laplacian %.4f\n", taubin_ratio, laplacian_ratio);
    assert_true(std::abs(taubin_ratio - 1.0) < 0.02);
    assert_true(laplacian_ratio < 0.99); // measurable shrinkage
    assert_true(laplacian_ratio < taubin_ratio);

    const double noisy_error = test::sphere_error(noisy, 1.0);
    print_message("distance to sphere: noisy %.5f taubin %.5f laplacian %.5f\n", noisy_error,
                  test::sphere_error(t, 1.0), test::sphere_error(l, 1.0));
    assert_true(test::sphere_error(t, 1.0) < 0.5 * noisy_error);
    assert_true(test::sphere_error(l, 1.0) < noisy_error);
    mdn_params_destroy(taubin);
    mdn_params_destroy(laplacian);
}

void test_cotangent_weights_reduce_noise(void **) {
    const MeshData clean = mdn::tools::icosphere(3, 2.0);
    const MeshData noisy = test::noisy(clean, 0.15, 5);
    for (mdn_method method : {MDN_METHOD_TAUBIN, MDN_METHOD_LAPLACIAN}) {
        mdn_params *p = test::params(method);
        assert_int_equal(mdn_params_set_choice(p, "weights", "cotangent"), MDN_OK);
        const MeshData out = test::denoise(noisy, p);
        // Roughness about the best sphere: the noise, whatever the (tested elsewhere) shrinkage.
        print_message("%s cotangent roughness: %.5f -> %.5f\n", mdn_method_name(method),
                      test::sphere_roughness(noisy), test::sphere_roughness(out));
        assert_true(test::sphere_roughness(out) < 0.5 * test::sphere_roughness(noisy));
        mdn_params_destroy(p);
    }
}

void test_plane_is_fixed_point(void **) {
    // Interior vertices of a regular flat grid are at their neighbours' average already (both
    // weightings), and the boundary is fixed: nothing may move.
    const MeshData plane = mdn::tools::grid_patch(12, 1.0);
    for (const char *weights : {"uniform", "cotangent"}) {
        mdn_params *p = test::params(MDN_METHOD_TAUBIN);
        assert_int_equal(mdn_params_set_choice(p, "weights", weights), MDN_OK);
        const MeshData out = test::denoise(plane, p);
        for (std::size_t i = 0; i < out.xyz.size(); ++i)
            assert_true(std::abs(out.xyz[i] - plane.xyz[i]) < 1e-12);
        mdn_params_destroy(p);
    }
}

void test_boundary_fixed_by_default(void **) {
    MeshData patch = test::noisy(mdn::tools::grid_patch(16, 1.0), 0.3, 7);
    const mdn::Mesh mesh = test::to_mesh(patch);
    for (int fix : {1, 0}) {
        mdn_params *p = test::params(MDN_METHOD_LAPLACIAN);
        assert_int_equal(mdn_params_set_int(p, "fix_boundary", fix), MDN_OK);
        const MeshData out = test::denoise(patch, p);
        std::size_t boundary = 0, moved = 0;
        for (int v = 0; v < mesh.vertex_count(); ++v) {
            if (!mesh.topology.is(v, mdn::kVertexBoundary)) continue;
            ++boundary;
            bool same = true;
            for (int k = 0; k < 3; ++k)
                same = same && out.xyz[3 * v + k] == patch.xyz[3 * v + k];
            moved += !same;
        }
        assert_int_equal(boundary, 64);
        if (fix)
            assert_int_equal(moved, 0);
        else
            assert_true(moved > 50);
        mdn_params_destroy(p);
    }
}

void test_isolated_vertex_stays(void **) {
    MeshData m = test::noisy(mdn::tools::icosphere(2, 1.0), 0.2, 3);
    m.xyz.insert(m.xyz.end(), {0.1, 0.2, 0.3});
    mdn_params *p = test::params(MDN_METHOD_TAUBIN);
    const MeshData out = test::denoise(m, p);
    const std::size_t last = 3 * (m.vertex_count() - 1);
    assert_true(out.xyz[last] == 0.1 && out.xyz[last + 1] == 0.2 && out.xyz[last + 2] == 0.3);
    mdn_params_destroy(p);
}

void test_threads_give_identical_results(void **) {
    const MeshData noisy = test::noisy(mdn::tools::torus(1.0, 0.3, 64, 24), 0.2, 9);
    for (mdn_method method : {MDN_METHOD_TAUBIN, MDN_METHOD_LAPLACIAN}) {
        mdn_params *p = test::params(method);
        assert_int_equal(mdn_params_set_choice(p, "weights", "cotangent"), MDN_OK);
        assert_int_equal(mdn_params_set_int(p, "threads", 1), MDN_OK);
        const MeshData one = test::denoise(noisy, p);
        assert_int_equal(mdn_params_set_int(p, "threads", 2), MDN_OK);
        const MeshData two = test::denoise(noisy, p);
        assert_true(test::bit_identical(one, two));
        mdn_params_destroy(p);
    }
}

void test_degenerate_triangles_stay_finite(void **) {
    // Coincident and collinear corners: cotangents are floored, nothing becomes NaN.
    MeshData m = mdn::tools::grid_patch(6, 1.0);
    for (int k = 0; k < 3; ++k)
        m.xyz[3 * 8 + k] = m.xyz[3 * 9 + k]; // two coincident vertices
    m.xyz[3 * 16 + 1] = m.xyz[3 * 15 + 1];   // a flattened corner
    mdn_params *p = test::params(MDN_METHOD_LAPLACIAN);
    assert_int_equal(mdn_params_set_choice(p, "weights", "cotangent"), MDN_OK);
    const MeshData out = test::denoise(m, p);
    for (double x : out.xyz)
        assert_true(std::isfinite(x));
    mdn_params_destroy(p);
}

} // namespace

int main() {
    const CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere_taubin_keeps_volume_laplacian_shrinks),
        cmocka_unit_test(test_cotangent_weights_reduce_noise),
        cmocka_unit_test(test_plane_is_fixed_point),
        cmocka_unit_test(test_boundary_fixed_by_default),
        cmocka_unit_test(test_isolated_vertex_stays),
        cmocka_unit_test(test_threads_give_identical_results),
        cmocka_unit_test(test_degenerate_triangles_stay_finite),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
