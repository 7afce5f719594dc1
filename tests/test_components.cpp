// Component tests of geometry/ and solve/ on analytic meshes (libigl style): identities that hold
// exactly, or to rounding, whatever the triangulation.
#include "support.hpp"

#include "core/array_memory.hpp"
#include "core/fast_exp.hpp"
#include "core/progress.hpp"
#include "geometry/face_gradients.hpp"
#include "geometry/laplacian.hpp"
#include "geometry/measures.hpp"
#include "geometry/neighbourhood.hpp"
#include "geometry/noise_estimate.hpp"
#include "geometry/patch_descriptor.hpp"
#include "solve/ordering.hpp"
#include "solve/spd_solver.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/OrderingMethods>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <random>
#include <thread>

using test::MeshData;

namespace {

// An n x n grid over [-1, 1]^2 with every interior vertex moved in the plane by up to 0.3 of a
// cell: irregular triangles, so no identity holds by symmetry alone.
MeshData jittered_grid(int n, unsigned seed) {
    MeshData m = mdn::tools::grid_patch(n, 2.0);
    std::mt19937 engine(seed);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3);
    const double cell = 2.0 / n;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
            double *p = &m.xyz[3 * (i * (n + 1) + j)];
            p[0] -= 1.0;
            p[1] -= 1.0;
            if (i == 0 || j == 0 || i == n || j == n) continue;
            p[0] += jitter(engine) * cell;
            p[1] += jitter(engine) * cell;
        }
    return m;
}

// The grid lifted onto z = f(x, y).
template <class Height> MeshData lifted(MeshData m, Height &&f) {
    for (std::size_t v = 0; v < m.vertex_count(); ++v)
        m.xyz[3 * v + 2] = f(m.xyz[3 * v], m.xyz[3 * v + 1]);
    return m;
}

void test_gradient_of_linear_function_is_constant(void **) {
    // On the plane z = 0.3 x - 0.2 y + 1, f(p) = a . p has the tangential part of a as its
    // gradient on every face.
    const MeshData plane =
        lifted(jittered_grid(12, 1), [](double x, double y) { return 0.3 * x - 0.2 * y + 1; });
    const mdn::Mesh mesh = test::to_mesh(plane);
    mdn::FaceGradients g;
    mdn::compute_face_gradients(mesh, mesh.positions, 1, g);
    const mdn::Vec3 a(1.5, -2.0, 0.7);
    const mdn::Vec3 n = mdn::Vec3(-0.3, 0.2, 1.0).normalized();
    const mdn::Vec3 expected = a - a.dot(n) * n;
    double worst = 0.0;
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        mdn::Vec3 gradient = mdn::Vec3::Zero();
        for (int k = 0; k < 3; ++k)
            gradient +=
                g.gradients[t].col(k) * a.dot(mdn::point(mesh.positions, mesh.triangles[t][k]));
        worst = std::max(worst, (gradient - expected).norm());
        // The gradient of the coordinates is the tangent projector, and its vector form says so.
        mdn::Mat3 G = mdn::Mat3::Zero();
        for (int k = 0; k < 3; ++k)
            G += g.gradients[t].col(k) * mesh.positions.row(mesh.triangles[t][k]);
        worst = std::max(worst, (G - (mdn::Mat3::Identity() - n * n.transpose())).norm());
        const mdn::Vec3 r = mdn::position_gradient_vector(mesh, g, mesh.positions, t);
        worst = std::max(worst, (mdn::position_gradient_matrix(r) - G).norm());
    }
    print_message("largest deviation from the constant gradient: %.3g\n", worst);
    assert_true(worst < 1e-12);
}

// Where the area floor holds (slivers) and where all corners coincide, the vector form of the
// coordinates' gradient still equals sum_a grad phi_a p_a^T: s (I - n n^T) with s < 1, and 0.
void test_position_gradient_vector_on_degenerate_faces(void **) {
    MeshData m;
    m.xyz = {0, 0, 0, 1, 0, 0, 0.5, 1e-4, 0,    // a sliver: area 5e-5, floored at 5e-4
             2, 0, 0, 2, 0, 0, 2,   0,    0,    // three coincident corners
             0, 2, 0, 1, 2, 0, 0,   3,    0.5}; // a regular triangle
    m.triangles = {0, 1, 2, 3, 4, 5, 6, 7, 8};
    const mdn::Mesh mesh = test::to_mesh(m);
    mdn::FaceGradients g;
    mdn::compute_face_gradients(mesh, mesh.positions, 1, g);
    double expected_scale[3] = {5e-5 / (5e-4 * 1.0), 0.0, 1.0};
    for (int t = 0; t < 3; ++t) {
        mdn::Mat3 G = mdn::Mat3::Zero();
        for (int k = 0; k < 3; ++k)
            G += g.gradients[t].col(k) * mesh.positions.row(mesh.triangles[t][k]);
        const mdn::Vec3 r = mdn::position_gradient_vector(mesh, g, mesh.positions, t);
        print_message("face %d: |r|^2 %.6g, |G - matrix(r)| %.3g\n", t, r.squaredNorm(),
                      (mdn::position_gradient_matrix(r) - G).norm());
        assert_true((mdn::position_gradient_matrix(r) - G).norm() < 1e-9);
        assert_true(std::abs(r.squaredNorm() - expected_scale[t]) < 1e-6);
    }
}

