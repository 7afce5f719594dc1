// Every C API function, its error paths and its contract (ownership, atomicity, thread-local
// errors), on small meshes made in code.
#include "support.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

using test::MeshData;

namespace {

// A tetrahedron plus one isolated vertex (index 4).
MeshData tetrahedron_with_isolated_vertex() {
    MeshData m;
    m.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 5, 5, 5};
    m.triangles = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    return m;
}

mdn_status create_status(const MeshData &m) {
    mdn_mesh *mesh = reinterpret_cast<mdn_mesh *>(0x1);
    const mdn_status status = mdn_mesh_create(m.xyz.data(), m.vertex_count(), m.triangles.data(),
                                              m.triangle_count(), &mesh);
    if (status != MDN_OK) assert_null(mesh); // *out is NULL on failure
    mdn_mesh_destroy(status == MDN_OK ? mesh : nullptr);
    return status;
}

void test_versions(void **) {
    assert_int_equal(mdn_version(), MDN_VERSION);
    assert_int_equal(mdn_version() >> 16, MDN_VERSION_MAJOR);
    char expected[32];
    std::snprintf(expected, sizeof expected, "%d.%d.%d", MDN_VERSION_MAJOR, MDN_VERSION_MINOR,
                  MDN_VERSION_PATCH);
    assert_string_equal(mdn_version_string(), expected);
}

void test_status_strings(void **) {
    assert_string_equal(mdn_status_string(MDN_OK), "ok");
    assert_string_equal(mdn_status_string(MDN_ERROR_INVALID_ARGUMENT), "invalid argument");
    assert_string_equal(mdn_status_string(MDN_ERROR_INVALID_MESH), "invalid mesh");
    assert_string_equal(mdn_status_string(MDN_ERROR_OUT_OF_MEMORY), "out of memory");
    assert_string_equal(mdn_status_string(MDN_ERROR_NUMERICAL), "numerical failure");
    assert_string_equal(mdn_status_string(MDN_ERROR_CANCELLED), "cancelled");
    assert_string_equal(mdn_status_string(MDN_ERROR_INTERNAL), "internal error");
    assert_string_equal(mdn_status_string(static_cast<mdn_status>(77)), "unknown status");
}

void test_last_error_is_thread_local(void **) {
    MeshData bad = tetrahedron_with_isolated_vertex();
    bad.triangles[5] = 99;
    assert_int_equal(create_status(bad), MDN_ERROR_INVALID_MESH);
    assert_true(
        test::contains(mdn_last_error(), "triangle 1 uses vertex 99 but the mesh has 5 vertices"));
    std::string other_thread_message = "unset";
    std::thread([&] { other_thread_message = mdn_last_error(); }).join();
    assert_string_equal(other_thread_message.c_str(), "");
    // A successful call does not clear the message.
    mdn_params *p = test::params(MDN_METHOD_TAUBIN);
    mdn_params_destroy(p);
    assert_true(test::contains(mdn_last_error(), "uses vertex 99"));
}

void test_create_and_fetch_packed(void **) {
    const MeshData m = tetrahedron_with_isolated_vertex();
    mdn_mesh *mesh = test::create(m);
    assert_int_equal(mdn_mesh_vertex_count(mesh), 5);
    assert_int_equal(mdn_mesh_triangle_count(mesh), 4);
    assert_int_equal(mdn_mesh_vertex_count(nullptr), 0);
    assert_int_equal(mdn_mesh_triangle_count(nullptr), 0);
    assert_true(test::bit_identical(test::fetch(mesh, m), m));
    mdn_mesh_destroy(mesh);
    mdn_mesh_destroy(nullptr);
}

// An interleaved vertex record as a renderer would keep it: position, then other attributes.
struct Vertex32 {
    float position[3];
    float normal[3];
    std::uint32_t colour;
    float pad;
};
struct Triangle64 {
    std::uint64_t index[3];
    std::uint64_t material;
};

void test_create_strided_interleaved(void **) {
    const MeshData m = test::noisy(mdn::tools::icosphere(2, 1.0), 0.1, 3);
    std::vector<Vertex32> vertices(m.vertex_count());
    std::vector<Triangle64> triangles(m.triangle_count());
    MeshData rounded = m;
    for (std::size_t v = 0; v < vertices.size(); ++v)
        for (int k = 0; k < 3; ++k) {
            vertices[v].position[k] = static_cast<float>(m.xyz[3 * v + k]);
            rounded.xyz[3 * v + k] = vertices[v].position[k];
        }
    for (std::size_t t = 0; t < triangles.size(); ++t)
        for (int k = 0; k < 3; ++k)
            triangles[t].index[k] = m.triangles[3 * t + k];

    mdn_mesh *strided = nullptr;
    assert_int_equal(mdn_mesh_create_strided(vertices.data(), MDN_FLOAT32, sizeof(Vertex32),
                                             vertices.size(), triangles.data(), MDN_UINT64,
                                             sizeof(Triangle64), triangles.size(), &strided),
                     MDN_OK);
    // Float input widens exactly: the same mesh as the packed doubles of the rounded values.
    assert_true(test::bit_identical(test::fetch(strided, m), rounded));

    // The float and double paths denoise identically when given the same values.
    mdn_mesh *packed = test::create(rounded);
    mdn_params *p = test::params(MDN_METHOD_TAUBIN);
    assert_int_equal(mdn_denoise(strided, p, nullptr, nullptr), MDN_OK);
    assert_int_equal(mdn_denoise(packed, p, nullptr, nullptr), MDN_OK);
    const MeshData a = test::fetch(strided, m), b = test::fetch(packed, m);
    assert_true(test::bit_identical(a, b));

    // Strided float output writes only the positions and rounds to nearest.
    for (Vertex32 &v : vertices)
        v.colour = 0xdeadbeef;
    assert_int_equal(mdn_mesh_get_vertices_strided(strided, vertices.data(), MDN_FLOAT32,
                                                   sizeof(Vertex32), vertices.size()),
                     MDN_OK);
    for (std::size_t v = 0; v < vertices.size(); ++v) {
        assert_int_equal(vertices[v].colour, 0xdeadbeef);
        for (int k = 0; k < 3; ++k)
            assert_true(vertices[v].position[k] == static_cast<float>(a.xyz[3 * v + k]));
    }
    // Strided double output with padding between records.
    std::vector<double> wide(4 * m.vertex_count(), -7.0);
    assert_int_equal(mdn_mesh_get_vertices_strided(strided, wide.data(), MDN_FLOAT64,
                                                   4 * sizeof(double), m.vertex_count()),
                     MDN_OK);
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
        assert_true(wide[4 * v + 3] == -7.0);
        for (int k = 0; k < 3; ++k)
            assert_true(wide[4 * v + k] == a.xyz[3 * v + k]);
    }
    mdn_params_destroy(p);
    mdn_mesh_destroy(strided);
    mdn_mesh_destroy(packed);
}

