// The kernels' instruction-set variants (src/kernels/kernels.hpp): the choice at start (the
// environment variable MDN_ISA; CTest runs this suite once per variant), each variant's
// kernels against plain reference loops (the filter's window, the solver's passes, the
// umbrella step, the fusion model's layer), every method's results per variant bit-identical
// across thread counts, and the variants' results equal to the baseline's to 3 significant
// digits (normal error, distance to the clean shape, volume) on generated shapes.
#include "support.hpp"

#include "geometry/face_gradients.hpp"
#include "geometry/laplacian.hpp"
#include "geometry/neighbourhood.hpp"
#include "kernels/kernels.hpp"

namespace {

using mdn::kernels::Isa;
using test::MeshData;

std::vector<Isa> available_variants() {
    std::vector<Isa> out;
    for (int i = 0; i < mdn::kernels::kIsaCount; ++i)
        if (mdn::kernels::isa_available(static_cast<Isa>(i))) out.push_back(static_cast<Isa>(i));
    return out;
}

// Restores the variant chosen at start when a test ends.
struct VariantScope {
    Isa chosen = mdn::kernels::active_isa();
    ~VariantScope() { mdn::kernels::use_isa(chosen); }
};

void test_choice_at_start(void **) {
    const std::vector<Isa> variants = available_variants();
    assert_true(!variants.empty() && variants.front() == Isa::Baseline);
    Isa expected = variants.back(); // the best the CPU runs
    if (const char *requested = std::getenv("MDN_ISA")) {
        Isa most = Isa::Avx512;
        for (int i = 0; i < mdn::kernels::kIsaCount; ++i)
            if (std::strcmp(requested, mdn::kernels::isa_name(static_cast<Isa>(i))) == 0)
                most = static_cast<Isa>(i);
        // A variant the CPU lacks falls back to the best it has.
        while (!mdn::kernels::isa_available(most))
            most = static_cast<Isa>(static_cast<int>(most) - 1);
        expected = most;
        if (std::strcmp(requested, mdn::kernels::isa_name(expected)) != 0) {
            print_message("MDN_ISA=%s: not on this CPU (falls back to %s)\n", requested,
                          mdn::kernels::isa_name(expected));
            skip();
        }
    }
    assert_int_equal(static_cast<int>(mdn::kernels::active_isa()), static_cast<int>(expected));
    assert_string_equal(mdn_isa(), mdn::kernels::isa_name(expected));
    print_message("kernels: %s (of %zu on this CPU)\n", mdn_isa(), variants.size());
}

void test_use_isa_refuses_unavailable(void **) {
    VariantScope scope;
    for (int i = 0; i < mdn::kernels::kIsaCount; ++i) {
        const Isa isa = static_cast<Isa>(i);
        assert_int_equal(mdn::kernels::use_isa(isa), mdn::kernels::isa_available(isa));
        if (mdn::kernels::isa_available(isa))
            assert_string_equal(mdn_isa(), mdn::kernels::isa_name(isa));
    }
}

double relative(double a, double b) { return std::abs(a - b) / std::max(1e-300, std::abs(b)); }

// The window passes against the plain formulas, for every variant, on every face's window of a
// noisy torus (centre first, as the filter's walk gives it).
void test_window_kernels_match_reference(void **) {
    VariantScope scope;
    const MeshData data = test::noisy(mdn::tools::torus(1.0, 0.35, 48, 18), 0.2, 3);
    const mdn::Mesh mesh = test::to_mesh(data);
    mdn::FaceGradients g;
    mdn::compute_face_gradients(mesh, mesh.positions, 1, g);
    const int m = mesh.triangle_count();
    mdn::Vec3Array r(m);
    for (int t = 0; t < m; ++t)
        r[t] = mdn::position_gradient_vector(mesh, g, mesh.positions, t);
    const double edge = mdn::tools::mean_edge_length(data);
    mdn::NeighbourhoodWalker walker(mesh);
    mdn::FillVector<int> window;
    const double inverse_range2 = 1.0 / (0.4 * 0.4), negligible = 36.0;
    double worst = 0.0;
    for (Isa isa : available_variants()) {
        assert_true(mdn::kernels::use_isa(isa));
        const mdn::kernels::Kernels &k = mdn::kernels::kernels();
        for (int t = 0; t < m; t += 7) {
            walker.faces_within(t, g.barycenters, 3.0 * edge, mdn::most_faces_within(3.0), window);
            const int count = static_cast<int>(window.size());
            const mdn::kernels::Window w{window.data(), count, g.normals[0].data(), r[0].data(),
                                         g.barycenters[0].data()};
            std::vector<double> exponents(count), weights(count);
            k.window_exponents(w, inverse_range2, exponents.data());
            const mdn::Vec3 u = g.normals[t].unitOrthogonal(), v = g.normals[t].cross(u);
            mdn::kernels::WindowMoments got;
            k.window_moments(w, exponents.data(), negligible, true, u.data(), v.data(), 1.0 / edge,
                             weights.data(), got);
            // The reference: one face at a time, std::exp.
            double total = 0, scale = 0, xx = 0, su = 0, suv = 0, au = 0, ayzv = 0;
            for (int i = 0; i < count; ++i) {
                const int f = window[i];
                const double x = (g.normals[t] - g.normals[f]).squaredNorm() * inverse_range2;
                assert_true(std::abs(exponents[i] - x) <= 1e-14 * std::max(x, 1.0));
                // The weight of the kernel's own exponent (exp is within 2 ulp of std::exp).
                const double c = exponents[i] > negligible ? 0.0 : std::exp(-exponents[i]);
                assert_true(std::abs(weights[i] - c) <= 5e-16 * c);
                const mdn::Vec3 q3 = (g.barycenters[f] - g.barycenters[t]) / edge;
                const double qu = q3.dot(u), qv = q3.dot(v);
                total += c, scale += c * r[f].squaredNorm(), xx += c * r[f].x() * r[f].x();
                su += c * qu, suv += c * qu * qv, au += c * qu * r[f].squaredNorm();
                ayzv += c * qv * r[f].y() * r[f].z();
            }
            const double pairs[][2] = {{got.total, total},       {got.gradient[0], scale},
                                       {got.gradient[1], xx},    {got.first[0], su},
                                       {got.second[1], suv},     {got.gradient_u[0], au},
                                       {got.gradient_v[5], ayzv}};
            for (const auto &pair : pairs) {
                // Sums of terms of either sign: relative to the window's total weight.
                const double error = std::abs(pair[0] - pair[1]) / total;
                worst = std::max(worst, error);
                assert_true(error < 1e-12);
            }
            assert_true(got.total >= 1.0); // the centre's own weight
        }
    }
    print_message("window kernels: largest error %.2g of the total weight\n", worst);
}

// The conjugate gradients' passes and the umbrella step against Eigen / plain loops.
void test_solver_and_smoothing_kernels_match_reference(void **) {
    VariantScope scope;
    const MeshData data = test::noisy(mdn::tools::icosphere(3, 1.0), 0.2, 5);
    const mdn::Mesh mesh = test::to_mesh(data);
    const mdn::Adjacency &nb = mesh.topology.vertex_neighbours;
    const int n = mesh.vertex_count();
    std::vector<Eigen::Triplet<double>> entries;
    for (int v = 0; v < n; ++v) {
        entries.emplace_back(v, v, 1.5 + nb.size(v));
        for (int s = nb.begin(v); s < nb.end(v); ++s)
            entries.emplace_back(v, nb.items[s], -1.0);
    }
    mdn::SparseMatrix M(n, n);
    M.setFromTriplets(entries.begin(), entries.end());
    M.makeCompressed();
    const Eigen::VectorXd inverse_diagonal = M.diagonal().cwiseInverse();
    const int k = 4; // one full pass of three columns and one of one
    const Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, k), x0 = Eigen::MatrixXd::Random(n, k);
    const Eigen::MatrixXd q_expected = M * x0, r_expected = B - q_expected;
    const Eigen::VectorXd alpha = Eigen::VectorXd::Random(k), beta = Eigen::VectorXd::Random(k);
    const mdn::kernels::CsrMatrix csr{M.outerIndexPtr(), M.innerIndexPtr(), M.valuePtr()};
    const mdn::VertexMask fixed = [&] {
        mdn::VertexMask mask(n, 0);
        for (int v = 0; v < n; v += 11)
            mask[v] = 1;
        return mask;
    }();
    Eigen::VectorXd weights(static_cast<Eigen::Index>(nb.items.size()));
    for (Eigen::Index s = 0; s < weights.size(); ++s)
        weights[s] = s % 5 == 0 ? -0.5 : 1.0 + 0.1 * (s % 3); // some negative: clamped to 0
    for (Isa isa : available_variants()) {
        assert_true(mdn::kernels::use_isa(isa));
        const mdn::kernels::Kernels &kern = mdn::kernels::kernels();
        Eigen::MatrixXd r(n, k), p(n, k), q(n, k), x = x0;
        std::vector<double> sums(3 * k, 0.0);
        // Two blocks, as the solver's fixed blocks add their partial sums.
        kern.cg_start(csr, n, k, 0, n / 2, B.data(), x.data(), inverse_diagonal.data(), r.data(),
                      p.data(), q.data(), sums.data());
        kern.cg_start(csr, n, k, n / 2, n, B.data(), x.data(), inverse_diagonal.data(), r.data(),
                      p.data(), q.data(), sums.data());
        assert_true((q - q_expected).cwiseAbs().maxCoeff() < 1e-12);
        assert_true((r - r_expected).cwiseAbs().maxCoeff() < 1e-12);
        const Eigen::MatrixXd z = inverse_diagonal.asDiagonal() * r_expected;
        assert_true((p - z).cwiseAbs().maxCoeff() < 1e-12);
        for (int c = 0; c < k; ++c) {
            assert_true(relative(sums[c], r_expected.col(c).dot(z.col(c))) < 1e-12);
            assert_true(relative(sums[k + c], r_expected.col(c).squaredNorm()) < 1e-12);
            assert_true(relative(sums[2 * k + c], B.col(c).squaredNorm()) < 1e-12);
        }
        std::fill(sums.begin(), sums.end(), 0.0);
        kern.cg_product(csr, n, k, 0, n, p.data(), q.data(), sums.data());
        const Eigen::MatrixXd mp = M * p;
        assert_true((q - mp).cwiseAbs().maxCoeff() < 1e-12);
        for (int c = 0; c < k; ++c)
            assert_true(relative(sums[c], p.col(c).dot(mp.col(c))) < 1e-12);
        const Eigen::MatrixXd x_before = x, r_before = r;
        std::fill(sums.begin(), sums.end(), 0.0);
        kern.cg_update(n, k, 0, n, alpha.data(), p.data(), q.data(), inverse_diagonal.data(),
                       x.data(), r.data(), sums.data());
        for (int c = 0; c < k; ++c) {
            const Eigen::VectorXd xc = x_before.col(c) + alpha[c] * p.col(c);
            const Eigen::VectorXd rc = r_before.col(c) - alpha[c] * q.col(c);
            assert_true((x.col(c) - xc).cwiseAbs().maxCoeff() < 1e-12);
            assert_true((r.col(c) - rc).cwiseAbs().maxCoeff() < 1e-12);
            assert_true(relative(sums[c], rc.dot(inverse_diagonal.cwiseProduct(rc))) < 1e-12);
            assert_true(relative(sums[k + c], rc.squaredNorm()) < 1e-12);
        }
        const Eigen::MatrixXd p_before = p;
        kern.cg_direction(n, k, 0, n, beta.data(), r.data(), inverse_diagonal.data(), p.data());
        for (int c = 0; c < k; ++c) {
            const Eigen::VectorXd pc =
                inverse_diagonal.cwiseProduct(r.col(c)) + beta[c] * p_before.col(c);
            assert_true((p.col(c) - pc).cwiseAbs().maxCoeff() < 1e-12);
        }
        for (const Eigen::VectorXd *w : {static_cast<const Eigen::VectorXd *>(nullptr),
                                         static_cast<const Eigen::VectorXd *>(&weights)}) {
            mdn::Points out;
            mdn::umbrella_step(mesh, mesh.positions, w, 0.6, fixed, 2, out);
            for (int v = 0; v < n; ++v) {
                mdn::Vec3 sum = mdn::Vec3::Zero();
                double total = 0.0;
                for (int s = nb.begin(v); s < nb.end(v); ++s) {
                    const double ws = w ? std::max((*w)[s], 0.0) : 1.0;
                    sum += ws * mesh.positions.row(nb.items[s]).transpose();
                    total += ws;
                }
                const mdn::Vec3 p0 = mesh.positions.row(v).transpose();
                const mdn::Vec3 expected = fixed[v] ? p0 : mdn::Vec3(p0 + 0.6 * (sum / total - p0));
                assert_true((out.row(v).transpose() - expected).cwiseAbs().maxCoeff() < 1e-13);
            }
        }
    }
}