// An estimator kept across estimates (the adaptive rounds' use) carries nothing from one mesh
// state into the next: each estimate equals a fresh one bit for bit, whatever came before, and
// with two threads as with one. And it measures: sigma 0.1 and 0.3 mean edges of isotropic noise
// on a sphere are read within 15%.
void test_noise_estimator_keeps_nothing_between_estimates(void **) {
    const MeshData clean = mdn::tools::icosphere(4, 1.0);
    const mdn::Mesh mesh = test::to_mesh(clean);
    const double edge = mdn::mean_edge_length(mesh, mesh.positions);
    const mdn::Mesh light = test::to_mesh(test::noisy(clean, 0.1, 3));
    const mdn::Mesh heavy = test::to_mesh(test::noisy(clean, 0.3, 4));
    const double fresh_light = mdn::estimate_noise_sigma(mesh, light.positions, 1);
    const double fresh_heavy = mdn::estimate_noise_sigma(mesh, heavy.positions, 1);
    print_message("estimate / truth: %.3f at 0.1, %.3f at 0.3\n", fresh_light / (0.1 * edge),
                  fresh_heavy / (0.3 * edge));
    assert_true(std::abs(fresh_light / (0.1 * edge) - 1.0) < 0.15);
    assert_true(std::abs(fresh_heavy / (0.3 * edge) - 1.0) < 0.15);
    for (int threads : {1, 2}) {
        mdn::NoiseEstimator estimator(mesh, threads);
        const double first = estimator.estimate(light.positions);
        const double second = estimator.estimate(heavy.positions);
        const double again = estimator.estimate(light.positions);
        assert_true(first == fresh_light && again == fresh_light && second == fresh_heavy);
    }
}

void test_cotangent_laplacian_annihilates_linear_fields_on_a_plane(void **) {
    const MeshData plane = jittered_grid(12, 2);
    const mdn::Mesh mesh = test::to_mesh(plane);
    Eigen::VectorXd w;
    mdn::edge_weights(mesh, mesh.positions, mdn::EdgeWeights::Cotangent, 1, w);
    const mdn::Adjacency &nb = mesh.topology.vertex_neighbours;
    auto f = [](const mdn::Vec3 &p) { return 2.0 * p.x() - 3.0 * p.y() + 0.5; };
    double worst = 0.0, scale = 0.0;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
        if (mesh.topology.is(v, mdn::kVertexBoundary)) continue;
        double sum = 0.0;
        for (int s = nb.begin(v); s < nb.end(v); ++s) {
            sum += w[s] *
                   (f(mdn::point(mesh.positions, nb.items[s])) - f(mdn::point(mesh.positions, v)));
            scale = std::max(scale, std::abs(w[s]));
        }
        worst = std::max(worst, std::abs(sum));
    }
    print_message("largest |L f| at an interior vertex: %.3g (weights up to %.3g)\n", worst, scale);
    assert_true(scale > 0.1);
    assert_true(worst < 1e-12);
    // Uniform weights do not: the jittered grid is irregular.
    mdn::edge_weights(mesh, mesh.positions, mdn::EdgeWeights::Uniform, 1, w);
    double uniform_worst = 0.0;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
        if (mesh.topology.is(v, mdn::kVertexBoundary)) continue;
        double sum = 0.0;
        for (int s = nb.begin(v); s < nb.end(v); ++s)
            sum += w[s] *
                   (f(mdn::point(mesh.positions, nb.items[s])) - f(mdn::point(mesh.positions, v)));
        uniform_worst = std::max(uniform_worst, std::abs(sum));
    }
    assert_true(uniform_worst > 1e-3);
}