void test_invalid_meshes(void **) {
    const MeshData good = tetrahedron_with_isolated_vertex();
    MeshData m = good;
    m.xyz[3 * 3 + 1] = std::nan("");
    assert_int_equal(create_status(m), MDN_ERROR_INVALID_MESH);
    assert_true(test::contains(mdn_last_error(), "vertex 3 has a non-finite coordinate (y"));

    m = good;
    m.xyz[2] = std::numeric_limits<double>::infinity();
    assert_int_equal(create_status(m), MDN_ERROR_INVALID_MESH);
    assert_true(test::contains(mdn_last_error(), "vertex 0 has a non-finite coordinate (z"));

    m = good;
    m.triangles[11] = 5;
    assert_int_equal(create_status(m), MDN_ERROR_INVALID_MESH);
    assert_true(
        test::contains(mdn_last_error(), "triangle 3 uses vertex 5 but the mesh has 5 vertices"));

    m = good;
    m.triangles[4] = m.triangles[3];
    assert_int_equal(create_status(m), MDN_ERROR_INVALID_MESH);
    assert_true(test::contains(mdn_last_error(), "triangle 1 repeats a vertex"));

    mdn_mesh *mesh = nullptr;
    assert_int_equal(mdn_mesh_create(good.xyz.data(), 0, good.triangles.data(), 4, &mesh),
                     MDN_ERROR_INVALID_MESH);
    assert_true(test::contains(mdn_last_error(), "no vertices"));
    assert_int_equal(mdn_mesh_create(good.xyz.data(), 5, good.triangles.data(), 0, &mesh),
                     MDN_ERROR_INVALID_MESH);
    assert_true(test::contains(mdn_last_error(), "no triangles"));
    assert_null(mesh);

    // A float32 NaN is caught too, naming the vertex.
    std::vector<float> f(good.xyz.begin(), good.xyz.end());
    f[4 * 3] = std::nanf("");
    assert_int_equal(mdn_mesh_create_strided(f.data(), MDN_FLOAT32, 0, 5, good.triangles.data(),
                                             MDN_UINT32, 0, 4, &mesh),
                     MDN_ERROR_INVALID_MESH);
    assert_true(test::contains(mdn_last_error(), "vertex 4 has a non-finite coordinate (x"));
    // A uint64 index beyond 32 bits is out of range, not truncated.
    std::vector<std::uint64_t> wide(good.triangles.begin(), good.triangles.end());
    wide[0] = (1ull << 32);
    assert_int_equal(mdn_mesh_create_strided(good.xyz.data(), MDN_FLOAT64, 0, 5, wide.data(),
                                             MDN_UINT64, 0, 4, &mesh),
                     MDN_ERROR_INVALID_MESH);
    assert_true(test::contains(mdn_last_error(), "triangle 0 uses vertex 4294967296"));
}

void test_invalid_arguments(void **) {
    const MeshData good = tetrahedron_with_isolated_vertex();
    mdn_mesh *mesh = nullptr;
    assert_int_equal(mdn_mesh_create(nullptr, 5, good.triangles.data(), 4, &mesh),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "positions is NULL"));
    assert_int_equal(mdn_mesh_create(good.xyz.data(), 5, nullptr, 4, &mesh),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "triangles is NULL"));
    assert_int_equal(mdn_mesh_create(good.xyz.data(), 5, good.triangles.data(), 4, nullptr),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "out is NULL"));

    // Strides smaller than one element.
    assert_int_equal(mdn_mesh_create_strided(good.xyz.data(), MDN_FLOAT64, 16, 5,
                                             good.triangles.data(), MDN_UINT32, 0, 4, &mesh),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(),
                               "position stride 16 is smaller than one element (24 bytes)"));
    assert_int_equal(mdn_mesh_create_strided(good.xyz.data(), MDN_FLOAT64, 0, 5,
                                             good.triangles.data(), MDN_UINT32, 8, 4, &mesh),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "triangle stride 8"));
    // Counts whose byte size overflows size_t: rejected before any memory is read.
    const std::size_t huge = std::numeric_limits<std::size_t>::max() / 8;
    assert_int_equal(mdn_mesh_create(good.xyz.data(), huge, good.triangles.data(), 4, &mesh),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "overflows"));
    assert_int_equal(mdn_mesh_create(good.xyz.data(), 5, good.triangles.data(), huge, &mesh),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "triangle count"));
    // Counts that fit in memory arithmetic but exceed the library's index range.
    assert_int_equal(
        mdn_mesh_create(good.xyz.data(), (std::size_t)1 << 31, good.triangles.data(), 4, &mesh),
        MDN_ERROR_INVALID_MESH);
    assert_true(test::contains(mdn_last_error(), "at most 2147483647"));
    // Unknown enum values.
    assert_int_equal(mdn_mesh_create_strided(good.xyz.data(), static_cast<mdn_scalar>(9), 0, 5,
                                             good.triangles.data(), MDN_UINT32, 0, 4, &mesh),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "unknown scalar type 9"));
    assert_int_equal(mdn_mesh_create_strided(good.xyz.data(), MDN_FLOAT64, 0, 5,
                                             good.triangles.data(), static_cast<mdn_index>(4), 0, 4,
                                             &mesh),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "unknown index type 4"));
    assert_null(mesh);
}