// The fusion model's layer against plain loops: output counts that fill the kernel's groups of
// four and leave one, two and three over, with and without the ReLU.
void test_dense_layer_matches_reference(void **) {
    VariantScope scope;
    const int inputs = 7, count = 2 * mdn::kernels::kDenseLanes;
    std::vector<double> in(static_cast<std::size_t>(inputs) * count);
    for (std::size_t i = 0; i < in.size(); ++i)
        in[i] = std::sin(0.7 * static_cast<double>(i)) * 2.0;
    for (Isa isa : available_variants()) {
        assert_true(mdn::kernels::use_isa(isa));
        for (int outputs : {1, 2, 3, 4, 5, 6, 7, 8}) {
            std::vector<double> weights(static_cast<std::size_t>(outputs) * inputs), bias(outputs);
            for (std::size_t i = 0; i < weights.size(); ++i)
                weights[i] = std::cos(1.3 * static_cast<double>(i)) - 0.2;
            for (int o = 0; o < outputs; ++o)
                bias[o] = 0.1 * o - 0.3;
            for (bool relu : {false, true}) {
                std::vector<double> out(static_cast<std::size_t>(outputs) * count, -99.0);
                mdn::kernels::kernels().dense_layer(weights.data(), bias.data(), inputs, outputs,
                                                    count, in.data(), relu, out.data());
                for (int o = 0; o < outputs; ++o)
                    for (int f = 0; f < count; ++f) {
                        double expected = bias[o];
                        for (int i = 0; i < inputs; ++i)
                            expected += weights[o * inputs + i] * in[i * count + f];
                        if (relu) expected = std::max(expected, 0.0);
                        assert_true(std::abs(out[o * count + f] - expected) < 1e-12);
                    }
            }
        }
    }
}

