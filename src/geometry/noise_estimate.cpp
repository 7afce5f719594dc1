#include "geometry/noise_estimate.hpp"

#include "core/parallel.hpp"
#include "geometry/measures.hpp"
#include "geometry/neighbourhood.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <utility>

namespace mdn {
namespace {

constexpr double kQuantile = 0.25;
constexpr double kHalfNormalQuantile = 0.31863936396437514; // Q_0.25 of |N(0, 1)|
constexpr int kLeastVertices = 50;
constexpr int kMostSamples = 20000; // a quartile to about 1%; bounds time and memory

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

using Term = std::pair<int, double>; // (vertex, coefficient)

// The quadric residual of one vertex as a linear combination of the vertices' normal offsets:
// r_v = h_v - sum_j a_j h_j over its 2-ring (the intercept row of the fit's hat matrix). Its
// terms lie in a per-thread pool (one allocation per pool growth, not one per vertex).
struct Residual {
    double value = 0.0;
    int pool = 0, first = 0, count = 0; // terms: pools[pool][first, first + count), v included
};

// Whether the fit's 6 x 6 system is far from singular: Eigen's rcond estimate above 1e-10. The
// estimate costs a quarter of a fit and is needed only near that threshold: LDL^T with diagonal
// pivoting keeps |L_ij| <= 1, so cond_1(A) <= (6 x 6) x (2^5 x 2^5) x max D / min D, and the
// estimate (an upper bound of the true rcond) exceeds 1e-10 whenever max D / min D < 2.7e5. It is
// consulted only from 1e5 on: the same decisions, bit-identical estimates.
bool well_conditioned(const Eigen::LDLT<Matrix6> &ldlt) {
    const Vector6 d = ldlt.vectorD();
    if (d.minCoeff() > 0.0 && d.maxCoeff() < 1e5 * d.minCoeff()) return true;
    return ldlt.rcond() > 1e-10;
}

// rows: scratch for the fit's design rows (reused across calls, no allocation once grown);
// the terms are appended to pool.
// ring: v's 2-ring, v first, size entries.
bool quadric_residual(const Points &positions, int v, const Vec3 &normal, const int *ring, int size,
                      std::vector<Vector6> &rows, FillVector<Term> &pool, Residual &out) {
    if (size < 10) return false; // v and at least 9 neighbours for 6 unknowns
    const Vec3 e1 = normal.unitOrthogonal(), e2 = normal.cross(e1), pv = point(positions, v);
    // Coordinates in units of the ring's mean distance, so the system is well scaled.
    double radius = 0.0;
    for (int k = 1; k < size; ++k)
        radius += (point(positions, ring[k]) - pv).norm();
    radius /= static_cast<double>(size - 1);
    if (!(radius > 0.0)) return false;
    // X^T X holds the moments sum u^a w^b, a + b <= 4: 15 sums instead of 36 products a row.
    double m[5][5] = {}; // m[a][b] = sum u^a w^b
    rows.resize(static_cast<std::size_t>(size));
    const double inverse_radius = 1.0 / radius;
    for (int k = 1; k < size; ++k) {
        const Vec3 d = (point(positions, ring[k]) - pv) * inverse_radius;
        const double u = d.dot(e1), w = d.dot(e2), uu = u * u, uw = u * w, ww = w * w;
        rows[k] << 1.0, u, w, uu, uw, ww;
        m[0][0] += 1.0, m[1][0] += u, m[0][1] += w;
        m[2][0] += uu, m[1][1] += uw, m[0][2] += ww;
        m[3][0] += uu * u, m[2][1] += uu * w, m[1][2] += uw * w, m[0][3] += ww * w;
        m[4][0] += uu * uu, m[3][1] += uu * uw, m[2][2] += uu * ww, m[1][3] += uw * ww,
            m[0][4] += ww * ww;
    }
    // The powers of u and w in each column of a row: 1, u, w, u^2, uw, w^2.
    static constexpr int kU[6] = {0, 1, 0, 2, 1, 0}, kW[6] = {0, 0, 1, 0, 1, 2};
    Matrix6 A;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            A(i, j) = m[kU[i] + kU[j]][kW[i] + kW[j]];
    const Eigen::LDLT<Matrix6> ldlt(A);
    if (ldlt.info() != Eigen::Success || !well_conditioned(ldlt)) return false;
    const Vector6 intercept = ldlt.solve(Vector6::Unit(0)); // a_j = intercept . x_j
    out.first = static_cast<int>(pool.size());
    out.count = size;
    pool.emplace_back(v, 1.0);
    out.value = 0.0;
    for (int k = 1; k < size; ++k) {
        const double a = intercept.dot(rows[k]);
        pool.emplace_back(ring[k], -a);
        out.value -= a * (point(positions, ring[k]) - pv).dot(normal);
    }
    return std::isfinite(out.value);
}

} // namespace

// The topology-only part of an estimate and the scratch, kept between estimates.
struct NoiseEstimator::State {
    State(const Mesh &mesh_in, int threads_in) : mesh(mesh_in), threads(threads_in) {}
    const Mesh &mesh;
    int threads;
    std::vector<int> sampled;        // the sample vertices
    std::vector<int> slot, needed;   // needed: the samples and their 1-rings; slot: index in it
    Adjacency rings;                 // the 2-ring of needed[i] (empty: skipped), v first
    std::vector<Residual> residuals; // per needed vertex
    std::vector<std::uint8_t> valid;
    std::vector<std::vector<Vector6>> rows; // per thread: a fit's design rows
    // The pools are large (~40 MB at 20,000 samples), so they are FillVectors, which ask for
    // huge pages: far fewer first-touch faults (a pool on 4 KB pages made a call at 416k
    // vertices 1.5x slower on our VM than vectors per vertex from the heap). Reserved for 24
    // terms a residual (a regular 2-ring has 19), so they rarely grow; kept between estimates.
    std::vector<FillVector<Term>> pools;
    // Per thread: each vertex's summed coefficient (all 0 between samples), and the vertices
    // touched for this sample.
    struct Coefficients {
        FillVector<double> sum;  // n entries: huge pages at scan size, as the pools
        FillVector<int> touched; // room for every term of a sample
    };
    std::vector<Coefficients> coefficients;
    std::vector<double> samples;
};

std::vector<int> noise_sample_vertices(int vertex_count, int first, int end) {
    const int stride = std::max(1, (vertex_count + kMostSamples - 1) / kMostSamples);
    std::vector<int> sampled;
    for (int v = (first + stride - 1) / stride * stride; v < end; v += stride)
        sampled.push_back(v);
    return sampled;
}

NoiseEstimator::NoiseEstimator(const Mesh &mesh, int threads)
    : NoiseEstimator(mesh, threads,
                     noise_sample_vertices(mesh.vertex_count(), 0, mesh.vertex_count())) {}

NoiseEstimator::NoiseEstimator(const Mesh &mesh, int threads, std::vector<int> sampled)
    : state_(std::make_unique<State>(mesh, threads)) {
    State &s = *state_;
    const int n = mesh.vertex_count();
    const Adjacency &nb = mesh.topology.vertex_neighbours;
    // The quadric residuals of the samples and of their 1-rings are computed once each.
    s.sampled = std::move(sampled);
    s.slot.assign(static_cast<std::size_t>(n), -1);
    for (const int v : s.sampled) {
        if (s.slot[v] < 0) s.slot[v] = static_cast<int>(s.needed.size()), s.needed.push_back(v);
        for (int k = nb.begin(v); k < nb.end(v); ++k)
            if (s.slot[nb.items[k]] < 0)
                s.slot[nb.items[k]] = static_cast<int>(s.needed.size()),
                s.needed.push_back(nb.items[k]);
    }
    // The 2-rings, walked once per vertex in parallel, packed.
    const std::uint8_t skip = kVertexBoundary | kVertexNonManifold | kVertexIsolated;
    std::vector<NeighbourhoodWalker> walkers;
    for (int i = 0; i < threads; ++i)
        walkers.emplace_back(mesh);
    std::vector<std::vector<int>> rings(static_cast<std::size_t>(threads));
    pack_lists(
        threads, static_cast<int>(s.needed.size()),
        [&](int i, std::vector<int> &out) {
            const int u = s.needed[i];
            if (mesh.topology.vertex_flags[u] & skip) return;
            std::vector<int> &ring = rings[thread_index()];
            walkers[thread_index()].vertex_rings(u, 2, ring);
            out.insert(out.end(), ring.begin(), ring.end());
        },
        s.rings);
    s.residuals.resize(s.needed.size());
    s.valid.resize(s.needed.size());
    s.rows.resize(threads);
    s.pools.resize(threads);
    for (FillVector<Term> &pool : s.pools)
        pool.reserve(s.needed.size() / threads * 24 + 64);
    s.coefficients.resize(threads);
}

NoiseEstimator::~NoiseEstimator() = default;

double estimate_noise_sigma(const Mesh &mesh, const Points &positions, int threads) {
    return NoiseEstimator(mesh, threads).estimate(positions);
}

double NoiseEstimator::estimate(const Points &positions) {
    return noise_sigma_of_samples(samples(positions));
}

double noise_sigma_of_samples(std::vector<double> samples) {
    if (samples.size() < static_cast<std::size_t>(kLeastVertices)) return 0.0;
    const auto at = samples.begin() + static_cast<std::ptrdiff_t>(kQuantile * (samples.size() - 1));
    std::nth_element(samples.begin(), at, samples.end());
    return *at / kHalfNormalQuantile;
}

std::vector<double> NoiseEstimator::samples(const Points &positions) {
    State &s = *state_;
    const Mesh &mesh = s.mesh;
    const Adjacency &nb = mesh.topology.vertex_neighbours;
    for (FillVector<Term> &pool : s.pools)
        pool.clear();
    std::fill(s.valid.begin(), s.valid.end(), std::uint8_t{0});
    parallel_for(
        s.threads, static_cast<int>(s.needed.size()),
        [&](int i) {
            if (s.rings.begin(i) == s.rings.end(i)) return; // skipped: boundary, non-manifold
            const int u = s.needed[i];
            // The area-weighted normal, of the vertices needed only (not all n: at scan size
            // that array's allocation and pass cost more than the fits).
            const Vec3 fan = fan_area_vector(mesh, positions, u);
            const double norm = fan.norm();
            if (!(norm > 0.0)) return;
            const int thread = thread_index();
            s.residuals[i].pool = thread;
            s.valid[i] = quadric_residual(
                positions, u, fan / norm, s.rings.items.data() + s.rings.begin(i),
                s.rings.end(i) - s.rings.begin(i), s.rows[thread], s.pools[thread], s.residuals[i]);
        },
        64);

    // Shape the quadric misses varies smoothly from vertex to vertex, the noise does not: the
    // sample is v's residual less the mean of its 1-ring's, divided by its standard deviation
    // under pure noise, sqrt(sum of squared coefficients) x sigma.
    s.samples.assign(s.sampled.size(), -1.0); // -1: no sample
    parallel_for(
        s.threads, static_cast<int>(s.sampled.size()),
        [&](int i) {
            const int v = s.sampled[static_cast<std::size_t>(i)];
            if (!s.valid[s.slot[v]]) return;
            State::Coefficients &c = s.coefficients[thread_index()];
            if (c.sum.empty()) c.sum.assign(static_cast<std::size_t>(mesh.vertex_count()), 0.0);
            int neighbours = 0, terms_in_all = s.residuals[s.slot[v]].count;
            for (int k = nb.begin(v); k < nb.end(v); ++k) {
                const int j = s.slot[nb.items[k]];
                neighbours += s.valid[j];
                terms_in_all += s.valid[j] ? s.residuals[j].count : 0;
            }
            if (neighbours < 3) return;
            // Sized for every term, so the first touch of a vertex is recorded without a branch
            // (which one is first is a coin flip to the predictor).
            if (c.touched.size() < static_cast<std::size_t>(terms_in_all))
                c.touched.resize(static_cast<std::size_t>(terms_in_all));
            double *sum = c.sum.data();
            int *touched = c.touched.data(), touched_count = 0;
            auto add = [&](const Residual &r, double scale) {
                const Term *terms = s.pools[r.pool].data() + r.first;
                for (int k = 0; k < r.count; ++k) {
                    const auto &[vertex, coefficient] = terms[k];
                    touched[touched_count] = vertex;
                    touched_count += sum[vertex] == 0.0;
                    sum[vertex] += scale * coefficient;
                }
            };
            const double w = -1.0 / neighbours;
            double value = s.residuals[s.slot[v]].value;
            add(s.residuals[s.slot[v]], 1.0);
            for (int k = nb.begin(v); k < nb.end(v); ++k) {
                const int j = s.slot[nb.items[k]];
                if (!s.valid[j]) continue;
                value += w * s.residuals[j].value;
                add(s.residuals[j], w);
            }
            // A vertex whose coefficients cancel to exactly 0 may be listed twice: harmless,
            // its square is 0.
            double variance = 0.0;
            for (int k = 0; k < touched_count; ++k) {
                variance += sum[touched[k]] * sum[touched[k]];
                sum[touched[k]] = 0.0;
            }
            if (variance > 0.0) s.samples[i] = std::abs(value) / std::sqrt(variance);
        },
        64);
    std::vector<double> samples = s.samples;
    samples.erase(std::remove(samples.begin(), samples.end(), -1.0), samples.end());
    return samples;
}

} // namespace mdn