void test_fetch_errors_leave_buffer(void **) {
    const MeshData m = tetrahedron_with_isolated_vertex();
    mdn_mesh *mesh = test::create(m);
    std::vector<double> small(3 * 4, 42.0);
    assert_int_equal(mdn_mesh_get_vertices(mesh, small.data(), 4), MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "holds 4 vertices but the mesh has 5"));
    for (double v : small)
        assert_true(v == 42.0);
    assert_int_equal(mdn_mesh_get_vertices(nullptr, small.data(), 4), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_mesh_get_vertices(mesh, nullptr, 5), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_mesh_get_vertices_strided(mesh, small.data(), MDN_FLOAT32, 8, 5),
                     MDN_ERROR_INVALID_ARGUMENT);
    mdn_mesh_destroy(mesh);
}

void test_methods_by_name(void **) {
    assert_int_equal(mdn_method_count(), 5);
    const char *names[] = {"gradient-nlm", "bilateral", "vertex-nlm", "taubin", "laplacian"};
    for (int m = 0; m < 5; ++m) {
        assert_string_equal(mdn_method_name(static_cast<mdn_method>(m)), names[m]);
        mdn_method found = MDN_METHOD_LAPLACIAN;
        assert_int_equal(mdn_method_from_name(names[m], &found), MDN_OK);
        assert_int_equal(found, m);
    }
    assert_null(mdn_method_name(static_cast<mdn_method>(5)));
    mdn_method unchanged = MDN_METHOD_TAUBIN;
    assert_int_equal(mdn_method_from_name("gaussian", &unchanged), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(unchanged, MDN_METHOD_TAUBIN);
    assert_true(test::contains(mdn_last_error(), "valid methods: gradient-nlm, bilateral"));
    assert_int_equal(mdn_method_from_name(nullptr, &unchanged), MDN_ERROR_INVALID_ARGUMENT);
}

void test_params_introspection(void **) {
    for (std::size_t m = 0; m < mdn_method_count(); ++m) {
        mdn_params *p = test::params(static_cast<mdn_method>(m));
        assert_int_equal(mdn_params_method(p), m);
        const std::size_t count = mdn_params_count(p);
        assert_true(count >= 1);
        assert_null(mdn_params_name(p, count));
        for (std::size_t i = 0; i < count; ++i) {
            const char *name = mdn_params_name(p, i);
            assert_non_null(name);
            double lo, hi, def, value;
            mdn_param_type type;
            assert_int_equal(mdn_params_bounds(p, name, &lo, &hi), MDN_OK);
            assert_int_equal(mdn_params_default(p, name, &def), MDN_OK);
            assert_int_equal(mdn_params_get_double(p, name, &value), MDN_OK);
            assert_int_equal(mdn_params_type(p, name, &type), MDN_OK);
            assert_true(lo <= def && def <= hi);
            assert_true(value == def);
            assert_non_null(mdn_params_description(p, name));
            assert_true(std::strlen(mdn_params_description(p, name)) > 10);
            if (type == MDN_PARAM_CHOICE) {
                assert_non_null(mdn_params_choice_name(p, name, static_cast<std::size_t>(hi)));
                assert_null(mdn_params_choice_name(p, name, static_cast<std::size_t>(hi) + 1));
            } else {
                assert_null(mdn_params_choice_name(p, name, 0));
            }
        }
        mdn_params_destroy(p);
    }
    mdn_params *p = nullptr;
    assert_int_equal(mdn_params_create(static_cast<mdn_method>(17), &p),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_null(p);
    assert_int_equal(mdn_params_create(MDN_METHOD_TAUBIN, nullptr), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_params_count(nullptr), 0);
    assert_null(mdn_params_name(nullptr, 0));
    assert_null(mdn_params_description(nullptr, "iterations"));
    mdn_params_destroy(nullptr);
}

void test_params_set_get(void **) {
    mdn_params *p = test::params(MDN_METHOD_TAUBIN);
    double value;
    long long integer;
    assert_int_equal(mdn_params_set_int(p, "iterations", 7), MDN_OK);
    assert_int_equal(mdn_params_get_int(p, "iterations", &integer), MDN_OK);
    assert_int_equal(integer, 7);
    assert_int_equal(mdn_params_set_double(p, "lambda", 0.25), MDN_OK);
    assert_int_equal(mdn_params_get_double(p, "lambda", &value), MDN_OK);
    assert_true(value == 0.25);
    // An integer is accepted for a double parameter.
    assert_int_equal(mdn_params_set_int(p, "lambda", 1), MDN_OK);
    assert_int_equal(mdn_params_get_double(p, "lambda", &value), MDN_OK);
    assert_true(value == 1.0);

    // Rejections leave the value as it was.
    assert_int_equal(mdn_params_set_double(p, "lambda", 1.5), MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "'lambda' of method taubin must lie in"));
    assert_int_equal(mdn_params_set_double(p, "lambda", std::nan("")), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_params_set_int(p, "iterations", 0), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_params_set_double(p, "iterations", 3.0), MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "is an integer"));
    assert_int_equal(mdn_params_set_double(p, "sigma", 1.0), MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(
        mdn_last_error(), "has no parameter 'sigma'; its parameters are: iterations, lambda, mu"));
    assert_int_equal(mdn_params_set_int(nullptr, "iterations", 3), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_params_set_int(p, nullptr, 3), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_params_get_int(p, "lambda", &integer), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_params_get_double(p, "nope", &value), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_params_get_int(p, "iterations", &integer), MDN_OK);
    assert_int_equal(integer, 7);
    assert_int_equal(mdn_params_get_double(p, "lambda", &value), MDN_OK);
    assert_true(value == 1.0);

    // Choices by option name or index.
    const char *option = nullptr;
    assert_int_equal(mdn_params_get_choice(p, "weights", &option), MDN_OK);
    assert_string_equal(option, "uniform");
    assert_int_equal(mdn_params_set_choice(p, "weights", "cotangent"), MDN_OK);
    assert_int_equal(mdn_params_get_choice(p, "weights", &option), MDN_OK);
    assert_string_equal(option, "cotangent");
    assert_int_equal(mdn_params_set_choice(p, "weights", "mean-value"), MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "valid options: uniform, cotangent"));
    assert_int_equal(mdn_params_set_int(p, "weights", 0), MDN_OK);
    assert_int_equal(mdn_params_get_choice(p, "weights", &option), MDN_OK);
    assert_string_equal(option, "uniform");
    assert_int_equal(mdn_params_set_int(p, "weights", 2), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_params_set_choice(p, "iterations", "uniform"), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_params_get_choice(p, "iterations", &option), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_params_set_double(p, "weights", 1.0), MDN_ERROR_INVALID_ARGUMENT);

    // Presets: a method without presets rejects any name and keeps its values.
    assert_null(mdn_params_preset_name(p, 0));
    assert_int_equal(mdn_params_apply_preset(p, "paper"), MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "has no preset 'paper'"));
    assert_int_equal(mdn_params_get_int(p, "iterations", &integer), MDN_OK);
    assert_int_equal(integer, 7);
    mdn_params_destroy(p);
}