// The search window's walk over the fixed-stride neighbour table, alone and as a pair walked
// together, equals the walk over the general adjacency (the table left empty, as for a mesh
// with non-manifold edges): the same faces in the same order, on an open grid (boundary slots)
// and a closed sphere, under a cap that cuts windows short and one that does not.
void test_face_walks_on_triples_equal_general_walk(void **) {
    for (const MeshData &data :
         {jittered_grid(14, 5), test::noisy(mdn::tools::icosphere(3, 1.0), 0.3, 2)}) {
        const mdn::Mesh mesh = test::to_mesh(data);
        assert_false(mesh.topology.face_neighbour_triples.empty());
        mdn::Mesh general = mesh;
        general.topology.face_neighbour_triples.clear();
        mdn::FaceGradients g;
        mdn::compute_face_gradients(mesh, mesh.positions, 1, g);
        const double edge = mdn::tools::mean_edge_length(data);
        mdn::NeighbourhoodWalker walker(mesh), general_walker(general);
        mdn::FillVector<int> window, expected, second, second_expected;
        std::size_t longest = 0;
        for (int most : {mdn::most_faces_within(3.0), 10})
            for (int t = 0; t < mesh.triangle_count(); ++t) {
                walker.faces_within(t, g.barycenters, 3.0 * edge, most, window);
                general_walker.faces_within(t, g.barycenters, 3.0 * edge, most, expected);
                assert_true(window == expected);
                longest = std::max(longest, window.size());
                // The interleaved pair walks (and the general walker's pair, one after the
                // other) give each face's own window.
                const int u = (t * 7 + 3) % mesh.triangle_count();
                if (u == t) continue;
                general_walker.faces_within(u, g.barycenters, 3.0 * edge, most, second_expected);
                for (mdn::NeighbourhoodWalker *w : {&walker, &general_walker}) {
                    w->faces_within_pair(t, u, g.barycenters, 3.0 * edge, most, window, second);
                    assert_true(window == expected);
                    assert_true(second == second_expected);
                }
            }
        assert_true(longest > 10); // windows reach beyond the small cap
    }
}

// The descriptor of the vertex nearest the origin, its frame normal given.
std::vector<double> describe_centre(const MeshData &m, const mdn::Vec3 &normal) {
    const mdn::Mesh mesh = test::to_mesh(m);
    int centre = 0;
    for (int v = 1; v < mesh.vertex_count(); ++v)
        if (mdn::point(mesh.positions, v).squaredNorm() <
            mdn::point(mesh.positions, centre).squaredNorm())
            centre = v;
    mdn::NeighbourhoodWalker walker(mesh);
    std::vector<int> ring;
    walker.vertex_rings(centre, 3, ring);
    const mdn::PatchDescriptor descriptor(7, 0.45);
    std::vector<double> heights(descriptor.size());
    descriptor.describe(mdn::point(mesh.positions, centre), normal, mesh.positions, ring,
                        heights.data());
    return heights;
}

// top_eigenvector against Eigen's solver: a random rotation of eigenvalues (1, e, f), the
// filter's near-rank-one case (a projector's complement plus small noise) down to general
// symmetric matrices with negative eigenvalues; the result is a unit eigenvector of the largest
// eigenvalue (|a v - lambda v| to rounding over the gap, parallel to Eigen's iterative one). A
// double largest eigenvalue and a multiple of the identity give a vector of the top eigenspace
// (to about 1e-8 on x86-64 and 1e-6 with arm64's fused multiply-adds, as Eigen's direct
// solver, which answers there, is).
void test_top_eigenvector_matches_eigens_solver(void **) {
    std::mt19937 engine(7);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    const auto rotation = [&] {
        return Eigen::Quaterniond(uniform(engine), uniform(engine), uniform(engine),
                                  uniform(engine))
            .normalized()
            .toRotationMatrix();
    };
    double worst_sine = 0.0;
    for (int trial = 0; trial < 20000; ++trial) {
        Eigen::Vector3d values;
        if (trial % 3 == 0)
            values << 1.0, 0.05 * std::abs(uniform(engine)), 0.01 * uniform(engine);
        else if (trial % 3 == 1)
            values << uniform(engine), uniform(engine), uniform(engine);
        else
            values << 3.0 * uniform(engine), 1e-3 * uniform(engine), uniform(engine);
        const Eigen::Matrix3d q = rotation();
        const Eigen::Matrix3d a = q * values.asDiagonal() * q.transpose();
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(a);
        const Eigen::Vector3d sorted = eigen.eigenvalues();
        const double gap = sorted[2] - sorted[1];
        if (!(gap > 1e-3 * a.norm())) continue;
        const Eigen::Vector3d v = mdn::top_eigenvector(a);
        assert_true(std::abs(v.norm() - 1.0) < 1e-14);
        const double residual = (a * v - sorted[2] * v).norm();
        assert_true(residual < 1e-12 * a.norm() / (gap / a.norm()));
        // The sine of the angle between them (acos near 1 would only show rounding).
        worst_sine = std::max(worst_sine, v.cross(eigen.eigenvectors().col(2)).norm());
    }
    std::printf("largest sine of the angle to Eigen's: %.2g\n", worst_sine);
    assert_true(worst_sine < 1e-10);
    // A double largest eigenvalue: a vector of its plane.
    const Eigen::Matrix3d q = rotation();
    const Eigen::Matrix3d twice = q * Eigen::Vector3d(0.5, 2.0, 2.0).asDiagonal() * q.transpose();
    const Eigen::Vector3d v = mdn::top_eigenvector(twice);
    assert_true((twice * v - 2.0 * v).norm() < 1e-5); // the bottom one's would be 1.5
    assert_true(std::abs(v.norm() - 1.0) < 1e-14);
    assert_true((mdn::top_eigenvector(3.0 * Eigen::Matrix3d::Identity()) - Eigen::Vector3d::UnitZ())
                    .norm() == 0.0);
}

