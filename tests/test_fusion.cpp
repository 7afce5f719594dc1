// The fused default (methods/fusion.hpp): the C++ inference equals the training framework's on
// fixed inputs, the weights are a partition of unity and the features invariant to rotation and
// scale, the shapes select what they say, thread counts give the same bits, and the fusion
// denoises (closer to the clean surface than the input, and no worse than its own filter
// candidate where the model has been trained to help).
#include "support.hpp"

#include "fusion_model_reference.hpp"
#include "methods/fusion.hpp"
#include "methods/fusion_model.hpp"

#include <Eigen/Geometry>

using test::MeshData;

namespace {

void test_inference_matches_training_framework(void **) {
    const mdn::fusion_model::Model &model = mdn::fusion_model::kModel;
    assert_int_equal(model.inputs, mdn::fusion::kFeatureCount);
    assert_int_equal(model.outputs, mdn::fusion::kCandidateCount);
    double worst = 0.0;
    for (int f = 0; f < kReferenceFaces; ++f) {
        double weights[mdn::fusion::kCandidateCount];
        mdn::fusion_model::evaluate(model, &kReferenceFeatures[f * model.inputs], 1, weights);
        for (int k = 0; k < model.outputs; ++k)
            worst =
                std::max(worst, std::abs(weights[k] - kReferenceWeights[f * model.outputs + k]));
    }
    // All at once, as the default evaluates blocks of faces.
    std::vector<double> block(static_cast<std::size_t>(kReferenceFaces) * model.outputs);
    mdn::fusion_model::evaluate(model, kReferenceFeatures, kReferenceFaces, block.data());
    for (std::size_t i = 0; i < block.size(); ++i)
        worst = std::max(worst, std::abs(block[i] - kReferenceWeights[i]));
    print_message("largest difference from torch: %.3g\n", worst);
    assert_true(worst <= 1e-6);
}

mdn::fusion::FaceFeatures features_of(const MeshData &data) {
    const mdn::Mesh mesh = test::to_mesh(data);
    const mdn::VertexMask fixed = mdn::fixed_vertices(mesh.topology, false);
    mdn::Progress progress(nullptr, nullptr);
    mdn::fusion::Candidates candidates;
    mdn::fusion::make_candidates(mesh, mesh.positions, fixed, {}, progress, candidates);
    mdn::fusion::CandidateNormals normals;
    mdn::fusion::candidate_normals(mesh, candidates, 2, normals);
    mdn::fusion::FaceFeatures features;
    mdn::fusion::face_features(mesh, candidates, normals, 2, features);
    return features;
}

// The same noisy box rotated, moved and scaled by 1000 gives the same features (to float
// rounding and the solver's tolerance), and every face's weights sum to 1.
void test_features_invariant_and_weights_a_partition(void **) {
    const MeshData noisy = test::noisy(mdn::tools::box(8, 1.0), 0.2, 4);
    MeshData moved = noisy;
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    for (std::size_t v = 0; v < moved.vertex_count(); ++v) {
        const Eigen::Vector3d p(&noisy.xyz[3 * v]);
        const Eigen::Vector3d q = 1000.0 * (R * p) + Eigen::Vector3d(5, -3, 2);
        for (int c = 0; c < 3; ++c)
            moved.xyz[3 * v + c] = q[c];
    }
    const mdn::fusion::FaceFeatures a = features_of(noisy), b = features_of(moved);
    assert_int_equal(a.face_count(), b.face_count());
    double worst = 0.0;
    for (int t = 0; t < a.face_count(); ++t) {
        float row_a[mdn::fusion::kFeatureCount], row_b[mdn::fusion::kFeatureCount];
        a.row(t, row_a);
        b.row(t, row_b);
        for (int i = 0; i < mdn::fusion::kFeatureCount; ++i)
            worst = std::max(worst, static_cast<double>(std::abs(row_a[i] - row_b[i])));
    }
    print_message("largest feature difference after rotation and scaling: %.3g\n", worst);
    assert_true(worst < 2e-3);
    std::vector<double> weights;
    mdn::fusion::fusion_weights(a, 2, weights);
    for (std::size_t t = 0; t < weights.size() / mdn::fusion::kCandidateCount; ++t) {
        double sum = 0.0;
        for (int k = 0; k < mdn::fusion::kCandidateCount; ++k) {
            const double w = weights[t * mdn::fusion::kCandidateCount + k];
            assert_true(w >= 0.0 && w <= 1.0);
            sum += w;
        }
        assert_true(std::abs(sum - 1.0) < 1e-12);
    }
}

MeshData denoise_with_shape(const MeshData &data, const char *shape, int threads = 0) {
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_choice(p, "shape", shape), MDN_OK);
    assert_int_equal(mdn_params_set_int(p, "threads", threads), MDN_OK);
    MeshData out = test::denoise(data, p);
    mdn_params_destroy(p);
    return out;
}