void test_every_method_denoises(void **) {
    const MeshData m = test::noisy(mdn::tools::icosphere(2, 1.0), 0.2, 1);
    for (std::size_t method = 0; method < mdn_method_count(); ++method) {
        mdn_params *p = test::params(static_cast<mdn_method>(method));
        mdn_mesh *mesh = test::create(m);
        assert_int_equal(mdn_denoise(mesh, p, nullptr, nullptr), MDN_OK);
        assert_false(test::bit_identical(test::fetch(mesh, m), m)); // it really did something
        mdn_mesh_destroy(mesh);
        mdn_params_destroy(p);
    }
    // NULL params: the default method with its defaults.
    mdn_mesh *mesh = test::create(m);
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_denoise(mesh, nullptr, nullptr, nullptr), MDN_OK);
    assert_true(test::bit_identical(test::fetch(mesh, m), test::denoise(m, p)));
    assert_int_equal(mdn_denoise(nullptr, nullptr, nullptr, nullptr), MDN_ERROR_INVALID_ARGUMENT);
    mdn_mesh_destroy(mesh);
    mdn_params_destroy(p);
}

struct ProgressLog {
    std::vector<double> fractions;
    double cancel_at = 2.0; // never
    bool stages_named = true;
};

int log_progress(void *user, double fraction, const char *stage) {
    auto *log = static_cast<ProgressLog *>(user);
    log->fractions.push_back(fraction);
    log->stages_named = log->stages_named && stage != nullptr && stage[0] != '\0';
    return fraction >= log->cancel_at;
}

// The noise estimate on shapes a quadric follows: within 10% of the known sigma, isotropic
// noise and noise along the normals, on a closed sphere and an open plane; scale-equivariant,
// 0 for a clean plane, errors for NULL.
void test_noise_estimate(void **) {
    struct Case {
        MeshData clean;
        double level;
        mdn::tools::NoiseDirection direction;
    };
    const Case cases[] = {
        {mdn::tools::icosphere(5, 1.0), 0.1, mdn::tools::NoiseDirection::Isotropic},
        {mdn::tools::icosphere(5, 1.0), 0.4, mdn::tools::NoiseDirection::Normal},
        {mdn::tools::grid_patch(80, 1.0), 0.2, mdn::tools::NoiseDirection::Isotropic},
        {mdn::tools::torus(1.0, 0.4, 200, 80), 0.3, mdn::tools::NoiseDirection::Normal},
    };
    for (const Case &c : cases) {
        MeshData noisy = c.clean;
        mdn::tools::add_gaussian_noise(noisy, c.level, 7, c.direction);
        const double truth = c.level * mdn::tools::mean_edge_length(c.clean);
        for (double scale : {1.0, 1e-6, 1e9}) {
            MeshData scaled = noisy;
            for (double &x : scaled.xyz)
                x *= scale;
            mdn_mesh *mesh = test::create(scaled);
            double sigma = -1.0;
            assert_int_equal(mdn_mesh_estimate_noise(mesh, &sigma), MDN_OK);
            print_message("level %.1f: estimate / truth %.3f (scale %g)\n", c.level,
                          sigma / (truth * scale), scale);
            assert_true(std::abs(sigma / (truth * scale) - 1.0) < 0.1);
            // The unit of the length parameters, each edge once: the noise in mean edges.
            double edge = -1.0;
            assert_int_equal(mdn_mesh_mean_edge_length(mesh, &edge), MDN_OK);
            const double expected_edge = mdn::tools::mean_edge_length(scaled);
            assert_true(std::abs(edge / expected_edge - 1.0) < 1e-12);
            assert_true(std::abs(sigma / edge / c.level - 1.0) < 0.15);
            mdn_mesh_destroy(mesh);
        }
    }
    mdn_mesh *clean = test::create(mdn::tools::grid_patch(30, 1.0));
    double sigma = -1.0;
    assert_int_equal(mdn_mesh_estimate_noise(clean, &sigma), MDN_OK);
    assert_true(sigma < 1e-12);
    assert_int_equal(mdn_mesh_estimate_noise(clean, nullptr), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_mesh_estimate_noise(nullptr, &sigma), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_mesh_mean_edge_length(clean, nullptr), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_mesh_mean_edge_length(nullptr, &sigma), MDN_ERROR_INVALID_ARGUMENT);
    mdn_mesh_destroy(clean);
}

void test_progress_and_cancellation(void **) {
    const MeshData m = test::noisy(mdn::tools::icosphere(3, 1.0), 0.2, 2);
    for (std::size_t index = 0; index < mdn_method_count(); ++index) {
        mdn_params *p = test::params(static_cast<mdn_method>(index));
        mdn_mesh *mesh = test::create(m);
        ProgressLog full;
        assert_int_equal(mdn_denoise(mesh, p, log_progress, &full), MDN_OK);
        assert_true(full.fractions.size() >= 3);
        assert_true(full.stages_named);
        for (std::size_t i = 1; i < full.fractions.size(); ++i)
            assert_true(full.fractions[i] >= full.fractions[i - 1]);
        assert_true(full.fractions.front() >= 0.0 && full.fractions.back() == 1.0);

        // Cancelling half-way leaves the vertices bit-identical.
        mdn_mesh_destroy(mesh);
        mesh = test::create(m);
        ProgressLog half;
        half.cancel_at = 0.5;
        assert_int_equal(mdn_denoise(mesh, p, log_progress, &half), MDN_ERROR_CANCELLED);
        assert_true(test::contains(mdn_last_error(), "cancelled"));
        assert_true(half.fractions.back() >= 0.5 && half.fractions.back() < 1.0);
        assert_true(test::bit_identical(test::fetch(mesh, m), m));
        mdn_mesh_destroy(mesh);
        mdn_params_destroy(p);
    }
}