void test_plane_patch_descriptor_is_zero(void **) {
    const mdn::Vec3 n = mdn::Vec3(0.2, -0.1, 1.0).normalized();
    MeshData plane = jittered_grid(16, 3);
    // Tilt the plane to the normal n (the rotation taking z to n), centre at the origin.
    const Eigen::Matrix3d R =
        Eigen::Quaterniond::FromTwoVectors(mdn::Vec3::UnitZ(), n).toRotationMatrix();
    for (std::size_t v = 0; v < plane.vertex_count(); ++v) {
        Eigen::Map<Eigen::Vector3d> p(&plane.xyz[3 * v]);
        p = R * Eigen::Vector3d(p);
    }
    double worst = 0.0;
    for (double h : describe_centre(plane, n))
        worst = std::max(worst, std::abs(h));
    assert_true(worst < 1e-12);
}

void test_paraboloid_descriptor_is_rotation_invariant(void **) {
    auto paraboloid = [](double x, double y) { return 0.6 * x * x + 0.15 * y * y + 0.2 * x * y; };
    const MeshData surface = lifted(jittered_grid(16, 4), paraboloid);
    const std::vector<double> reference = describe_centre(surface, mdn::Vec3::UnitZ());
    double size = 0.0;
    for (double h : reference)
        size = std::max(size, std::abs(h));
    print_message("paraboloid patch: largest height %.4f\n", size);
    assert_true(size > 0.01); // a real shape, not zeros

    // Turns about the normal (the case an arbitrary tangent basis gets wrong) and about others.
    const Eigen::AngleAxisd turns[] = {{0.7, mdn::Vec3::UnitZ()},
                                       {2.4, mdn::Vec3::UnitZ()},
                                       {1.1, mdn::Vec3(1, 2, 3).normalized()},
                                       {-2.0, mdn::Vec3(-1, 0.5, 0.2).normalized()}};
    for (const Eigen::AngleAxisd &turn : turns) {
        const Eigen::Matrix3d R = turn.toRotationMatrix();
        MeshData rotated = surface;
        for (std::size_t v = 0; v < rotated.vertex_count(); ++v) {
            Eigen::Map<Eigen::Vector3d> p(&rotated.xyz[3 * v]);
            p = R * Eigen::Vector3d(p);
        }
        const std::vector<double> heights = describe_centre(rotated, R * mdn::Vec3::UnitZ());
        double worst = 0.0;
        for (std::size_t k = 0; k < heights.size(); ++k)
            worst = std::max(worst, std::abs(heights[k] - reference[k]));
        print_message("rotation by %.2f rad: largest height difference %.3g\n", turn.angle(),
                      worst);
        assert_true(worst < 1e-8 * size);
    }
}

// The 5-point Laplacian of a side x side grid with diagonal(r) on the diagonal of row r.
template <class Diagonal> mdn::SparseMatrix grid_laplacian(int side, Diagonal diagonal) {
    const int n = side * side;
    std::vector<Eigen::Triplet<double, int>> entries;
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j) {
            const int r = i * side + j;
            entries.emplace_back(r, r, diagonal(r));
            if (i > 0) entries.emplace_back(r, r - side, -1.0);
            if (i + 1 < side) entries.emplace_back(r, r + side, -1.0);
            if (j > 0) entries.emplace_back(r, r - 1, -1.0);
            if (j + 1 < side) entries.emplace_back(r, r + 1, -1.0);
        }
    mdn::SparseMatrix L(n, n);
    L.setFromTriplets(entries.begin(), entries.end());
    return L;
}

