#include "solve/poisson_reconstruction.hpp"

#include <algorithm>

namespace mdn {

PoissonReconstruction::PoissonReconstruction(
    const Mesh &mesh, const std::vector<std::uint8_t> &fixed, const Points &fixed_positions,
    double barycenter_weight, PoissonFormulation formulation, const SolverSettings &solver)
    : mesh_(mesh), free_index_(mesh.vertex_count(), -1), fixed_index_(mesh.vertex_count(), -1),
      weight_(barycenter_weight), formulation_(formulation), solver_(solver) {
    int free_count = 0, fixed_count = 0;
    for (int v = 0; v < mesh.vertex_count(); ++v)
        (fixed[v] ? fixed_index_[v] = fixed_count++ : free_index_[v] = free_count++);
    fixed_positions_.resize(fixed_count, 3);
    for (int v = 0; v < mesh.vertex_count(); ++v)
        if (fixed_index_[v] >= 0) fixed_positions_.row(fixed_index_[v]) = fixed_positions.row(v);
}

namespace {

// Column-by-column assembly of compressed sparse matrices, straight into their arrays: the
// triplet lists setFromTriplets needs would cost 16 bytes per entry on top.
class ColumnAssembler {
public:
    ColumnAssembler(int rows, std::size_t nonzeros) : rows_(rows) {
        outer_.push_back(0);
        inner_.reserve(nonzeros);
        values_.reserve(nonzeros);
    }
    // Appends the next column; entries sorted by row, duplicates summed.
    void add_column(std::vector<std::pair<int, double>> &entries) {
        std::sort(entries.begin(), entries.end(),
                  [](const auto &a, const auto &b) { return a.first < b.first; });
        for (std::size_t e = 0; e < entries.size(); ++e) {
            if (e > 0 && entries[e].first == entries[e - 1].first)
                values_.back() += entries[e].second;
            else
                inner_.push_back(entries[e].first), values_.push_back(entries[e].second);
        }
        outer_.push_back(static_cast<int>(inner_.size()));
    }
    SparseMatrix finish() const {
        const int columns = static_cast<int>(outer_.size()) - 1;
        return Eigen::Map<const SparseMatrix>(rows_, columns, static_cast<int>(inner_.size()),
                                              outer_.data(), inner_.data(), values_.data());
    }

private:
    int rows_;
    std::vector<int> outer_, inner_;
    std::vector<double> values_;
};

} // namespace

void PoissonReconstruction::set_domain(const FaceGradients &domain) {
    const int n = mesh_.vertex_count(), m = mesh_.triangle_count();
    const int free_count = n - static_cast<int>(fixed_positions_.rows());
    const Adjacency &vf = mesh_.topology.vertex_faces;
    const std::size_t corners = 3 * static_cast<std::size_t>(m);
    // Column v of K holds sum_t S(t) grad phi_a . grad phi_v over the triangles t around v;
    // column v of C holds beta / 3 in the rows of those triangles. Free vertices' columns go to
    // K_F and C_F, fixed ones' to K_B and C_B, both in increasing vertex order as numbered.
    ColumnAssembler kf(n, 3 * corners), kb(n, 0), cf(m, corners), cb(m, 0);
    std::vector<std::pair<int, double>> k_column, c_column;
    for (int v = 0; v < n; ++v) {
        k_column.clear();
        c_column.clear();
        for (int s = vf.begin(v); s < vf.end(v); ++s) {
            const int t = vf.items[s];
            const Triangle &tri = mesh_.triangles[t];
            const int corner = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
            for (int a = 0; a < 3; ++a)
                k_column.emplace_back(tri[a], domain.areas[t] * domain.gradients[t][a].dot(
                                                                    domain.gradients[t][corner]));
            c_column.emplace_back(t, weight_ / 3.0);
        }
        (free_index_[v] >= 0 ? kf : kb).add_column(k_column);
        (free_index_[v] >= 0 ? cf : cb).add_column(c_column);
    }
    const SparseMatrix KF = kf.finish(), CF = cf.finish();
    KB_ = kb.finish();
    CB_ = cb.finish();
    CFt_ = CF.transpose();
    if (formulation_ == PoissonFormulation::LeastSquares) {
        left_ = KF.transpose();
    } else { // the free rows of K x = d
        std::vector<Eigen::Triplet<double, int>> rows;
        for (int v = 0; v < n; ++v)
            if (free_index_[v] >= 0) rows.emplace_back(free_index_[v], v, 1.0);
        left_.resize(free_count, n);
        left_.setFromTriplets(rows.begin(), rows.end());
    }
    if (free_count == 0) return;
    SparseMatrix normal = left_ * KF + CFt_ * CF;
    anchor_weight_ = 1e-10 * normal.diagonal().mean();
    if (!(anchor_weight_ > 0.0))
        anchor_weight_ = 1e-10; // K and C both vanish: all corners coincide
    normal.diagonal().array() += anchor_weight_;
    solver_.set_matrix(std::move(normal));
}

void PoissonReconstruction::solve(const Points &divergence, const std::vector<Vec3> &targets,
                                  const Points &anchor, Points &out,
                                  const SpdSolver::IterationReport &report) const {
    const int n = mesh_.vertex_count(), m = mesh_.triangle_count();
    out.resize(n, 3);
    for (int v = 0; v < n; ++v)
        if (fixed_index_[v] >= 0) out.row(v) = fixed_positions_.row(fixed_index_[v]);
    if (left_.rows() == 0) return;
    Eigen::MatrixXd c(m, 3);
    for (int t = 0; t < m; ++t)
        c.row(t) = weight_ * targets[t].transpose();
    Eigen::MatrixXd rhs = left_ * (Eigen::MatrixXd(divergence) - KB_ * fixed_positions_);
    rhs += CFt_ * (c - CB_ * fixed_positions_);
    for (int v = 0; v < n; ++v)
        if (free_index_[v] >= 0) rhs.row(free_index_[v]) += anchor_weight_ * anchor.row(v);
    Eigen::MatrixXd guess(rhs.rows(), 3);
    for (int v = 0; v < n; ++v)
        if (free_index_[v] >= 0) guess.row(free_index_[v]) = anchor.row(v);
    const Eigen::MatrixXd x = solver_.solve(rhs, guess, report);
    for (int v = 0; v < n; ++v)
        if (free_index_[v] >= 0) out.row(v) = x.row(free_index_[v]);
}

} // namespace mdn