// A callback that runs library loops itself (another mesh's noise estimate) is not re-entered
// by the heartbeat of those loops: the progress of one call never nests.
struct Nesting {
    mdn_mesh *other = nullptr;
    int depth = 0, deepest = 0, calls = 0;
};

int nested_work(void *user, double, const char *) {
    auto *n = static_cast<Nesting *>(user);
    n->deepest = std::max(n->deepest, ++n->depth);
    if (n->calls++ == 0) {
        // Long enough for a heartbeat to be due inside the estimate's loops.
        std::this_thread::sleep_for(std::chrono::milliseconds(150));
        double sigma = 0.0;
        mdn_mesh_estimate_noise(n->other, &sigma);
    }
    --n->depth;
    return 0;
}

void test_progress_callback_is_never_reentered(void **) {
    const MeshData m = test::noisy(mdn::tools::icosphere(3, 1.0), 0.2, 2);
    Nesting nesting;
    nesting.other = test::create(test::noisy(mdn::tools::icosphere(6, 1.0), 0.2, 3));
    mdn_mesh *mesh = test::create(m);
    assert_int_equal(mdn_denoise(mesh, nullptr, nested_work, &nesting), MDN_OK);
    print_message("%d calls, deepest nesting %d\n", nesting.calls, nesting.deepest);
    assert_int_equal(nesting.deepest, 1);
    assert_true(nesting.calls >= 3);
    mdn_mesh_destroy(mesh);
    mdn_mesh_destroy(nesting.other);
}

// The fraction moves in small steps from start to end (no long stretch at one value and then
// a jump to 1: the stages' shares follow their time, bench/progress.py --eta), and the stages
// say what runs: "factorise" only under the direct solver (conjugate gradients assemble).
struct StageLog {
    std::vector<double> fractions;
    std::vector<std::string> stages;
};

int log_stage(void *user, double fraction, const char *stage) {
    StageLog &log = *static_cast<StageLog *>(user);
    log.fractions.push_back(fraction);
    log.stages.emplace_back(stage);
    return 0;
}

void test_progress_is_gradual_and_names_its_stages(void **) {
    const MeshData m = test::noisy(mdn::tools::icosphere(5, 1.0), 0.3, 9);
    for (const char *solver : {"cg", "direct"}) {
        mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
        assert_int_equal(mdn_params_set_choice(p, "solver", solver), MDN_OK);
        mdn_mesh *mesh = test::create(m);
        StageLog log;
        assert_int_equal(mdn_denoise(mesh, p, log_stage, &log), MDN_OK);
        double jump = 0.0;
        for (std::size_t i = 1; i < log.fractions.size(); ++i)
            jump = std::max(jump, log.fractions[i] - log.fractions[i - 1]);
        const auto has = [&](const char *stage) {
            return std::find(log.stages.begin(), log.stages.end(), stage) != log.stages.end();
        };
        const std::size_t finish =
            std::find(log.stages.begin(), log.stages.end(), "finish") - log.stages.begin();
        print_message("%s: %zu reports, largest step %.3f, %.3f before finishing\n", solver,
                      log.fractions.size(), jump, log.fractions[finish - 1]);
        assert_true(jump <= 0.15);
        assert_true(finish < log.stages.size() && log.fractions[finish - 1] >= 0.9);
        for (const char *stage : {"measure noise", "smooth domain", "filter", "solve", "fuse"})
            assert_true(has(stage));
        assert_true(has("assemble"));
        assert_true(has("factorise") == (std::strcmp(solver, "direct") == 0));
        mdn_mesh_destroy(mesh);
        mdn_params_destroy(p);
    }
}

// A progress callback that tries every call that would change the mesh being denoised (once,
// at the first report past 10%): each must fail with "mesh is being denoised" and change
// nothing, and the outer run must end exactly as a run without them.
struct Intruder {
    mdn_mesh *mesh = nullptr;
    const MeshData *replacement = nullptr;
    bool tried = false;
    std::vector<mdn_status> statuses;
    std::vector<std::string> messages;
};

int intrude(void *user, double fraction, const char *) {
    Intruder &in = *static_cast<Intruder *>(user);
    if (in.tried || fraction < 0.1) return 0;
    in.tried = true;
    const MeshData &r = *in.replacement;
    const std::vector<double> weights(r.vertex_count(), 0.5);
    const std::vector<float> single(r.xyz.begin(), r.xyz.end());
    const mdn_status statuses[] = {
        mdn_mesh_set_vertices(in.mesh, r.xyz.data(), r.vertex_count()),
        mdn_mesh_set_vertices_strided(in.mesh, single.data(), MDN_FLOAT32, 0, r.vertex_count()),
        mdn_mesh_set_vertex_weights(in.mesh, weights.data(), weights.size()),
        mdn_mesh_set_vertex_weights(in.mesh, nullptr, 0),
        mdn_denoise(in.mesh, nullptr, nullptr, nullptr),
        mdn_denoise_tiled(in.mesh, nullptr, 100, nullptr, nullptr),
    };
    for (mdn_status status : statuses) {
        in.statuses.push_back(status);
        in.messages.emplace_back(mdn_last_error());
    }
    return 0;
}