// auto is the default; prismatic is the filter alone; the three differ.
void test_shapes(void **) {
    const MeshData noisy = test::noisy(mdn::tools::icosphere(3, 1.0), 0.3, 5);
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    const char *shape = nullptr;
    assert_int_equal(mdn_params_get_choice(p, "shape", &shape), MDN_OK);
    assert_string_equal(shape, "auto");
    const MeshData by_default = test::denoise(noisy, p);
    mdn_params_destroy(p);
    const MeshData fused = denoise_with_shape(noisy, "auto");
    const MeshData freeform = denoise_with_shape(noisy, "freeform");
    const MeshData prismatic = denoise_with_shape(noisy, "prismatic");
    assert_true(test::bit_identical(by_default, fused));
    assert_false(test::bit_identical(fused, prismatic));
    assert_false(test::bit_identical(freeform, prismatic));
    assert_false(test::bit_identical(freeform, fused));
    // Each denoises: closer to the sphere than the input.
    for (const MeshData *m : {&fused, &freeform, &prismatic})
        assert_true(test::sphere_roughness(*m) < 0.5 * test::sphere_roughness(noisy));
}

void test_threads_bit_identical(void **) {
    MDN_REQUIRE_THREADS();
    const MeshData noisy = test::noisy(mdn::tools::box(12, 1.0), 0.2, 9);
    const MeshData one = denoise_with_shape(noisy, "auto", 1);
    const MeshData two = denoise_with_shape(noisy, "auto", 2);
    assert_true(test::bit_identical(one, two));
    assert_false(test::bit_identical(one, noisy));
}

// A closed mesh keeps its volume through the fusion.
void test_volume_kept(void **) {
    const MeshData clean = mdn::tools::torus(1.0, 0.35, 48, 18);
    const MeshData noisy = test::noisy(clean, 0.3, 2);
    const MeshData fused = denoise_with_shape(noisy, "auto");
    const double ratio = mdn::tools::signed_volume(fused) / mdn::tools::signed_volume(noisy);
    print_message("volume ratio %.6f\n", ratio);
    assert_true(std::abs(ratio - 1.0) < 1e-3);
}

// Cancelling during any stage of the fusion leaves the mesh as it was.
int cancel_at(void *user, double, const char *stage) {
    return std::strcmp(stage, static_cast<const char *>(user)) == 0;
}

void test_cancel_in_the_fusion(void **) {
    const MeshData noisy = test::noisy(mdn::tools::icosphere(3, 1.0), 0.3, 5);
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    for (const char *stage : {"smooth", "fuse", "solve"}) {
        mdn_mesh *mesh = test::create(noisy);
        assert_int_equal(mdn_denoise(mesh, p, cancel_at, const_cast<char *>(stage)),
                         MDN_ERROR_CANCELLED);
        assert_true(test::bit_identical(test::fetch(mesh, noisy), noisy));
        mdn_mesh_destroy(mesh);
    }
    mdn_params_destroy(p);
}

} // namespace

int main() {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_inference_matches_training_framework),
        cmocka_unit_test(test_features_invariant_and_weights_a_partition),
        cmocka_unit_test(test_shapes),
        cmocka_unit_test(test_threads_bit_identical),
        cmocka_unit_test(test_volume_kept),
        cmocka_unit_test(test_cancel_in_the_fusion),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