void test_conjugate_gradient_equals_direct_solve(void **) {
    // A 2D grid Laplacian plus a diagonal shift: sparse, SPD, and not diagonally trivial.
    const int side = 30, n = side * side;
    const mdn::SparseMatrix M = grid_laplacian(side, [](int r) { return 4.05 + 0.01 * (r % 7); });
    // Four right-hand sides: the product's passes of three columns and of one.
    const Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, 4), guess = Eigen::MatrixXd::Zero(n, 4);

    mdn::SpdSolver direct({mdn::SolverKind::Direct, 1e-6, 1});
    direct.set_matrix(M);
    Eigen::MatrixXd x = guess;
    direct.solve(B, x);
    assert_true((M * x - B).norm() < 1e-10 * B.norm());
    for (int threads : {1, 2}) {
        mdn::SpdSolver cg({mdn::SolverKind::ConjugateGradient, 1e-13, threads});
        cg.set_matrix(M);
        Eigen::MatrixXd y = guess;
        cg.solve(B, y);
        print_message("cg (%d threads) vs direct: %.3g relative\n", threads,
                      (y - x).norm() / x.norm());
        assert_true((y - x).norm() < 1e-10 * x.norm());
    }
}

// The filter's exp: within 2 ulp of std::exp over its domain [-700, 0] (a million random
// points and the ends), and exactly 1 at 0 (a face's own weight).
void test_exp_nonpositive_matches_std_exp(void **) {
    std::mt19937_64 engine(3);
    std::uniform_real_distribution<double> wide(-700.0, 0.0), window(-36.0, 0.0);
    double worst = 0.0;
    auto check = [&](double x) {
        const double expected = std::exp(x);
        worst = std::max(worst, std::abs(mdn::exp_nonpositive(x) - expected) / expected);
    };
    for (int i = 0; i < 500000; ++i) {
        check(wide(engine));
        check(window(engine));
    }
    for (double x : {-700.0, -36.0, -1.0, -1e-300, -0.0})
        check(x);
    print_message("exp_nonpositive: largest relative error %.3g\n", worst);
    assert_true(worst < 2.0 * std::numeric_limits<double>::epsilon());
    assert_true(mdn::exp_nonpositive(0.0) == 1.0);
}

// pack_lists gives the lists of a serial loop, in order, for any thread count: 1000 elements (not
// a multiple of its 256-element blocks), lists of 0-6 items whose order within a list the
// callback changes after appending (as the Poisson pattern sorts), and no elements at all.
void test_pack_lists_matches_a_serial_loop(void **) {
    auto list = [](int i, std::vector<int> &out) {
        const std::size_t first = out.size();
        for (int k = 0; k < i % 7; ++k)
            out.push_back(1000 * i - k);
        std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
    };
    std::vector<int> expected_offsets{0}, expected_items;
    for (int i = 0; i < 1000; ++i) {
        list(i, expected_items);
        expected_offsets.push_back(static_cast<int>(expected_items.size()));
    }
    for (int threads : {1, 2, 3}) {
        const mdn::TeamScope team(threads);
        mdn::Adjacency packed;
        mdn::pack_lists(threads, 1000, list, packed);
        assert_true(std::equal(packed.offsets.begin(), packed.offsets.end(),
                               expected_offsets.begin(), expected_offsets.end()));
        assert_true(std::equal(packed.items.begin(), packed.items.end(), expected_items.begin(),
                               expected_items.end()));
        mdn::pack_lists(threads, 0, list, packed);
        assert_int_equal(packed.offsets.size(), 1);
        assert_int_equal(packed.offsets[0], 0);
        assert_int_equal(packed.items.size(), 0);
    }
}

