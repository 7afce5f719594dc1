// The paper's method: the reconstruction identity, fixed points, feature preservation,
// boundaries, components, cancellation at every stage, volume, determinism, the paper preset,
// and (when CGAL's data package has been fetched) Fandisk quality at the defaults.
#include "support.hpp"

#include "geometry/measures.hpp"

#include <cmath>
#include <fstream>
#include <tuple>

using test::box_quality;
using test::BoxQuality;
using test::MeshData;

namespace {

double bbox_diagonal(const MeshData &m) { return mdn::tools::bounding_box_diagonal(m); }

double max_deviation(const MeshData &a, const MeshData &b) {
    double worst = 0;
    for (std::size_t i = 0; i < a.xyz.size(); ++i)
        worst = std::max(worst, std::abs(a.xyz[i] - b.xyz[i]));
    return worst;
}

mdn_params *unfiltered() {
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_choice(p, "shape", "prismatic"), MDN_OK);
    assert_int_equal(mdn_params_set_double(p, "search_radius", 0.0), MDN_OK);
    assert_int_equal(mdn_params_set_int(p, "domain_smoothing", 0), MDN_OK);
    assert_int_equal(mdn_params_set_int(p, "reproject", 0), MDN_OK);
    return p;
}

// (a) With the field unfiltered (w = G) the least-squares solve reproduces its input.
void test_identity_without_filtering(void **) {
    mdn_params *p = unfiltered();
    for (const MeshData &m : {test::noisy(mdn::tools::icosphere(3, 1.0), 0.3, 1),
                              test::noisy(mdn::tools::grid_patch(20, 2.0), 0.3, 2),
                              test::noisy(mdn::tools::box(10, 3.0), 0.2, 3)}) {
        const MeshData out = test::denoise(m, p);
        const double deviation = max_deviation(out, m) / bbox_diagonal(m);
        print_message("identity: max deviation / diagonal %.3g\n", deviation);
        assert_true(deviation < 1e-9);
    }
    mdn_params_destroy(p);
}

// (b) A plane and a sphere are (near) fixed points of the defaults.
void test_plane_and_sphere_are_fixed_points(void **) {
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    const MeshData plane = mdn::tools::grid_patch(16, 1.0);
    const MeshData flat = test::denoise(plane, p);
    assert_true(max_deviation(flat, plane) < 1e-9 * bbox_diagonal(plane));

    // On the sphere vertices may slide tangentially (the uneven icosphere's domain smoothing);
    // the surface itself must stay put, within a few percent of an edge (0.077): the barycenter
    // targets lie inside the sphere, which the Galerkin form weighs a little more.
    const MeshData sphere = mdn::tools::icosphere(4, 1.0);
    for (const auto &[formulation, mean_bound, max_bound] :
         {std::tuple{"least-squares", 2e-4, 1.2e-3}, std::tuple{"galerkin", 4e-4, 2e-3}}) {
        assert_int_equal(mdn_params_set_choice(p, "formulation", formulation), MDN_OK);
        const MeshData round = test::denoise(sphere, p);
        double worst_radial = 0;
        for (std::size_t v = 0; v < round.vertex_count(); ++v)
            worst_radial = std::max(
                worst_radial,
                std::abs(Eigen::Map<const Eigen::Vector3d>(&round.xyz[3 * v]).norm() - 1.0));
        print_message("sphere, %s: mean |r - 1| %.3g, max %.3g\n", formulation,
                      test::sphere_error(round, 1.0), worst_radial);
        assert_true(test::sphere_error(round, 1.0) < mean_bound);
        assert_true(worst_radial < max_bound);
    }
    mdn_params_destroy(p);
}

