// The paper's comparison methods: bilateral mesh denoising and similarity-weighted vertex
// averaging. Noise reduction, feature behaviour against Laplacian smoothing, boundaries,
// isolated vertices, cancellation and determinism.
#include "support.hpp"

using test::MeshData;

namespace {

constexpr mdn_method kMethods[] = {MDN_METHOD_BILATERAL, MDN_METHOD_VERTEX_NLM};

// Mean distance of the vertices to the clean surface (not to their clean positions: these
// methods move vertices along normals only, so tangential noise stays by design). The shapes:
// the unit sphere, or the box [-1, 1]^3 (|max coordinate| - 1 is exact near the faces).
double surface_distance(const MeshData &m, bool sphere) {
    double sum = 0;
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
        const Eigen::Map<const Eigen::Vector3d> p(&m.xyz[3 * v]);
        sum += std::abs((sphere ? p.norm() : p.cwiseAbs().maxCoeff()) - 1.0);
    }
    return sum / m.vertex_count();
}

void test_noise_reduced_on_sphere_and_box(void **) {
    for (bool sphere : {true, false}) {
        const MeshData clean = sphere ? mdn::tools::icosphere(4, 1.0) : mdn::tools::box(16, 2.0);
        const MeshData noisy = test::noisy(clean, 0.2, 21);
        for (mdn_method method : kMethods) {
            mdn_params *p = test::params(method);
            const MeshData out = test::denoise(noisy, p);
            const mdn::tools::Comparison before = mdn::tools::compare(clean, noisy),
                                         after = mdn::tools::compare(clean, out);
            const double d0 = surface_distance(noisy, sphere), d1 = surface_distance(out, sphere);
            print_message("%-10s %s: distance to the surface %.5f -> %.5f, normal error %.2f -> "
                          "%.2f deg\n",
                          mdn_method_name(method), sphere ? "sphere" : "box", d0, d1,
                          before.mean_normal_error_deg, after.mean_normal_error_deg);
            // Both shrink a sphere a little (their steps follow the mean curvature), so the
            // surface distance falls less than the roughness.
            assert_true(d1 < 0.95 * d0);
            if (sphere)
                assert_true(test::sphere_roughness(out) < 0.5 * test::sphere_roughness(noisy));
            assert_true(after.mean_normal_error_deg < 0.7 * before.mean_normal_error_deg);
            mdn_params_destroy(p);
        }
    }
}

// Bilateral filtering keeps a box's edges sharper than Laplacian smoothing that flattens the
// faces as much.
void test_bilateral_sharper_than_laplacian(void **) {
    const MeshData clean = mdn::tools::box(16, 2.0);
    const MeshData noisy = test::noisy(clean, 0.2, 22);
    mdn_params *bilateral = test::params(MDN_METHOD_BILATERAL);
    const test::BoxQuality b = test::box_quality(clean, test::denoise(noisy, bilateral), 2.0);
    mdn_params *laplacian = test::params(MDN_METHOD_LAPLACIAN);
    test::BoxQuality l{};
    int iterations = 0;
    do { // the fewest Laplacian steps that flatten the faces at least as much
        ++iterations;
        assert_int_equal(mdn_params_set_int(laplacian, "iterations", iterations), MDN_OK);
        l = test::box_quality(clean, test::denoise(noisy, laplacian), 2.0);
    } while (l.flat_error_deg > b.flat_error_deg && iterations < 50);
    print_message(
        "flat-face error: bilateral %.2f, laplacian x%d %.2f deg; edge dihedral: bilateral "
        "%.1f, laplacian %.1f deg (clean 90)\n",
        b.flat_error_deg, iterations, l.flat_error_deg, b.edge_dihedral_deg, l.edge_dihedral_deg);
    assert_true(l.flat_error_deg <= b.flat_error_deg);
    assert_true(b.edge_dihedral_deg > l.edge_dihedral_deg + 10.0);
    mdn_params_destroy(bilateral);
    mdn_params_destroy(laplacian);
}

void test_boundary_and_isolated_vertices_stay(void **) {
    MeshData patch = test::noisy(mdn::tools::grid_patch(20, 1.0), 0.25, 23);
    patch.xyz.insert(patch.xyz.end(), {0.5, 0.5, 3.0}); // isolated
    const mdn::Mesh mesh = test::to_mesh(patch);
    for (mdn_method method : kMethods) {
        mdn_params *p = test::params(method);
        const MeshData out = test::denoise(patch, p);
        std::size_t moved_interior = 0;
        for (int v = 0; v < mesh.vertex_count(); ++v) {
            const bool same = out.xyz[3 * v] == patch.xyz[3 * v] &&
                              out.xyz[3 * v + 1] == patch.xyz[3 * v + 1] &&
                              out.xyz[3 * v + 2] == patch.xyz[3 * v + 2];
            if (mesh.topology.is(v, mdn::kVertexBoundary) ||
                mesh.topology.is(v, mdn::kVertexIsolated))
                assert_true(same);
            else
                moved_interior += !same;
        }
        assert_true(moved_interior > 300);
        mdn_params_destroy(p);
    }
}

int cancel_half(void *, double fraction, const char *) { return fraction >= 0.5; }

void test_cancellation_leaves_mesh(void **) {
    const MeshData noisy = test::noisy(mdn::tools::torus(1.0, 0.4, 48, 24), 0.2, 24);
    for (mdn_method method : kMethods) {
        mdn_params *p = test::params(method);
        mdn_mesh *mesh = test::create(noisy);
        assert_int_equal(mdn_denoise(mesh, p, cancel_half, nullptr), MDN_ERROR_CANCELLED);
        assert_true(test::bit_identical(test::fetch(mesh, noisy), noisy));
        mdn_mesh_destroy(mesh);
        mdn_params_destroy(p);
    }
}

void test_threads_identical(void **) {
    MDN_REQUIRE_THREADS();
    const MeshData noisy = test::noisy(mdn::tools::box(14, 1.0), 0.2, 25);
    for (mdn_method method : kMethods) {
        mdn_params *p = test::params(method);
        assert_int_equal(mdn_params_set_int(p, "threads", 1), MDN_OK);
        const MeshData one = test::denoise(noisy, p);
        assert_int_equal(mdn_params_set_int(p, "threads", 2), MDN_OK);
        assert_true(test::bit_identical(one, test::denoise(noisy, p)));
        mdn_params_destroy(p);
    }
}

void test_bilateral_paper_preset(void **) {
    mdn_params *p = test::params(MDN_METHOD_BILATERAL);
    assert_int_equal(mdn_params_apply_preset(p, "paper"), MDN_OK);
    double c, s;
    assert_int_equal(mdn_params_get_double(p, "sigma_c", &c), MDN_OK);
    assert_int_equal(mdn_params_get_double(p, "sigma_s", &s), MDN_OK);
    assert_true(c == 1.5 && s == 2.0);
    mdn_params_destroy(p);
}

} // namespace

int main() {
    const CMUnitTest tests[] = {
        cmocka_unit_test(test_noise_reduced_on_sphere_and_box),
        cmocka_unit_test(test_bilateral_sharper_than_laplacian),
        cmocka_unit_test(test_boundary_and_isolated_vertices_stay),
        cmocka_unit_test(test_cancellation_leaves_mesh),
        cmocka_unit_test(test_threads_identical),
        cmocka_unit_test(test_bilateral_paper_preset),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