// Medium arrays come from 2 MB slabs kept while a call runs: a block freed inside a scope is the
// next allocation's of its size class (no new slab, no new page faults); when the last scope
// ends the idle slabs are returned, and a block that outlives the scope keeps its slab until it
// is freed. Every byte of a block is the caller's (written and read back at both ends).
void test_medium_arrays_reuse_pooled_blocks_during_a_call(void **) {
    if (!mdn::array_pool_active()) skip(); // medium arrays are heap blocks here
    const std::size_t before = mdn::array_pool_slabs();
    mdn::FillVector<double> kept;
    {
        const mdn::ArrayPoolScope scope;
        const double *first = nullptr;
        for (int round = 0; round < 3; ++round) {
            mdn::FillVector<double> field(20000); // 160 KB: a 256 KB block
            field.front() = round, field.back() = -round;
            assert_true(field.front() == round && field.back() == -round);
            if (round == 0) first = field.data();
            assert_ptr_equal(field.data(), first);
            assert_int_equal(mdn::array_pool_slabs(), before + 1);
        }
        assert_int_equal(mdn::array_pool_slabs(), before + 1); // idle, kept for the call
        // Every class from 64 KB to 2 MB (the 256 KB one has its slab), written end to end.
        std::vector<mdn::FillVector<char>> blocks;
        for (std::size_t bytes = mdn::kPooledBytes; bytes <= (std::size_t{2} << 20); bytes *= 2) {
            blocks.emplace_back(bytes); // a class's largest array
            std::fill(blocks.back().begin(), blocks.back().end(), char(7));
            assert_int_equal(std::count(blocks.back().begin(), blocks.back().end(), char(7)),
                             bytes);
        }
        assert_int_equal(mdn::array_pool_slabs(), before + 6);
        kept.resize(30000);
        kept.back() = 1.0;
    }
    assert_int_equal(mdn::array_pool_slabs(), before + 1); // kept's slab
    assert_true(kept.back() == 1.0);
    mdn::FillVector<double>().swap(kept);
    assert_int_equal(mdn::array_pool_slabs(), before);
    // Outside a call a freed block's slab goes at once.
    { mdn::FillVector<double> alone(20000); }
    assert_int_equal(mdn::array_pool_slabs(), before);
}

// Auto's conjugate gradients on a system small enough to factorise hand over to the
// factorisation when they have not converged in kHandOverIterations (a 150 x 150 grid Laplacian,
// condition number ~5000: Jacobi CG needs ~1000 iterations for 1e-12), giving the direct
// solution bit for bit; the solver then stays direct for its next matrix, even a well-conditioned
// one. On that well-conditioned one a fresh Auto solver runs CG (close to the direct solution,
// not equal to it).
void test_auto_hands_over_to_the_factorisation(void **) {
    const int side = 150, n = side * side;
    const mdn::SparseMatrix hard = grid_laplacian(side, [](int) { return 4.0; });
    const mdn::SparseMatrix easy = grid_laplacian(side, [](int r) { return 4.5 + 0.01 * (r % 7); });
    const Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, 3), guess = Eigen::MatrixXd::Zero(n, 3);
    auto solved = [&](mdn::SpdSolver &solver, const mdn::SparseMatrix &M) {
        solver.set_matrix(M);
        Eigen::MatrixXd x = guess;
        solver.solve(B, x);
        return x;
    };
    mdn::SpdSolver direct({mdn::SolverKind::Direct, 1e-12, 1});
    const Eigen::MatrixXd hard_direct = solved(direct, hard), easy_direct = solved(direct, easy);
    assert_true((hard * hard_direct - B).norm() < 1e-10 * B.norm());

    const mdn::SolverSettings iterative_first{mdn::SolverKind::Auto, 1e-12, 2, 0};
    mdn::SpdSolver automatic(iterative_first);
    assert_true(solved(automatic, hard) == hard_direct);
    assert_true(solved(automatic, easy) == easy_direct);

    mdn::SpdSolver fresh(iterative_first);
    const Eigen::MatrixXd easy_cg = solved(fresh, easy);
    print_message("auto on the easy system: %.3g relative to direct\n",
                  (easy_cg - easy_direct).norm() / easy_direct.norm());
    assert_true(easy_cg != easy_direct);
    assert_true((easy_cg - easy_direct).norm() < 1e-9 * easy_direct.norm());
}

// The progress heartbeat (issue #14): a loop with no report of its own still reaches the
// callback every Progress::kHeartbeat on the calling thread, in its current stage, and a
// cancel from a beat stops the loop long before its end, on one thread and on a team.
struct Heard {
    int calls = 0, cancel_at = 0; // cancel_at: the call that cancels (0 = never)
    std::thread::id thread;
    bool other_thread = false;
    std::string stage;
};

int hear(void *user, double, const char *stage) {
    Heard &heard = *static_cast<Heard *>(user);
    heard.other_thread = heard.other_thread || std::this_thread::get_id() != heard.thread;
    heard.stage = stage;
    return ++heard.calls == heard.cancel_at;
}

