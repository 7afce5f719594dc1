// The common controls of c-api.md, "Additions: controls": strength, one smoothness knob for
// every method. At 0.5 it is the defaults bit for bit; the method noise (mean |v_in - v_out|)
// rises strictly with it at 0.1, 0.3, 0.5, 0.7, 0.9 for every method on the benchmark meshes
// (CGAL's data, scripts/fetch_data.sh) and on shapes made in code; a parameter set explicitly
// (or by a preset) is not moved by it, in tiled runs too; values outside [0, 1] are refused.
#include "support.hpp"

namespace {

using test::MeshData;

double method_noise(const MeshData &in, const MeshData &out) {
    double sum = 0.0;
    for (std::size_t v = 0; v < in.vertex_count(); ++v) {
        double d2 = 0.0;
        for (int k = 0; k < 3; ++k) {
            const double d = out.xyz[3 * v + k] - in.xyz[3 * v + k];
            d2 += d * d;
        }
        sum += std::sqrt(d2);
    }
    return sum / static_cast<double>(in.vertex_count());
}

MeshData denoised_at(const MeshData &m, mdn_method method, double strength) {
    mdn_params *p = test::params(method);
    assert_int_equal(mdn_params_set_double(p, "strength", strength), MDN_OK);
    const MeshData out = test::denoise(m, p);
    mdn_params_destroy(p);
    return out;
}

void check_rises(const char *name, const MeshData &m) {
    for (std::size_t index = 0; index < mdn_method_count(); ++index) {
        const mdn_method method = static_cast<mdn_method>(index);
        double previous = 0.0;
        std::string figures;
        for (double strength : {0.1, 0.3, 0.5, 0.7, 0.9}) {
            const double noise = method_noise(m, denoised_at(m, method, strength));
            figures += " " + std::to_string(noise);
            if (!(noise > previous))
                fail_msg("%s, %s: method noise %g at strength %g is not above %g (%s)", name,
                         mdn_method_name(method), noise, strength, previous, figures.c_str());
            previous = noise;
        }
        print_message("%s, %s:%s\n", name, mdn_method_name(method), figures.c_str());
    }
}

void test_strength_half_is_the_defaults(void **) {
    const MeshData m = test::noisy(mdn::tools::box(12, 1.0), 0.3, 3);
    for (std::size_t index = 0; index < mdn_method_count(); ++index) {
        mdn_params *p = test::params(static_cast<mdn_method>(index));
        const MeshData plain = test::denoise(m, p);
        assert_true(
            test::bit_identical(denoised_at(m, static_cast<mdn_method>(index), 0.5), plain));
        double value = -1.0;
        assert_int_equal(mdn_params_get_double(p, "strength", &value), MDN_OK);
        assert_true(value == 0.5);
        for (double bad : {-0.01, 1.01, std::nan("")})
            assert_int_equal(mdn_params_set_double(p, "strength", bad), MDN_ERROR_INVALID_ARGUMENT);
        mdn_params_destroy(p);
    }
}

void test_explicit_parameters_override_the_strength(void **) {
    const MeshData m = test::noisy(mdn::tools::icosphere(3, 1.0), 0.3, 4);
    mdn_params *p = test::params(MDN_METHOD_TAUBIN);
    const MeshData plain = test::denoise(m, p);
    long long iterations = 0;
    assert_int_equal(mdn_params_set_double(p, "strength", 0.9), MDN_OK);
    assert_int_equal(mdn_params_get_int(p, "iterations", &iterations), MDN_OK);
    assert_true(iterations > 10); // moved: the value a run uses
    assert_int_equal(mdn_params_set_int(p, "iterations", 10), MDN_OK);
    assert_true(test::bit_identical(test::denoise(m, p), plain));
    // A preset's values are set values too (bilateral's paper preset sets both its strength
    // rules, iterations and sigma_s), and a preset resets the strength.
    mdn_params *b = test::params(MDN_METHOD_BILATERAL);
    assert_int_equal(mdn_params_set_double(b, "strength", 0.9), MDN_OK);
    assert_int_equal(mdn_params_apply_preset(b, "paper"), MDN_OK);
    double strength = 0.0;
    assert_int_equal(mdn_params_get_double(b, "strength", &strength), MDN_OK);
    assert_true(strength == 0.5);
    const MeshData paper = test::denoise(m, b);
    assert_int_equal(mdn_params_set_double(b, "strength", 0.9), MDN_OK);
    assert_true(test::bit_identical(test::denoise(m, b), paper));
    mdn_params_destroy(b);
    mdn_params_destroy(p);
}

MeshData denoised_tiled(const MeshData &m, const mdn_params *p, std::size_t tile_vertices) {
    mdn_mesh *mesh = test::create(m);
    assert_int_equal(mdn_denoise_tiled(mesh, p, tile_vertices, nullptr, nullptr), MDN_OK);
    const MeshData out = test::fetch(mesh, m);
    mdn_mesh_destroy(mesh);
    return out;
}

// A tiled run (gradient-nlm, the one method that tiles) uses the strength's values too: the
// same result as the values it moved, set explicitly, and a different one from the defaults.
void test_tiled_runs_follow_the_strength(void **) {
    const MeshData m = test::noisy(mdn::tools::icosphere(4, 1.0), 0.3, 7);
    mdn_params *strong = test::params(MDN_METHOD_GRADIENT_NLM),
               *spelled = test::params(MDN_METHOD_GRADIENT_NLM),
               *plain = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_double(strong, "strength", 0.8), MDN_OK);
    for (std::size_t k = 0; k < mdn_params_count(strong); ++k) {
        const char *name = mdn_params_name(strong, k);
        double value = 0.0;
        mdn_param_type type = MDN_PARAM_DOUBLE;
        assert_int_equal(mdn_params_get_double(strong, name, &value), MDN_OK);
        assert_int_equal(mdn_params_type(strong, name, &type), MDN_OK);
        if (std::strcmp(name, "strength") == 0) continue;
        assert_int_equal(type == MDN_PARAM_DOUBLE
                             ? mdn_params_set_double(spelled, name, value)
                             : mdn_params_set_int(spelled, name, std::llround(value)),
                         MDN_OK);
    }
    const MeshData tiled = denoised_tiled(m, strong, 700);
    assert_true(test::bit_identical(tiled, denoised_tiled(m, spelled, 700)));
    assert_false(test::bit_identical(tiled, denoised_tiled(m, plain, 700)));
    mdn_params_destroy(plain);
    mdn_params_destroy(spelled);
    mdn_params_destroy(strong);
}

void test_method_noise_rises_with_strength_on_shapes(void **) {
    check_rises("sphere", test::noisy(mdn::tools::icosphere(4, 1.0), 0.3, 5));
    check_rises("box", test::noisy(mdn::tools::box(16, 1.0), 0.3, 6));
}

void test_method_noise_rises_with_strength_on_the_benchmark(void **) {
    for (const char *name : {"fandisk.off", "ChineseDragon-10kv.off", "armadillo.off",
                             "bunny00.off", "holes.off", "turbine.off"}) {
        const MeshData clean = mdn::tools::read_mesh(test::data_mesh(name));
        check_rises(name, test::noisy(clean, 0.2, 1));
    }
}

} // namespace

int main() {
    const CMUnitTest tests[] = {
        cmocka_unit_test(test_strength_half_is_the_defaults),
        cmocka_unit_test(test_explicit_parameters_override_the_strength),
        cmocka_unit_test(test_tiled_runs_follow_the_strength),
        cmocka_unit_test(test_method_noise_rises_with_strength_on_shapes),
        cmocka_unit_test(test_method_noise_rises_with_strength_on_the_benchmark),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