// (c) On a noisy box the edges stay sharp while the faces get flat, better than Taubin.
void test_box_keeps_sharp_edges(void **) {
    const MeshData clean = mdn::tools::box(16, 2.0);
    const MeshData noisy = test::noisy(clean, 0.2, 4);
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    mdn_params *taubin = test::params(MDN_METHOD_TAUBIN);
    const BoxQuality before = box_quality(clean, noisy, 2.0),
                     ours = box_quality(clean, test::denoise(noisy, p), 2.0),
                     smooth = box_quality(clean, test::denoise(noisy, taubin), 2.0);
    print_message("box flat-face error: noisy %.2f, gradient-nlm %.2f, taubin %.2f deg\n",
                  before.flat_error_deg, ours.flat_error_deg, smooth.flat_error_deg);
    print_message(
        "box edge dihedral:   noisy %.1f, gradient-nlm %.1f, taubin %.1f deg (clean 90)\n",
        before.edge_dihedral_deg, ours.edge_dihedral_deg, smooth.edge_dihedral_deg);
    assert_true(ours.flat_error_deg < 2.0);
    assert_true(ours.flat_error_deg < 0.25 * before.flat_error_deg);
    assert_true(ours.edge_dihedral_deg > 80.0);
    assert_true(ours.edge_dihedral_deg > smooth.edge_dihedral_deg + 10.0);
    mdn_params_destroy(p);
    mdn_params_destroy(taubin);
}

// (d) Open boundaries: by default boundary vertices are denoised too, sliding along the normal
// and the boundary but not across it; with fix_boundary 1 they keep their positions.
void test_boundary_vertices_fixed(void **) {
    const MeshData clean = mdn::tools::grid_patch(24, 1.0);
    const MeshData noisy = test::noisy(clean, 0.25, 5);
    const mdn::Mesh mesh = test::to_mesh(clean);
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    const MeshData free_rim = test::denoise(noisy, p);
    double rim_before = 0, rim_after = 0, across = 0, cell = 1.0 / 24;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
        if (!mesh.topology.is(v, mdn::kVertexBoundary)) continue;
        rim_before += std::abs(noisy.xyz[3 * v + 2]);
        rim_after += std::abs(free_rim.xyz[3 * v + 2]);
        // On the sides x = 0 and x = 1 (corners aside), across the boundary is along x.
        const double x = clean.xyz[3 * v], y = clean.xyz[3 * v + 1];
        if ((x == 0.0 || x == 1.0) && y > 0.0 && y < 1.0)
            across = std::max(across, std::abs(free_rim.xyz[3 * v] - noisy.xyz[3 * v]));
    }
    print_message("rim |z|: noisy %.4f, denoised %.4f; largest move across %.2g cells\n",
                  rim_before, rim_after, across / cell);
    assert_true(rim_after < 0.5 * rim_before);
    assert_true(across < 0.05 * cell);

    assert_int_equal(mdn_params_set_int(p, "fix_boundary", 1), MDN_OK);
    const MeshData out = test::denoise(noisy, p);
    double interior_before = 0, interior_after = 0;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
        if (mesh.topology.is(v, mdn::kVertexBoundary)) {
            for (int k = 0; k < 3; ++k)
                assert_true(out.xyz[3 * v + k] == noisy.xyz[3 * v + k]);
        } else {
            interior_before += std::abs(noisy.xyz[3 * v + 2]);
            interior_after += std::abs(out.xyz[3 * v + 2]);
        }
    }
    print_message("patch |z|: noisy %.4f, denoised %.4f\n", interior_before, interior_after);
    assert_true(interior_after < 0.3 * interior_before);
    mdn_params_destroy(p);
}