void test_callback_cannot_change_the_mesh_it_denoises(void **) {
    const MeshData m = test::noisy(mdn::tools::icosphere(4, 1.0), 0.2, 5);
    const MeshData other = test::noisy(mdn::tools::icosphere(4, 1.0), 0.4, 6);
    const std::vector<double> weights(m.vertex_count(), 1.0);
    for (int tiled = 0; tiled < 2; ++tiled) {
        mdn_mesh *plain = test::create(m);
        assert_int_equal(tiled ? mdn_denoise_tiled(plain, nullptr, 1000, nullptr, nullptr)
                               : mdn_denoise(plain, nullptr, nullptr, nullptr),
                         MDN_OK);
        const MeshData expected = test::fetch(plain, m);
        mdn_mesh_destroy(plain);

        Intruder in;
        in.mesh = test::create(m);
        in.replacement = &other;
        assert_int_equal(tiled ? mdn_denoise_tiled(in.mesh, nullptr, 1000, intrude, &in)
                               : mdn_denoise(in.mesh, nullptr, intrude, &in),
                         MDN_OK);
        assert_true(in.tried);
        for (std::size_t k = 0; k < in.statuses.size(); ++k) {
            assert_int_equal(in.statuses[k], MDN_ERROR_INVALID_ARGUMENT);
            assert_true(test::contains(in.messages[k].c_str(), "mesh is being denoised"));
        }
        assert_true(test::bit_identical(test::fetch(in.mesh, m), expected));
        // Idle again: the same calls now succeed.
        assert_int_equal(mdn_mesh_set_vertex_weights(in.mesh, weights.data(), weights.size()),
                         MDN_OK);
        assert_int_equal(mdn_mesh_set_vertices(in.mesh, other.xyz.data(), other.vertex_count()),
                         MDN_OK);
        assert_int_equal(mdn_denoise(in.mesh, nullptr, nullptr, nullptr), MDN_OK);
        mdn_mesh_destroy(in.mesh);
    }
}

// max_deviation (c-api.md, "Additions: controls"): for every method, whole and tiled, with and
// without weights, no vertex ends farther than the limit from its input, computed in double;
// vertices within it are untouched; 0 is bit-identical to no limit; bad values are refused.
double farthest(const MeshData &a, const MeshData &b) {
    double most = 0.0;
    for (std::size_t v = 0; v < a.vertex_count(); ++v) {
        const Eigen::Vector3d d(a.xyz[3 * v] - b.xyz[3 * v], a.xyz[3 * v + 1] - b.xyz[3 * v + 1],
                                a.xyz[3 * v + 2] - b.xyz[3 * v + 2]);
        most = std::max(most, d.norm());
    }
    return most;
}

// a moved back towards b along each vertex's displacement until within limit of it.
MeshData clamped(MeshData a, const MeshData &b, double limit) {
    for (std::size_t v = 0; v < a.vertex_count(); ++v) {
        const Eigen::Vector3d from(b.xyz[3 * v], b.xyz[3 * v + 1], b.xyz[3 * v + 2]);
        const Eigen::Vector3d d =
            Eigen::Vector3d(a.xyz[3 * v], a.xyz[3 * v + 1], a.xyz[3 * v + 2]) - from;
        if (d.norm() <= limit) continue;
        const Eigen::Vector3d at = from + d * (limit / d.norm());
        for (int k = 0; k < 3; ++k)
            a.xyz[3 * v + k] = at[k];
    }
    return a;
}

void test_max_deviation_holds_exactly(void **) {
    const MeshData m = test::noisy(mdn::tools::icosphere(4, 3.7), 0.3, 12);
    const double sigma = 0.3 * mdn::tools::mean_edge_length(mdn::tools::icosphere(4, 3.7));
    std::vector<double> weights(m.vertex_count());
    for (std::size_t v = 0; v < weights.size(); ++v)
        weights[v] = static_cast<double>(v % 4) / 3.0;
    for (std::size_t index = 0; index < mdn_method_count(); ++index) {
        mdn_params *p = test::params(static_cast<mdn_method>(index));
        const MeshData free = test::denoise(m, p);
        const double moved = farthest(free, m);
        assert_int_equal(mdn_params_set_double(p, "max_deviation", 0.0), MDN_OK);
        assert_true(test::bit_identical(test::denoise(m, p), free));
        for (double limit : {0.25 * sigma, 0.5 * sigma, sigma}) {
            assert_int_equal(mdn_params_set_double(p, "max_deviation", limit), MDN_OK);
            const MeshData limited = test::denoise(m, p);
            print_message("%s: farthest %.4g, limit %.4g -> %.4g\n",
                          mdn_method_name(static_cast<mdn_method>(index)), moved, limit,
                          farthest(limited, m));
            assert_true(farthest(limited, m) <= limit);
            // Moved back along the normal first (and held inside the iterative methods), the
            // result is nearer the true sphere than the unlimited result clamped along each
            // vertex's displacement: by 3% or more for the methods that also slide vertices
            // along the surface; bilateral and vertex-nlm move along the normal only, so only
            // the hold inside differs (within 2% of the clamp).
            const double limited_error = test::sphere_error(limited, 3.7),
                         clamped_error = test::sphere_error(clamped(free, m, limit), 3.7);
            print_message("  sphere error %.4g, clamped %.4g\n", limited_error, clamped_error);
            const bool slides = index != MDN_METHOD_BILATERAL && index != MDN_METHOD_VERTEX_NLM;
            assert_true(limited_error < (slides ? 0.97 : 1.02) * clamped_error);
            mdn_mesh *mesh = test::create(m);
            assert_int_equal(mdn_mesh_set_vertex_weights(mesh, weights.data(), weights.size()),
                             MDN_OK);
            assert_int_equal(mdn_denoise(mesh, p, nullptr, nullptr), MDN_OK);
            assert_true(farthest(test::fetch(mesh, m), m) <= limit);
            mdn_mesh_destroy(mesh);
        }
        for (double bad : {-1.0, std::nan(""), HUGE_VAL})
            assert_int_equal(mdn_params_set_double(p, "max_deviation", bad),
                             MDN_ERROR_INVALID_ARGUMENT);
        mdn_params_destroy(p);
    }
    // The filter alone runs free, so only the final projection moves its vertices: those it
    // left within the limit keep their bits.
    mdn_params *prismatic = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_choice(prismatic, "shape", "prismatic"), MDN_OK);
    const MeshData free = test::denoise(m, prismatic);
    assert_int_equal(mdn_params_set_double(prismatic, "max_deviation", 0.5 * sigma), MDN_OK);
    const MeshData limited = test::denoise(m, prismatic);
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
        const Eigen::Vector3d d(free.xyz[3 * v] - m.xyz[3 * v],
                                free.xyz[3 * v + 1] - m.xyz[3 * v + 1],
                                free.xyz[3 * v + 2] - m.xyz[3 * v + 2]);
        if (d.norm() <= 0.5 * sigma)
            for (int k = 0; k < 3; ++k)
                assert_true(limited.xyz[3 * v + k] == free.xyz[3 * v + k]);
    }
    mdn_params_destroy(prismatic);
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_double(p, "max_deviation", 0.5 * sigma), MDN_OK);
    mdn_mesh *mesh = test::create(m);
    assert_int_equal(mdn_denoise_tiled(mesh, p, 800, nullptr, nullptr), MDN_OK);
    assert_true(farthest(test::fetch(mesh, m), m) <= 0.5 * sigma);
    mdn_mesh_destroy(mesh);
    mdn_params_destroy(p);
}