void test_heartbeat_reaches_the_callback_during_a_silent_loop(void **) {
    using namespace std::chrono;
    const int items = 2000; // 1 ms each: two seconds of work without a report
    for (int threads : {1, 2}) {
        Heard heard;
        heard.thread = std::this_thread::get_id();
        mdn::Progress progress(hear, &heard);
        const mdn::TeamScope team(threads);
        const mdn::PulseScope pulse(progress);
        progress.report(0.5, "filter");
        heard.calls = 0;
        std::atomic<int> done{0};
        mdn::parallel_for(threads, items, [&](int) {
            std::this_thread::sleep_for(microseconds(1000));
            ++done;
        });
        const double per_thread_seconds = items * 1e-3 / threads;
        print_message("%d thread(s): %d beats in %.1f s of loop\n", threads, heard.calls,
                      per_thread_seconds);
        // About one per 0.1 s; a loaded machine only stretches the sleeps, so the loop longer.
        assert_true(heard.calls >= 5);
        assert_false(heard.other_thread);
        assert_string_equal(heard.stage.c_str(), "filter");
        assert_int_equal(done.load(), items);
    }
    for (int threads : {1, 2}) {
        Heard heard;
        heard.thread = std::this_thread::get_id();
        heard.cancel_at = 1;
        mdn::Progress progress(hear, &heard);
        const mdn::TeamScope team(threads);
        const mdn::PulseScope pulse(progress);
        std::atomic<int> done{0};
        bool cancelled = false;
        try {
            mdn::parallel_for(threads, items, [&](int) {
                std::this_thread::sleep_for(microseconds(1000));
                ++done;
            });
        } catch (const mdn::Error &e) {
            cancelled = e.status() == MDN_ERROR_CANCELLED;
        }
        print_message("%d thread(s): cancelled after %d of %d items\n", threads, done.load(),
                      items);
        assert_true(cancelled);
        // The first beat comes after 0.1 s; the other thread stops at its next checkpoint.
        assert_true(done.load() < items / 2);
    }
}

// The direct factorisation beats the pulse as it goes: a cancel arrives inside one large
// factorisation (a 3D grid Laplacian: its fill makes it take seconds), not after it.
void test_direct_factorisation_beats_the_pulse(void **) {
    const int side = 28, n = side * side * side;
    std::vector<Eigen::Triplet<double, int>> entries;
    auto at = [&](int i, int j, int k) { return (i * side + j) * side + k; };
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j)
            for (int k = 0; k < side; ++k) {
                const int r = at(i, j, k);
                entries.emplace_back(r, r, 6.01);
                if (i > 0) entries.emplace_back(r, at(i - 1, j, k), -1.0);
                if (i + 1 < side) entries.emplace_back(r, at(i + 1, j, k), -1.0);
                if (j > 0) entries.emplace_back(r, at(i, j - 1, k), -1.0);
                if (j + 1 < side) entries.emplace_back(r, at(i, j + 1, k), -1.0);
                if (k > 0) entries.emplace_back(r, at(i, j, k - 1), -1.0);
                if (k + 1 < side) entries.emplace_back(r, at(i, j, k + 1), -1.0);
            }
    mdn::SparseMatrix M(n, n);
    M.setFromTriplets(entries.begin(), entries.end());
    for (int cancel_at : {0, 1}) {
        Heard heard;
        heard.thread = std::this_thread::get_id();
        heard.cancel_at = cancel_at;
        mdn::Progress progress(hear, &heard);
        const mdn::PulseScope pulse(progress);
        mdn::SpdSolver direct({mdn::SolverKind::Direct, 1e-6, 1});
        const auto start = std::chrono::steady_clock::now();
        bool cancelled = false;
        try {
            direct.set_matrix(M);
        } catch (const mdn::Error &e) {
            cancelled = e.status() == MDN_ERROR_CANCELLED;
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        print_message("factorisation of %d unknowns: %d beats, %s after %.2f s\n", n, heard.calls,
                      cancelled ? "cancelled" : "done", seconds);
        if (cancel_at == 0) {
            assert_false(cancelled);
            assert_true(heard.calls >= 2);
            const Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, 3);
            Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, 3);
            direct.solve(B, x);
            assert_true((M * x - B).norm() < 1e-10 * B.norm());
        } else {
            assert_true(cancelled);
            assert_int_equal(heard.calls, 1);
        }
    }
}

// The normal matrix of a side x side grid's least-squares reconstruction has the pattern of L^2,
// L the grid's Laplacian (the 2-ring): this one is positive definite.
mdn::SparseMatrix grid_normal_matrix(int side) {
    const int n = side * side;
    const mdn::SparseMatrix L = grid_laplacian(side, [](int) { return 4.0; });
    mdn::SparseMatrix M = L * L;
    for (int r = 0; r < n; ++r)
        M.coeffRef(r, r) += 0.01;
    M.makeCompressed();
    return M;
}