// (e) Components are independent: two far-apart copies of a noisy sphere give the result of
// one sphere alone (translated), and a torus beside them is denoised too.
void test_components_independent(void **) {
    const MeshData sphere = test::noisy(mdn::tools::icosphere(3, 1.0), 0.2, 6);
    MeshData pair = sphere;
    const std::uint32_t offset = static_cast<std::uint32_t>(sphere.vertex_count());
    for (std::size_t v = 0; v < sphere.vertex_count(); ++v)
        pair.xyz.insert(pair.xyz.end(),
                        {sphere.xyz[3 * v] + 10.0, sphere.xyz[3 * v + 1], sphere.xyz[3 * v + 2]});
    for (std::uint32_t i : sphere.triangles)
        pair.triangles.push_back(i + offset);
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    const MeshData alone = test::denoise(sphere, p), both = test::denoise(pair, p);
    double worst = 0;
    for (std::size_t v = 0; v < sphere.vertex_count(); ++v)
        for (int k = 0; k < 3; ++k) {
            worst = std::max(worst, std::abs(both.xyz[3 * v + k] - alone.xyz[3 * v + k]));
            worst = std::max(worst, std::abs(both.xyz[3 * (v + offset) + k] -
                                             (k == 0 ? 10.0 : 0.0) - alone.xyz[3 * v + k]));
        }
    print_message("components: max difference to the single-sphere result %.3g\n", worst);
    assert_true(worst < 1e-8);
    assert_true(test::sphere_error(alone, 1.0) < 0.5 * test::sphere_error(sphere, 1.0));
    mdn_params_destroy(p);
}

struct CancelAt {
    int call = 0, cancel_on = -1;
    std::vector<std::string> stages;
};

int cancel_at(void *user, double, const char *stage) {
    auto *c = static_cast<CancelAt *>(user);
    if (c->stages.empty() || c->stages.back() != stage) c->stages.emplace_back(stage);
    return c->call++ == c->cancel_on;
}

// The conjugate-gradient solve reports while it iterates (issue #14: at scan size the solve was
// silent for tens of seconds), its fractions rise, and a cancel there leaves the mesh as it was.
struct SolveReports {
    std::vector<double> fractions; // overall fractions reported during "solve"
    int cancel_after = -1;
};

int record_solve(void *user, double fraction, const char *stage) {
    auto *r = static_cast<SolveReports *>(user);
    if (std::string(stage) != "solve") return 0;
    r->fractions.push_back(fraction);
    return static_cast<int>(r->fractions.size()) == r->cancel_after;
}

void test_conjugate_gradients_report_progress(void **) {
    const MeshData noisy = test::noisy(mdn::tools::torus(1.0, 0.4, 96, 48), 0.2, 7);
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_choice(p, "solver", "cg"), MDN_OK);
    assert_int_equal(mdn_params_set_double(p, "solver_tolerance", 1e-10), MDN_OK);
    assert_int_equal(mdn_params_set_int(p, "iterations", 1), MDN_OK);
    mdn_mesh *mesh = test::create(noisy);
    SolveReports all;
    assert_int_equal(mdn_denoise(mesh, p, record_solve, &all), MDN_OK);
    // 0 before, 1 after, and the iterations' reports between.
    assert_true(all.fractions.size() > 4);
    for (std::size_t i = 1; i < all.fractions.size(); ++i)
        assert_true(all.fractions[i] >= all.fractions[i - 1]);
    mdn_mesh_destroy(mesh);
    mesh = test::create(noisy);
    SolveReports cancel;
    cancel.cancel_after = 3; // inside the iterations
    assert_int_equal(mdn_denoise(mesh, p, record_solve, &cancel), MDN_ERROR_CANCELLED);
    assert_true(test::contains(mdn_last_error(), "solve"));
    assert_true(test::bit_identical(test::fetch(mesh, noisy), noisy));
    mdn_mesh_destroy(mesh);
    mdn_params_destroy(p);
}