// A vertex no triangle uses, wherever it lies in the caller's array and however far away,
// changes nothing in the others' results (the order and every bounding box ignore it), for
// every method, and keeps its own position.
void test_unused_vertices_change_nothing(void **) {
    const MeshData m = test::noisy(mdn::tools::grid_patch(30, 1.0), 0.2, 8);
    const std::size_t n = m.vertex_count();
    for (std::size_t index = 0; index < mdn_method_count(); ++index) {
        mdn_params *p = test::params(static_cast<mdn_method>(index));
        const MeshData plain = test::denoise(m, p);
        for (int at_front = 0; at_front < 2; ++at_front) {
            MeshData extra = m;
            const double far[3] = {1e3, -7e2, 5e2};
            if (at_front) {
                extra.xyz.insert(extra.xyz.begin(), far, far + 3);
                for (std::uint32_t &v : extra.triangles)
                    ++v;
            } else {
                extra.xyz.insert(extra.xyz.end(), far, far + 3);
            }
            const MeshData result = test::denoise(extra, p);
            const std::size_t shift = at_front ? 3 : 0, lone = at_front ? 0 : 3 * n;
            assert_memory_equal(result.xyz.data() + shift, plain.xyz.data(),
                                3 * n * sizeof(double));
            assert_memory_equal(result.xyz.data() + lone, far, sizeof far);
        }
        mdn_params_destroy(p);
    }
}

// mdn_mesh_set_vertices (c-api.md, "Additions: embedding"): new positions for the same
// triangles; a denoise afterwards is bit-identical to one on a freshly created mesh, even when
// the new positions change the internal locality order; failures leave the mesh unchanged.
void test_set_vertices(void **) {
    const MeshData first = test::noisy(mdn::tools::torus(1.0, 0.4, 40, 20), 0.2, 3);
    MeshData second = test::noisy(mdn::tools::torus(1.0, 0.4, 40, 20), 0.3, 4);
    for (std::size_t v = 0; v < second.vertex_count(); ++v) { // moved, mirrored, axes swapped
        second.xyz[3 * v] = 5.0 - 2.0 * second.xyz[3 * v];
        std::swap(second.xyz[3 * v + 1], second.xyz[3 * v + 2]);
    }
    for (int method = 0; method < static_cast<int>(mdn_method_count()); ++method) {
        mdn_params *p = test::params(static_cast<mdn_method>(method));
        const MeshData fresh = test::denoise(second, p);
        mdn_mesh *mesh = test::create(first);
        assert_int_equal(mdn_denoise(mesh, p, nullptr, nullptr), MDN_OK); // used before
        assert_int_equal(mdn_mesh_set_vertices(mesh, second.xyz.data(), second.vertex_count()),
                         MDN_OK);
        assert_true(test::bit_identical(test::fetch(mesh, second), second));
        assert_int_equal(mdn_denoise(mesh, p, nullptr, nullptr), MDN_OK);
        assert_true(test::bit_identical(test::fetch(mesh, second), fresh));
        mdn_mesh_destroy(mesh);
        mdn_params_destroy(p);
    }

    mdn_mesh *mesh = test::create(first);
    // Strided float32, a padding float after each vertex.
    std::vector<float> padded(4 * first.vertex_count());
    for (std::size_t v = 0; v < first.vertex_count(); ++v)
        for (int k = 0; k < 3; ++k)
            padded[4 * v + k] = static_cast<float>(second.xyz[3 * v + k]);
    assert_int_equal(mdn_mesh_set_vertices_strided(mesh, padded.data(), MDN_FLOAT32,
                                                   4 * sizeof(float), first.vertex_count()),
                     MDN_OK);
    const MeshData now = test::fetch(mesh, first);
    for (std::size_t v = 0; v < first.vertex_count(); ++v)
        for (int k = 0; k < 3; ++k)
            assert_true(now.xyz[3 * v + k] == static_cast<double>(padded[4 * v + k]));

    // Failures: the mesh keeps what it had.
    MeshData bad = first;
    bad.xyz[3 * 17 + 1] = std::nan("");
    assert_int_equal(mdn_mesh_set_vertices(mesh, bad.xyz.data(), bad.vertex_count()),
                     MDN_ERROR_INVALID_MESH);
    assert_true(test::contains(mdn_last_error(), "vertex 17"));
    assert_true(test::bit_identical(test::fetch(mesh, first), now));
    assert_int_equal(mdn_mesh_set_vertices(mesh, first.xyz.data(), first.vertex_count() - 1),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "vertices"));
    assert_int_equal(mdn_mesh_set_vertices(mesh, nullptr, first.vertex_count()),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(
        mdn_mesh_set_vertices_strided(mesh, padded.data(), MDN_FLOAT32, 4, first.vertex_count()),
        MDN_ERROR_INVALID_ARGUMENT); // stride smaller than a vertex
    assert_true(test::bit_identical(test::fetch(mesh, first), now));
    assert_int_equal(mdn_mesh_set_vertices(nullptr, first.xyz.data(), first.vertex_count()),
                     MDN_ERROR_INVALID_ARGUMENT);
    mdn_mesh_destroy(mesh);
}