// A pulse that counts its beats and cancels at beat cancel_at (0 = never): no clock, so the
// test does not depend on the machine's speed.
struct CountingPulse final : mdn::Pulse {
    int beats = 0, cancel_at = 0;
    void beat() override {
        if (++beats == cancel_at) throw mdn::Error(MDN_ERROR_CANCELLED, "cancelled");
    }
};

// The fill-reducing ordering is Eigen's AMD permutation exactly (so factors and results are
// unchanged), a permutation, and the calling thread beats the pulse while the worker orders
// (issue #14): a 250k-unknown grid takes far longer than the 20 ms between two beats.
void test_ordering_is_eigens_amd_and_beats_the_pulse(void **) {
    const mdn::SparseMatrix M = grid_normal_matrix(500);
    const int n = static_cast<int>(M.rows());
    mdn::Permutation eigen;
    Eigen::AMDOrdering<int>()(M.selfadjointView<Eigen::Lower>(), eigen);
    CountingPulse pulse;
    mdn::Permutation permutation;
    {
        const mdn::PulseScope scope(pulse);
        permutation = mdn::minimum_degree(M);
    }
    const auto &order = permutation.indices();
    print_message("ordering of %d unknowns: %d beats\n", n, pulse.beats);
    assert_int_equal(order.size(), n);
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    for (int row : order) {
        assert_true(row >= 0 && row < n);
        assert_false(seen[row]);
        seen[row] = 1;
    }
    assert_true(std::equal(order.begin(), order.end(), eigen.indices().data()));
    assert_true(pulse.beats >= 2);
}

// A cancel during the ordering returns at once (the worker finishes alone on its copy), and
// leaves the solver able to analyse and factorise the same matrix afterwards, with a correct
// solve.
void test_cancel_during_the_ordering(void **) {
    const mdn::SparseMatrix large = grid_normal_matrix(500), M = grid_normal_matrix(120);
    const int n = static_cast<int>(M.rows());
    mdn::SpdSolver direct({mdn::SolverKind::Direct, 1e-6, 1});
    CountingPulse pulse;
    pulse.cancel_at = 3;
    bool cancelled = false;
    try {
        const mdn::PulseScope scope(pulse);
        mdn::minimum_degree(large);
    } catch (const mdn::Error &e) {
        cancelled = e.status() == MDN_ERROR_CANCELLED;
    }
    assert_true(cancelled);
    assert_int_equal(pulse.beats, 3);

    // Through the solver: the ordering is the analysis's first step, so the third beat of a
    // factorisation is inside it; then the same solver without a pulse.
    pulse.beats = 0;
    cancelled = false;
    try {
        const mdn::PulseScope scope(pulse);
        direct.set_matrix(M);
    } catch (const mdn::Error &e) {
        cancelled = e.status() == MDN_ERROR_CANCELLED;
    }
    assert_true(cancelled);
    direct.set_matrix(M);
    const Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, 3);
    Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, 3);
    direct.solve(B, x);
    assert_true((M * x - B).norm() < 1e-10 * B.norm());
}

} // namespace

int main() {
    const CMUnitTest tests[] = {
        cmocka_unit_test(test_gradient_of_linear_function_is_constant),
        cmocka_unit_test(test_face_walks_on_triples_equal_general_walk),
        cmocka_unit_test(test_position_gradient_vector_on_degenerate_faces),
        cmocka_unit_test(test_noise_estimator_keeps_nothing_between_estimates),
        cmocka_unit_test(test_cotangent_laplacian_annihilates_linear_fields_on_a_plane),
        cmocka_unit_test(test_top_eigenvector_matches_eigens_solver),
        cmocka_unit_test(test_plane_patch_descriptor_is_zero),
        cmocka_unit_test(test_paraboloid_descriptor_is_rotation_invariant),
        cmocka_unit_test(test_conjugate_gradient_equals_direct_solve),
        cmocka_unit_test(test_auto_hands_over_to_the_factorisation),
        cmocka_unit_test(test_exp_nonpositive_matches_std_exp),
        cmocka_unit_test(test_pack_lists_matches_a_serial_loop),
        cmocka_unit_test(test_medium_arrays_reuse_pooled_blocks_during_a_call),
        cmocka_unit_test(test_heartbeat_reaches_the_callback_during_a_silent_loop),
        cmocka_unit_test(test_direct_factorisation_beats_the_pulse),
        cmocka_unit_test(test_ordering_is_eigens_amd_and_beats_the_pulse),
        cmocka_unit_test(test_cancel_during_the_ordering),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