// (f) Cancelling at any report, in any stage, leaves the mesh bit-identical.
void test_cancellation_at_every_stage(void **) {
    const MeshData noisy = test::noisy(mdn::tools::torus(1.0, 0.4, 48, 24), 0.2, 7);
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_int(p, "patch_similarity", 1), MDN_OK); // every stage
    mdn_mesh *mesh = test::create(noisy);
    CancelAt count;
    assert_int_equal(mdn_denoise(mesh, p, cancel_at, &count), MDN_OK);
    const int calls = count.call;
    bool seen[3] = {false, false, false};
    for (const std::string &stage : count.stages) {
        seen[0] = seen[0] || stage == "descriptors";
        seen[1] = seen[1] || stage == "filter";
        seen[2] = seen[2] || stage == "solve";
    }
    assert_true(seen[0] && seen[1] && seen[2]);
    // Heartbeats are timed, so another run may make a few calls fewer: a run that ends before
    // call k is fine (it had nothing to cancel there), and most must be cancelled.
    int cancelled = 0;
    for (int k = 0; k < calls; ++k) {
        mdn_mesh_destroy(mesh);
        mesh = test::create(noisy);
        CancelAt c;
        c.cancel_on = k;
        const mdn_status status = mdn_denoise(mesh, p, cancel_at, &c);
        if (status == MDN_OK) {
            assert_true(c.call <= k);
            continue;
        }
        assert_int_equal(status, MDN_ERROR_CANCELLED);
        assert_true(test::bit_identical(test::fetch(mesh, noisy), noisy));
        ++cancelled;
    }
    print_message("cancelled at %d of %d calls\n", cancelled, calls);
    assert_true(cancelled >= calls * 3 / 4);
    mdn_mesh_destroy(mesh);
    mdn_params_destroy(p);
}

double volume(const MeshData &m) {
    const mdn::Mesh mesh = test::to_mesh(m);
    return mdn::signed_volume(mesh, mesh.positions);
}

// (g) The volume of a noisy closed mesh stays within 0.5% of the clean one's.
void test_volume_preserved(void **) {
    const MeshData clean = mdn::tools::torus(1.0, 0.45, 96, 40);
    const MeshData noisy = test::noisy(clean, 0.2, 8);
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    const double ratio = volume(test::denoise(noisy, p)) / volume(clean);
    print_message("torus volume ratio %.5f\n", ratio);
    assert_true(std::abs(ratio - 1.0) < 0.005);
    mdn_params_destroy(p);
}

// Sharp edges: the reconstruction alone rounds them and loses volume there; the default's
// volume correction keeps a box's volume within 0.3%, without it the box shrinks more.
void test_box_volume_kept(void **) {
    const MeshData clean = mdn::tools::box(16, 1.0);
    const MeshData noisy = test::noisy(clean, 0.2, 15);
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    const double kept = volume(test::denoise(noisy, p)) / volume(clean);
    assert_int_equal(mdn_params_set_int(p, "preserve_volume", 0), MDN_OK);
    const double uncorrected = volume(test::denoise(noisy, p)) / volume(clean);
    print_message("box volume ratio %.5f (uncorrected %.5f)\n", kept, uncorrected);
    assert_true(std::abs(kept - 1.0) < 0.003);
    assert_true(std::abs(uncorrected - 1.0) > std::abs(kept - 1.0));
    mdn_params_destroy(p);
}

// Rounds counted as entries into the "solve" stage: the reports within a stage, heartbeats
// included (repeated whenever 0.1 s passes, so their number depends on the machine), do not count.
struct RoundCount {
    int solves = 0;
    std::string stage;
};

int count_rounds(void *user, double fraction, const char *stage) {
    (void)fraction;
    auto *count = static_cast<RoundCount *>(user);
    if (std::string(stage) == "solve" && count->stage != "solve") ++count->solves;
    count->stage = stage;
    return 0;
}

int rounds_of(const MeshData &m, const mdn_params *p) {
    mdn_mesh *mesh = test::create(m);
    RoundCount count;
    assert_int_equal(mdn_denoise(mesh, p, count_rounds, &count), MDN_OK);
    mdn_mesh_destroy(mesh);
    return count.solves;
}