// mdn_mesh_set_vertex_weights (c-api.md): 0 keeps a vertex bit-exactly, all ones is the same as
// none, w in (0, 1) scales the method's displacement; bad weights are refused and change nothing.
void test_vertex_weights(void **) {
    const MeshData input = test::noisy(mdn::tools::torus(1.0, 0.4, 40, 20), 0.2, 11);
    const std::size_t n = input.vertex_count();
    for (int method = 0; method < static_cast<int>(mdn_method_count()); ++method) {
        mdn_params *p = test::params(static_cast<mdn_method>(method));
        const MeshData free_result = test::denoise(input, p);
        auto weighted = [&](const std::vector<double> &w) {
            mdn_mesh *mesh = test::create(input);
            assert_int_equal(mdn_mesh_set_vertex_weights(mesh, w.data(), n), MDN_OK);
            assert_int_equal(mdn_denoise(mesh, p, nullptr, nullptr), MDN_OK);
            MeshData out = test::fetch(mesh, input);
            mdn_mesh_destroy(mesh);
            return out;
        };
        assert_true(test::bit_identical(weighted(std::vector<double>(n, 1.0)), free_result));
        std::vector<double> w(n, 1.0);
        for (std::size_t v = 0; v < n; v += 7)
            w[v] = 0.0; // markers
        for (std::size_t v = 3; v < n; v += 7)
            w[v] = 0.5;
        const MeshData out = weighted(w);
        for (std::size_t v = 0; v < n; ++v)
            for (int k = 0; k < 3; ++k) {
                const double x = out.xyz[3 * v + k], in = input.xyz[3 * v + k];
                if (w[v] == 0.0) assert_true(x == in);
            }
        // A half-weight vertex moves half as far as it does in the same weighted run's method
        // output, which is free there: compare against a run where only the zeros are set.
        std::vector<double> zeros_only = w;
        for (double &x : zeros_only)
            if (x == 0.5) x = 1.0;
        const MeshData full = weighted(zeros_only);
        for (std::size_t v = 3; v < n; v += 7)
            for (int k = 0; k < 3; ++k) {
                const double expected =
                    input.xyz[3 * v + k] + 0.5 * (full.xyz[3 * v + k] - input.xyz[3 * v + k]);
                assert_true(std::abs(out.xyz[3 * v + k] - expected) < 1e-12);
            }
        mdn_params_destroy(p);
    }

    mdn_mesh *mesh = test::create(input);
    std::vector<double> w(n, 1.0);
    w[0] = 0.0;
    assert_int_equal(mdn_mesh_set_vertex_weights(mesh, w.data(), n), MDN_OK);
    std::vector<double> bad = w;
    bad[9] = 1.5;
    assert_int_equal(mdn_mesh_set_vertex_weights(mesh, bad.data(), n), MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "vertex 9"));
    bad[9] = std::nan("");
    assert_int_equal(mdn_mesh_set_vertex_weights(mesh, bad.data(), n), MDN_ERROR_INVALID_ARGUMENT);
    bad[9] = -0.1;
    assert_int_equal(mdn_mesh_set_vertex_weights(mesh, bad.data(), n), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_mesh_set_vertex_weights(mesh, w.data(), n - 1),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_mesh_set_vertex_weights(nullptr, w.data(), n), MDN_ERROR_INVALID_ARGUMENT);
    // The refused calls left w in place (vertex 0 fixed), and the weights survive
    // mdn_mesh_set_vertices.
    assert_int_equal(mdn_mesh_set_vertices(mesh, input.xyz.data(), n), MDN_OK);
    assert_int_equal(mdn_denoise(mesh, nullptr, nullptr, nullptr), MDN_OK);
    MeshData out = test::fetch(mesh, input);
    for (int k = 0; k < 3; ++k)
        assert_true(out.xyz[k] == input.xyz[k]);
    // NULL clears: the same as a fresh mesh.
    assert_int_equal(mdn_mesh_set_vertices(mesh, input.xyz.data(), n), MDN_OK);
    assert_int_equal(mdn_mesh_set_vertex_weights(mesh, nullptr, 0), MDN_OK);
    assert_int_equal(mdn_denoise(mesh, nullptr, nullptr, nullptr), MDN_OK);
    mdn_mesh *fresh = test::create(input);
    assert_int_equal(mdn_denoise(fresh, nullptr, nullptr, nullptr), MDN_OK);
    assert_true(test::bit_identical(test::fetch(mesh, input), test::fetch(fresh, input)));
    mdn_mesh_destroy(fresh);
    mdn_mesh_destroy(mesh);
}

} // namespace

int main() {
    const CMUnitTest tests[] = {
        cmocka_unit_test(test_versions),
        cmocka_unit_test(test_status_strings),
        cmocka_unit_test(test_last_error_is_thread_local),
        cmocka_unit_test(test_create_and_fetch_packed),
        cmocka_unit_test(test_create_strided_interleaved),
        cmocka_unit_test(test_invalid_meshes),
        cmocka_unit_test(test_invalid_arguments),
        cmocka_unit_test(test_fetch_errors_leave_buffer),
        cmocka_unit_test(test_methods_by_name),
        cmocka_unit_test(test_params_introspection),
        cmocka_unit_test(test_params_set_get),
        cmocka_unit_test(test_every_method_denoises),
        cmocka_unit_test(test_progress_and_cancellation),
        cmocka_unit_test(test_progress_callback_is_never_reentered),
        cmocka_unit_test(test_callback_cannot_change_the_mesh_it_denoises),
        cmocka_unit_test(test_progress_is_gradual_and_names_its_stages),
        cmocka_unit_test(test_unused_vertices_change_nothing),
        cmocka_unit_test(test_max_deviation_holds_exactly),
        cmocka_unit_test(test_noise_estimate),
        cmocka_unit_test(test_set_vertices),
        cmocka_unit_test(test_vertex_weights),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