MeshData run(const MeshData &data, mdn_method method, int threads) {
    mdn_params *p = test::params(method);
    assert_int_equal(mdn_params_set_int(p, "threads", threads), MDN_OK);
    MeshData out = test::denoise(data, p);
    mdn_params_destroy(p);
    return out;
}

bool bit_identical(const MeshData &a, const MeshData &b) {
    return std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * sizeof(double)) == 0;
}

struct Figures {
    double normal_error, distance, volume;
};

Figures figures(const MeshData &clean, const MeshData &result) {
    const mdn::tools::Comparison c = mdn::tools::compare(clean, result);
    return {c.mean_normal_error_deg, c.mean_vertex_distance / c.bbox_diagonal,
            mdn::tools::signed_volume(result)};
}

// Equal to 3 significant digits: within half a unit of the third digit of the larger.
bool same_to_3_digits(double a, double b) {
    const double scale = std::max(std::abs(a), std::abs(b));
    if (scale == 0.0) return true;
    const double unit = std::pow(10.0, std::floor(std::log10(scale)) - 2);
    return std::abs(a - b) <= 0.5 * unit;
}

// Every method per variant: bit-identical for 1, 2 and 3 threads; the figures equal to the
// baseline's to 3 significant digits. Shapes: a noisy box (CAD), torus and sphere (smooth).
void test_variants_agree(void **) {
    MDN_REQUIRE_THREADS();
    VariantScope scope;
    const std::vector<Isa> variants = available_variants();
    const char *shapes[] = {"box", "torus", "sphere"};
    const mdn_method methods[] = {MDN_METHOD_GRADIENT_NLM, MDN_METHOD_BILATERAL,
                                  MDN_METHOD_VERTEX_NLM, MDN_METHOD_TAUBIN, MDN_METHOD_LAPLACIAN};
    for (const char *shape : shapes) {
        const MeshData clean = *mdn::tools::generated_shape(shape);
        const MeshData input = test::noisy(clean, 0.3, 7);
        for (mdn_method method : methods) {
            Figures baseline{};
            for (Isa isa : variants) {
                assert_true(mdn::kernels::use_isa(isa));
                const MeshData one = run(input, method, 1);
                for (int threads : {2, 3})
                    if (!bit_identical(one, run(input, method, threads)))
                        fail_msg("%s, method %d, %s: %d threads differ from 1", shape, method,
                                 mdn::kernels::isa_name(isa), threads);
                const Figures f = figures(clean, one);
                if (isa == Isa::Baseline) {
                    baseline = f;
                    continue;
                }
                print_message("%-6s method %d %-8s normal error %.5g (baseline %.5g), distance "
                              "%.5g (%.5g), volume %.6g (%.6g)\n",
                              shape, method, mdn::kernels::isa_name(isa), f.normal_error,
                              baseline.normal_error, f.distance, baseline.distance, f.volume,
                              baseline.volume);
                assert_true(same_to_3_digits(f.normal_error, baseline.normal_error));
                assert_true(same_to_3_digits(f.distance, baseline.distance));
                assert_true(same_to_3_digits(f.volume, baseline.volume));
            }
        }
    }
}

} // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_choice_at_start),
        cmocka_unit_test(test_use_isa_refuses_unavailable),
        cmocka_unit_test(test_window_kernels_match_reference),
        cmocka_unit_test(test_solver_and_smoothing_kernels_match_reference),
        cmocka_unit_test(test_dense_layer_matches_reference),
        cmocka_unit_test(test_variants_agree),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