// Adaptive rounds go on while they remove noise: one for a clean sphere, more for a noisy one,
// and on a box under heavy noise they beat three fixed rounds.
void test_rounds_adapt_to_the_noise(void **) {
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_choice(p, "shape", "prismatic"), MDN_OK);
    const MeshData sphere = mdn::tools::icosphere(4, 1.0);
    const int clean_rounds = rounds_of(sphere, p),
              noisy_rounds = rounds_of(test::noisy(sphere, 0.3, 16), p);
    const MeshData box = mdn::tools::box(16, 1.0), heavy = test::noisy(box, 0.5, 16);
    const double adaptive = mdn::tools::compare(box, test::denoise(heavy, p)).mean_normal_error_deg;
    assert_int_equal(mdn_params_set_int(p, "iterations", 3), MDN_OK);
    const double fixed = mdn::tools::compare(box, test::denoise(heavy, p)).mean_normal_error_deg;
    print_message("sphere: %d round(s) clean, %d noisy; box at 0.5: %.2f deg (3 rounds %.2f)\n",
                  clean_rounds, noisy_rounds, adaptive, fixed);
    assert_int_equal(clean_rounds, 1);
    assert_true(noisy_rounds >= 3 && noisy_rounds <= 10);
    assert_true(adaptive < 0.9 * fixed);
    mdn_params_destroy(p);
}

// field_fit linear fits the window's gradients by a linear function of the position from the
// second round on: one round equals the mean bit for bit, and on a noisy torus (curvature
// varying across every window, no sharp edge) the adaptive rounds end closer to the clean one.
void test_linear_field_fit_keeps_curvature(void **) {
    const MeshData torus = mdn::tools::torus(1.0, 0.4, 96, 48), noisy = test::noisy(torus, 0.3, 21);
    mdn_params *mean = test::params(MDN_METHOD_GRADIENT_NLM),
               *linear = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_choice(linear, "field_fit", "linear"), MDN_OK);
    for (mdn_params *p : {mean, linear})
        assert_int_equal(mdn_params_set_int(p, "iterations", 1), MDN_OK);
    assert_true(test::denoise(noisy, mean).xyz == test::denoise(noisy, linear).xyz);
    for (mdn_params *p : {mean, linear})
        assert_int_equal(mdn_params_set_int(p, "iterations", 0), MDN_OK);
    const double mean_error =
                     mdn::tools::compare(torus, test::denoise(noisy, mean)).mean_normal_error_deg,
                 linear_error =
                     mdn::tools::compare(torus, test::denoise(noisy, linear)).mean_normal_error_deg;
    print_message("torus at 0.3: mean fit %.3f deg, linear fit %.3f deg\n", mean_error,
                  linear_error);
    assert_true(linear_error < 0.95 * mean_error);
    mdn_params_destroy(mean);
    mdn_params_destroy(linear);
}

// Later rounds smooth their domains too when more than domain_fold_fraction of the faces are
// folded: under light noise no round leaves a fold on a box (the default is domain_fold_fraction
// 1's result, bit for bit); under heavy isotropic noise rounds do, and the default, like 0
// (smooth while any face is folded), ends closer to the clean box than 1 (the first round only).
void test_later_domains_smoothed_when_many_faces_fold(void **) {
    const MeshData box = mdn::tools::box(16, 1.0);
    mdn_params *automatic = test::params(MDN_METHOD_GRADIENT_NLM),
               *never = test::params(MDN_METHOD_GRADIENT_NLM),
               *always = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_double(never, "domain_fold_fraction", 1.0), MDN_OK);
    assert_int_equal(mdn_params_set_double(always, "domain_fold_fraction", 0.0), MDN_OK);
    const MeshData light = test::noisy(box, 0.2, 31), heavy = test::noisy(box, 0.7, 16);
    assert_true(test::bit_identical(test::denoise(light, automatic), test::denoise(light, never)));
    auto error = [&](const mdn_params *p) {
        return mdn::tools::compare(box, test::denoise(heavy, p)).mean_normal_error_deg;
    };
    const double automatic_error = error(automatic), never_error = error(never),
                 always_error = error(always);
    print_message("box at 0.7: default %.3f deg, first round's domain only %.3f, every round's "
                  "while folded %.3f\n",
                  automatic_error, never_error, always_error);
    assert_true(automatic_error < never_error && always_error < never_error);
    mdn_params_destroy(automatic);
    mdn_params_destroy(never);
    mdn_params_destroy(always);
}

