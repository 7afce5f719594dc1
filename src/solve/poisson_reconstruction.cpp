#include "solve/poisson_reconstruction.hpp"

namespace mdn {

PoissonReconstruction::PoissonReconstruction(const Mesh &mesh,
                                             const std::vector<std::uint8_t> &fixed,
                                             const Points &fixed_positions,
                                             double barycenter_weight,
                                             PoissonFormulation formulation,
                                             const SolverSettings &solver)
    : mesh_(mesh), free_index_(mesh.vertex_count(), -1), fixed_index_(mesh.vertex_count(), -1),
      weight_(barycenter_weight), formulation_(formulation), solver_(solver) {
    int free_count = 0, fixed_count = 0;
    for (int v = 0; v < mesh.vertex_count(); ++v)
        (fixed[v] ? fixed_index_[v] = fixed_count++ : free_index_[v] = free_count++);
    fixed_positions_.resize(fixed_count, 3);
    for (int v = 0; v < mesh.vertex_count(); ++v)
        if (fixed_index_[v] >= 0) fixed_positions_.row(fixed_index_[v]) = fixed_positions.row(v);
}

void PoissonReconstruction::set_domain(const FaceGradients &domain) {
    const int n = mesh_.vertex_count(), m = mesh_.triangle_count();
    const int free_count = n - static_cast<int>(fixed_positions_.rows());
    std::vector<Eigen::Triplet<double, int>> kf, kb, cf, cb;
    kf.reserve(9 * static_cast<std::size_t>(m));
    cf.reserve(3 * static_cast<std::size_t>(m));
    for (int t = 0; t < m; ++t) {
        const Triangle &tri = mesh_.triangles[t];
        for (int b = 0; b < 3; ++b) {
            const int free = free_index_[tri[b]], fixed = fixed_index_[tri[b]];
            for (int a = 0; a < 3; ++a) {
                const double k = domain.areas[t] * domain.gradients[t][a].dot(domain.gradients[t][b]);
                free >= 0 ? kf.emplace_back(tri[a], free, k) : kb.emplace_back(tri[a], fixed, k);
            }
            free >= 0 ? cf.emplace_back(t, free, weight_ / 3.0) : cb.emplace_back(t, fixed, weight_ / 3.0);
        }
    }
    SparseMatrix KF(n, free_count), CF(m, free_count);
    KF.setFromTriplets(kf.begin(), kf.end());
    CF.setFromTriplets(cf.begin(), cf.end());
    KB_.resize(n, fixed_positions_.rows());
    KB_.setFromTriplets(kb.begin(), kb.end());
    CB_.resize(m, fixed_positions_.rows());
    CB_.setFromTriplets(cb.begin(), cb.end());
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
    if (!(anchor_weight_ > 0.0)) anchor_weight_ = 1e-10; // K and C both vanish: all corners coincide
    normal.diagonal().array() += anchor_weight_;
    solver_.set_matrix(std::move(normal));
}

void PoissonReconstruction::solve(const Points &divergence, const std::vector<Vec3> &targets,
                                  const Points &anchor, Points &out) const {
    const int n = mesh_.vertex_count(), m = mesh_.triangle_count();
    out.resize(n, 3);
    for (int v = 0; v < n; ++v)
        if (fixed_index_[v] >= 0) out.row(v) = fixed_positions_.row(fixed_index_[v]);
    if (left_.rows() == 0) return;
    Eigen::MatrixXd c(m, 3);
    for (int t = 0; t < m; ++t) c.row(t) = weight_ * targets[t].transpose();
    Eigen::MatrixXd rhs = left_ * (Eigen::MatrixXd(divergence) - KB_ * fixed_positions_);
    rhs += CFt_ * (c - CB_ * fixed_positions_);
    for (int v = 0; v < n; ++v)
        if (free_index_[v] >= 0) rhs.row(free_index_[v]) += anchor_weight_ * anchor.row(v);
    Eigen::MatrixXd guess(rhs.rows(), 3);
    for (int v = 0; v < n; ++v)
        if (free_index_[v] >= 0) guess.row(free_index_[v]) = anchor.row(v);
    const Eigen::MatrixXd x = solver_.solve(rhs, guess);
    for (int v = 0; v < n; ++v)
        if (free_index_[v] >= 0) out.row(v) = x.row(free_index_[v]);
}

} // namespace mdn
