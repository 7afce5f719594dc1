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

// rows: scratch for the fit's design rows (reused across calls, no allocation once grown);
// the terms are appended to pool.
bool quadric_residual(const Points &positions, int v, const Vec3 &normal,
                      const std::vector<int> &ring, std::vector<Vector6> &rows,
                      FillVector<Term> &pool, Residual &out) {
    if (ring.size() < 10) return false; // v and at least 9 neighbours for 6 unknowns
    const Vec3 e1 = normal.unitOrthogonal(), e2 = normal.cross(e1), pv = point(positions, v);
    // Coordinates in units of the ring's mean distance, so the system is well scaled.
    double radius = 0.0;
    for (std::size_t k = 1; k < ring.size(); ++k)
        radius += (point(positions, ring[k]) - pv).norm();
    radius /= static_cast<double>(ring.size() - 1);
    if (!(radius > 0.0)) return false;
    // X^T X holds the moments sum u^a w^b, a + b <= 4: 15 sums instead of 36 products a row.
    double m[5][5] = {}; // m[a][b] = sum u^a w^b
    rows.resize(ring.size());
    const double inverse_radius = 1.0 / radius;
    for (std::size_t k = 1; k < ring.size(); ++k) {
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
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-10)) return false;
    const Vector6 intercept = ldlt.solve(Vector6::Unit(0)); // a_j = intercept . x_j
    out.first = static_cast<int>(pool.size());
    out.count = static_cast<int>(ring.size());
    pool.emplace_back(v, 1.0);
    out.value = 0.0;
    for (std::size_t k = 1; k < ring.size(); ++k) {
        const double a = intercept.dot(rows[k]);
        pool.emplace_back(ring[k], -a);
        out.value -= a * (point(positions, ring[k]) - pv).dot(normal);
    }
    return std::isfinite(out.value);
}

} // namespace

double estimate_noise_sigma(const Mesh &mesh, const Points &positions, int threads) {
    const int n = mesh.vertex_count();
    const std::uint8_t skip = kVertexBoundary | kVertexNonManifold | kVertexIsolated;
    const Adjacency &nb = mesh.topology.vertex_neighbours;
    // Every stride-th vertex is a sample (a fixed choice: the result is deterministic); the
    // quadric residuals of the samples and of their 1-rings are computed once each.
    const int stride = std::max(1, (n + kMostSamples - 1) / kMostSamples);
    const int count = (n + stride - 1) / stride;
    std::vector<int> slot(n, -1), needed;
    for (int i = 0; i < count; ++i) {
        const int v = i * stride;
        if (slot[v] < 0) slot[v] = static_cast<int>(needed.size()), needed.push_back(v);
        for (int k = nb.begin(v); k < nb.end(v); ++k)
            if (slot[nb.items[k]] < 0)
                slot[nb.items[k]] = static_cast<int>(needed.size()), needed.push_back(nb.items[k]);
    }
    std::vector<Residual> residuals(needed.size());
    std::vector<std::uint8_t> valid(needed.size(), 0);
    std::vector<NeighbourhoodWalker> walkers;
    for (int i = 0; i < threads; ++i)
        walkers.emplace_back(mesh);
    std::vector<std::vector<int>> rings(threads);
    std::vector<std::vector<Vector6>> rows(threads);
    // The pools are large (~40 MB at 20,000 samples), so they are FillVectors, which ask for
    // huge pages: far fewer first-touch faults (a pool on 4 KB pages made a call at 416k
    // vertices 1.5x slower on our VM than vectors per vertex from the heap). Reserved for 24
    // terms a residual (a regular 2-ring has 19), so they rarely grow.
    std::vector<FillVector<Term>> pools(threads);
    for (FillVector<Term> &pool : pools)
        pool.reserve(static_cast<std::size_t>(needed.size()) / threads * 24 + 64);
    const int needed_count = static_cast<int>(needed.size());
    parallel_for(
        threads, needed_count,
        [&](int i) {
            const int u = needed[i];
            if (mesh.topology.vertex_flags[u] & skip) return;
            // The area-weighted normal, of the vertices needed only (not all n: at scan size
            // that array's allocation and pass cost more than the fits).
            const Vec3 fan = fan_area_vector(mesh, positions, u);
            const double norm = fan.norm();
            if (!(norm > 0.0)) return;
            const Vec3 normal = fan / norm;
            const int thread = thread_index();
            std::vector<int> &ring = rings[thread];
            walkers[thread].vertex_rings(u, 2, ring);
            residuals[i].pool = thread;
            valid[i] = quadric_residual(positions, u, normal, ring, rows[thread], pools[thread],
                                        residuals[i]);
        },
        64);

    // Shape the quadric misses varies smoothly from vertex to vertex, the noise does not: the
    // sample is v's residual less the mean of its 1-ring's, divided by its standard deviation
    // under pure noise, sqrt(sum of squared coefficients) x sigma.
    std::vector<double> samples(count, -1.0); // -1: no sample
    // Per thread: each vertex's summed coefficient, and the vertices touched for this sample.
    struct Coefficients {
        FillVector<double> sum; // n entries: huge pages at scan size, as the pools
        std::vector<int> touched;
    };
    std::vector<Coefficients> scratch(threads);
    parallel_for(
        threads, count,
        [&](int i) {
            const int v = i * stride;
            if (!valid[slot[v]]) return;
            Coefficients &c = scratch[thread_index()];
            if (c.sum.empty()) c.sum.assign(static_cast<std::size_t>(n), 0.0);
            auto add = [&c, &pools](const Residual &r, double scale) {
                const Term *terms = pools[r.pool].data() + r.first;
                for (int k = 0; k < r.count; ++k) {
                    const auto &[vertex, coefficient] = terms[k];
                    if (c.sum[vertex] == 0.0) c.touched.push_back(vertex);
                    c.sum[vertex] += scale * coefficient;
                }
            };
            int neighbours = 0;
            for (int k = nb.begin(v); k < nb.end(v); ++k)
                neighbours += valid[slot[nb.items[k]]];
            if (neighbours < 3) return;
            const double w = -1.0 / neighbours;
            double value = residuals[slot[v]].value;
            add(residuals[slot[v]], 1.0);
            for (int k = nb.begin(v); k < nb.end(v); ++k) {
                const int j = slot[nb.items[k]];
                if (!valid[j]) continue;
                value += w * residuals[j].value;
                add(residuals[j], w);
            }
            // A vertex whose coefficients cancel to exactly 0 may be listed twice: harmless,
            // its square is 0.
            double variance = 0.0;
            for (int vertex : c.touched) {
                variance += c.sum[vertex] * c.sum[vertex];
                c.sum[vertex] = 0.0;
            }
            c.touched.clear();
            if (variance > 0.0) samples[i] = std::abs(value) / std::sqrt(variance);
        },
        64);
    samples.erase(std::remove(samples.begin(), samples.end(), -1.0), samples.end());
    if (samples.size() < static_cast<std::size_t>(kLeastVertices)) return 0.0;
    const auto at = samples.begin() + static_cast<std::ptrdiff_t>(kQuantile * (samples.size() - 1));
    std::nth_element(samples.begin(), at, samples.end());
    return *at / kHalfNormalQuantile;
}

} // namespace mdn