// The domain smoothing stops once no face is folded: noise along the normals of a plane folds
// nothing, so the default equals domain_smoothing 0 bit for bit; isotropic heavy noise folds
// faces, and the default then smooths the domain.
void test_domain_smoothing_only_unfolds(void **) {
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM),
               *none = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_int(none, "domain_smoothing", 0), MDN_OK);
    MeshData along = mdn::tools::grid_patch(20, 1.0);
    mdn::tools::add_gaussian_noise(along, 0.1, 17, mdn::tools::NoiseDirection::Normal);
    assert_true(test::bit_identical(test::denoise(along, p), test::denoise(along, none)));
    const MeshData folded = test::noisy(mdn::tools::grid_patch(20, 1.0), 0.5, 17);
    assert_false(test::bit_identical(test::denoise(folded, p), test::denoise(folded, none)));
    mdn_params_destroy(none);
    mdn_params_destroy(p);
}

void test_threads_bit_identical(void **) {
    MDN_REQUIRE_THREADS();
    const MeshData noisy = test::noisy(mdn::tools::box(12, 1.0), 0.2, 9);
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_int(p, "threads", 1), MDN_OK);
    const MeshData one = test::denoise(noisy, p);
    assert_int_equal(mdn_params_set_int(p, "threads", 2), MDN_OK);
    const MeshData two = test::denoise(noisy, p);
    assert_true(test::bit_identical(one, two));
    assert_false(test::bit_identical(one, noisy));
    mdn_params_destroy(p);
}

// The direct and the iterative solver agree on a mid-size mesh: Galerkin with cg's default
// residual reduction (1e-4) within 5e-3 mean edge lengths, 40 times below the noise (0.2); the
// least squares of the paper preset (its squared operator converges slower, so the preset asks
// for 1e-6) within 5e-4.
void test_solvers_agree(void **) {
    const MeshData noisy = test::noisy(mdn::tools::torus(1.0, 0.4, 240, 100), 0.2, 12);
    const double edge = 2 * std::acos(-1.0) * 1.0 / 240; // about the mean edge length
    for (const auto &[formulation, tolerance, bound] :
         {std::tuple{"least-squares", 1e-6, 5e-4}, std::tuple{"galerkin", 1e-4, 5e-3}}) {
        mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
        assert_int_equal(mdn_params_set_choice(p, "formulation", formulation), MDN_OK);
        assert_int_equal(mdn_params_set_double(p, "solver_tolerance", tolerance), MDN_OK);
        assert_int_equal(mdn_params_set_choice(p, "solver", "direct"), MDN_OK);
        const MeshData direct = test::denoise(noisy, p);
        assert_int_equal(mdn_params_set_choice(p, "solver", "cg"), MDN_OK);
        const MeshData cg = test::denoise(noisy, p);
        const double deviation = max_deviation(direct, cg) / edge;
        print_message("%s: direct vs cg, max deviation %.3g mean edges\n", formulation, deviation);
        assert_true(deviation < bound);
        assert_false(test::bit_identical(direct, noisy));
        mdn_params_destroy(p);
    }
}

// Both formulations reconstruct the input from an unfiltered field (the identity).
void test_identity_both_formulations(void **) {
    const MeshData m = test::noisy(mdn::tools::box(10, 3.0), 0.2, 13);
    for (const char *formulation : {"least-squares", "galerkin"})
        for (const char *solver : {"direct", "cg"}) {
            mdn_params *p = unfiltered();
            assert_int_equal(mdn_params_set_choice(p, "formulation", formulation), MDN_OK);
            assert_int_equal(mdn_params_set_choice(p, "solver", solver), MDN_OK);
            const double deviation = max_deviation(test::denoise(m, p), m) / bbox_diagonal(m);
            print_message("identity, %s, %s: %.3g of the diagonal\n", formulation, solver,
                          deviation);
            assert_true(deviation < 1e-9);
            mdn_params_destroy(p);
        }
}

void test_paper_preset(void **) {
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_string_equal(mdn_params_preset_name(p, 0), "paper");
    assert_int_equal(mdn_params_set_int(p, "iterations", 9), MDN_OK);
    assert_int_equal(mdn_params_apply_preset(p, "paper"), MDN_OK);
    double value;
    const std::pair<const char *, double> expected[] = {
        {"iterations", 3},       {"patch_samples", 7}, {"search_radius", 6},
        {"h_scale", 10},         {"normal_sigma", 0},  {"reproject", 0},
        {"domain_smoothing", 0}, {"reuse_domain", 0},  {"barycenter_weight", 1},
        {"formulation", 0}};
    for (const auto &[name, v] : expected) {
        assert_int_equal(mdn_params_get_double(p, name, &value), MDN_OK);
        assert_true(value == v);
    }
    // The preset still denoises.
    const MeshData noisy = test::noisy(mdn::tools::icosphere(3, 1.0), 0.2, 10);
    assert_true(test::sphere_error(test::denoise(noisy, p), 1.0) < test::sphere_error(noisy, 1.0));
    mdn_params_destroy(p);
}

// The patch similarity changes the weights: with a small h the filter averages only similar
// patches, with a huge one all alike. (A descriptor stage that stored zeros would make the two
// runs identical.)
void test_patch_similarity_takes_effect(void **) {
    const MeshData noisy = test::noisy(mdn::tools::box(12, 1.0), 0.2, 14);
    auto run = [&](double h_scale) {
        mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
        assert_int_equal(mdn_params_apply_preset(p, "paper"), MDN_OK);
        assert_int_equal(mdn_params_set_double(p, "h_scale", h_scale), MDN_OK);
        const MeshData out = test::denoise(noisy, p);
        mdn_params_destroy(p);
        return out;
    };
    const MeshData selective = run(1.0), uniform = run(1000.0);
    double moved = 0.0;
    for (std::size_t k = 0; k < noisy.xyz.size(); ++k)
        moved += std::abs(selective.xyz[k] - uniform.xyz[k]);
    moved /= static_cast<double>(noisy.vertex_count());
    const double edge = 1.0 / 12;
    print_message("h_scale 1 vs 1000: mean coordinate difference %.4f mean edges\n", moved / edge);
    assert_true(moved > 0.01 * edge);
}

// On the paper's model, at the defaults, when the data package has been fetched.
void test_fandisk_quality(void **) {
    const MeshData clean = mdn::tools::read_mesh(test::data_mesh("fandisk.off"));
    MeshData noisy = clean;
    mdn::tools::add_gaussian_noise(noisy, 0.2, 1);
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    const mdn::tools::Comparison c = mdn::tools::compare(clean, test::denoise(noisy, p));
    print_message("fandisk: normal error %.3f deg, volume ratio %.5f\n", c.mean_normal_error_deg,
                  c.volume_ratio);
    assert_true(c.mean_normal_error_deg < 4.0);
    assert_true(std::abs(c.volume_ratio - 1.0) < 0.003);
    mdn_params_destroy(p);
}

} // namespace

int main() {
    const CMUnitTest tests[] = {
        cmocka_unit_test(test_identity_without_filtering),
        cmocka_unit_test(test_plane_and_sphere_are_fixed_points),
        cmocka_unit_test(test_box_keeps_sharp_edges),
        cmocka_unit_test(test_boundary_vertices_fixed),
        cmocka_unit_test(test_components_independent),
        cmocka_unit_test(test_cancellation_at_every_stage),
        cmocka_unit_test(test_conjugate_gradients_report_progress),
        cmocka_unit_test(test_volume_preserved),
        cmocka_unit_test(test_threads_bit_identical),
        cmocka_unit_test(test_paper_preset),
        cmocka_unit_test(test_solvers_agree),
        cmocka_unit_test(test_identity_both_formulations),
        cmocka_unit_test(test_patch_similarity_takes_effect),
        cmocka_unit_test(test_box_volume_kept),
        cmocka_unit_test(test_rounds_adapt_to_the_noise),
        cmocka_unit_test(test_domain_smoothing_only_unfolds),
        cmocka_unit_test(test_linear_field_fit_keeps_curvature),
        cmocka_unit_test(test_later_domains_smoothed_when_many_faces_fold),
        cmocka_unit_test(test_fandisk_quality),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
