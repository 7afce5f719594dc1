#include "solve/poisson_reconstruction.hpp"

#include "core/parallel.hpp"

#include <algorithm>

namespace mdn {

namespace {

// Sets pattern to the square pattern whose column j holds the sorted rows of columns' list j
// (values left unset; their first touch is the assembly's, on huge pages at scan size).
void compress_pattern(const Adjacency &columns, int threads, SparseMatrix &pattern) {
    const int size = static_cast<int>(columns.offsets.size()) - 1;
    pattern.resize(size, size);
    pattern.resizeNonZeros(columns.offsets[size]);
    const std::size_t entries = columns.items.size();
    prefer_huge_pages(pattern.innerIndexPtr(), entries * sizeof(int));
    prefer_huge_pages(pattern.valuePtr(), entries * sizeof(double));
    std::copy(columns.offsets.begin(), columns.offsets.end(), pattern.outerIndexPtr());
    // The lists lie one after another as the pattern's rows do: one copy, in parallel blocks.
    parallel_blocks(threads, static_cast<std::int64_t>(entries), std::int64_t{1} << 16,
                    [&](std::int64_t first, std::int64_t last) {
                        std::copy(columns.items.begin() + first, columns.items.begin() + last,
                                  pattern.innerIndexPtr() + first);
                    });
}

// The Galerkin form's condition number grows like n, not n^2: Auto gives it conjugate gradients
// at every size (spd_solver.hpp), least squares keeps the factorisation up to kDirectLimit.
SolverSettings for_formulation(SolverSettings settings, PoissonFormulation formulation) {
    if (formulation == PoissonFormulation::Galerkin) settings.auto_direct_limit = 0;
    return settings;
}

} // namespace

PoissonReconstruction::PoissonReconstruction(
    const Mesh &mesh, const std::vector<std::uint8_t> &fixed, const Points &fixed_positions,
    double barycenter_weight, PoissonFormulation formulation, const SolverSettings &solver)
    : mesh_(mesh), free_index_(mesh.vertex_count(), -1), fixed_index_(mesh.vertex_count(), -1),
      weight_(barycenter_weight), formulation_(formulation), threads_(solver.threads),
      solver_(for_formulation(solver, formulation)) {
    const int n = mesh.vertex_count();
    int fixed_count = 0;
    for (int v = 0; v < n; ++v) {
        if (fixed[v]) {
            fixed_index_[v] = fixed_count++;
        } else {
            free_index_[v] = static_cast<int>(free_vertex_.size());
            free_vertex_.push_back(v);
        }
    }
    fixed_positions_.resize(fixed_count, 3);
    for (int v = 0; v < n; ++v)
        if (fixed_index_[v] >= 0) fixed_positions_.row(fixed_index_[v]) = fixed_positions.row(v);

    // K's pattern: column v holds the corners of the triangles around v (v among them), that is
    // v and its neighbours (sorted already: v goes in its place), none for an isolated vertex.
    const Adjacency &vn = mesh.topology.vertex_neighbours;
    heartbeat(); // the index arrays are serial allocations: 0.1 s
    Adjacency columns;
    pack_lists(
        threads_, n,
        [&](int v, std::vector<int> &rows) {
            const int *first = vn.items.data() + vn.begin(v), *last = vn.items.data() + vn.end(v);
            if (first == last) return; // isolated
            const int *place = std::lower_bound(first, last, v);
            rows.insert(rows.end(), first, place);
            rows.push_back(v);
            rows.insert(rows.end(), place, last);
        },
        columns);
    compress_pattern(columns, threads_, stiffness_);

    // The normal matrix's pattern: the free rows each column's sums reach, and the diagonal.
    const int unknowns = static_cast<int>(free_vertex_.size());
    std::vector<std::vector<int>> marks(static_cast<std::size_t>(resolve_threads(threads_)));
    pack_lists(
        threads_, unknowns,
        [&](int j, std::vector<int> &rows) {
            std::vector<int> &mark = marks[thread_index()];
            if (mark.empty()) mark.assign(static_cast<std::size_t>(n), -1);
            const std::size_t first = rows.size();
            normal_column_rows(j, mark, rows);
            std::sort(rows.begin() + first, rows.end());
        },
        columns);
    compress_pattern(columns, threads_, normal_);
}

void PoissonReconstruction::normal_column_rows(int j, std::vector<int> &mark,
                                               std::vector<int> &rows) const {
    const int vj = free_vertex_[j];
    const int *outer = stiffness_.outerIndexPtr(), *inner = stiffness_.innerIndexPtr();
    auto add = [&](int u) {
        if (free_index_[u] >= 0 && mark[u] != j) mark[u] = j, rows.push_back(free_index_[u]);
    };
    add(vj);
    // Least squares: N(u, vj) = sum_r K(r, u) K(r, vj), r over column vj, u over column r (the
    // 2-ring); Galerkin: K(u, vj) itself. The barycenter term reaches the same triangles' corners.
    for (int s = outer[vj]; s < outer[vj + 1]; ++s) {
        const int r = inner[s];
        if (formulation_ == PoissonFormulation::Galerkin)
            add(r);
        else
            for (int q = outer[r]; q < outer[r + 1]; ++q)
                add(inner[q]);
    }
}

void PoissonReconstruction::set_domain(const FaceGradients &domain) {
    const int n = mesh_.vertex_count();
    const int unknowns = static_cast<int>(free_vertex_.size());
    const Adjacency &vf = mesh_.topology.vertex_faces;
    const int *outer = stiffness_.outerIndexPtr(), *inner = stiffness_.innerIndexPtr();
    // Column v of K: sum_t S(t) grad phi_a . grad phi_v over the triangles t around v.
    double *k = stiffness_.valuePtr();
    parallel_for(threads_, n, [&](int v) {
        const int first = outer[v], last = outer[v + 1];
        std::fill(k + first, k + last, 0.0);
        for (int s = vf.begin(v); s < vf.end(v); ++s) {
            const int t = vf.items[s];
            const Triangle &tri = mesh_.triangles[t];
            const int corner = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
            for (int a = 0; a < 3; ++a) {
                // The entry's slot in the short sorted column: a count, not a binary search
                // (whose branches the predictor misses).
                int at = first;
                for (int e = first; e < last; ++e)
                    at += inner[e] < tri[a];
                k[at] += domain.areas[t] *
                         domain.gradients[t].col(a).dot(domain.gradients[t].col(corner));
            }
        }
    });
    if (unknowns == 0) return;

    // Column j of the normal matrix, summed into a per-thread array over the vertices.
    const double barycenter = weight_ / 3.0, barycenter2 = barycenter * barycenter;
    const int *normal_outer = normal_.outerIndexPtr(), *normal_inner = normal_.innerIndexPtr();
    double *normal = normal_.valuePtr();
    // Per thread, kept between calls (zero between columns: the gather below clears what a
    // column summed): fresh ones every round cost their page faults and fragment the heap.
    column_sums_.resize(static_cast<std::size_t>(resolve_threads(threads_)));
    parallel_for(threads_, unknowns, [&](int j) {
        FillVector<double> &sum = column_sums_[thread_index()];
        if (sum.empty()) sum.assign(static_cast<std::size_t>(n), 0.0);
        const int vj = free_vertex_[j];
        // Only free rows are summed: they are the pattern, which the gather clears again.
        for (int s = outer[vj]; s < outer[vj + 1]; ++s) {
            const int r = inner[s];
            if (formulation_ == PoissonFormulation::Galerkin) {
                if (free_index_[r] >= 0) sum[r] += k[s];
            } else {
                for (int q = outer[r]; q < outer[r + 1]; ++q)
                    if (free_index_[inner[q]] >= 0) sum[inner[q]] += k[q] * k[s];
            }
        }
        for (int s = vf.begin(vj); s < vf.end(vj); ++s)
            for (int u : mesh_.triangles[vf.items[s]])
                if (free_index_[u] >= 0) sum[u] += barycenter2;
        for (int e = normal_outer[j]; e < normal_outer[j + 1]; ++e) {
            double &entry = sum[free_vertex_[normal_inner[e]]];
            normal[e] = entry;
            entry = 0.0;
        }
    });
    // The anchor: 1e-10 x the mean diagonal, summed in order (the same for any thread count).
    double trace = 0.0;
    for (int j = 0; j < unknowns; ++j)
        trace += normal_.coeff(j, j);
    anchor_weight_ = 1e-10 * trace / unknowns;
    if (!(anchor_weight_ > 0.0))
        anchor_weight_ = 1e-10; // K and C both vanish: all corners coincide
    normal_.diagonal().array() += anchor_weight_;
    solver_.set_matrix(normal_);
}

void PoissonReconstruction::solve(const Points &divergence, const Vec3Array &targets,
                                  const Points &anchor, Points &out,
                                  const SpdSolver::IterationReport &report) {
    const int n = mesh_.vertex_count(), m = mesh_.triangle_count();
    const int unknowns = static_cast<int>(free_vertex_.size());
    // Every write to the fresh n x 3 result runs in parallel loops (with their heartbeat): a
    // serial pass over it page-faulted for 0.25 s at 1.66M vertices without a progress report.
    resize_for_fill(out, n, 3);
    parallel_for(threads_, n, [&](int v) {
        if (fixed_index_[v] >= 0) out.row(v) = fixed_positions_.row(fixed_index_[v]);
    });
    if (unknowns == 0) return;
    const int *outer = stiffness_.outerIndexPtr(), *inner = stiffness_.innerIndexPtr();
    const double *k = stiffness_.valuePtr();
    const double barycenter = weight_ / 3.0;
    // The residuals the fixed vertices leave: d - K_B x_B per vertex, c - C_B x_B per face.
    Points &vertex_residual = vertex_residual_, &face_residual = face_residual_;
    resize_for_fill(vertex_residual, n, 3);
    resize_for_fill(face_residual, m, 3);
    parallel_for(threads_, n, [&](int r) {
        Eigen::RowVector3d d = divergence.row(r);
        for (int s = outer[r]; s < outer[r + 1]; ++s)
            if (fixed_index_[inner[s]] >= 0)
                d -= k[s] * fixed_positions_.row(fixed_index_[inner[s]]);
        vertex_residual.row(r) = d;
    });
    parallel_for(threads_, m, [&](int t) {
        Eigen::RowVector3d c = weight_ * targets[t].transpose();
        for (int v : mesh_.triangles[t])
            if (fixed_index_[v] >= 0) c -= barycenter * fixed_positions_.row(fixed_index_[v]);
        face_residual.row(t) = c;
    });
    const Adjacency &vf = mesh_.topology.vertex_faces;
    Eigen::MatrixXd &rhs = rhs_, &x = unknowns_; // x starts from the anchor (the guess)
    resize_for_fill(rhs, unknowns, 3);
    resize_for_fill(x, unknowns, 3);
    parallel_for(threads_, unknowns, [&](int j) {
        const int vj = free_vertex_[j];
        Eigen::RowVector3d b = Eigen::RowVector3d::Zero();
        if (formulation_ == PoissonFormulation::Galerkin)
            b = vertex_residual.row(vj);
        else
            for (int s = outer[vj]; s < outer[vj + 1]; ++s)
                b += k[s] * vertex_residual.row(inner[s]);
        for (int s = vf.begin(vj); s < vf.end(vj); ++s)
            b += barycenter * face_residual.row(vf.items[s]);
        rhs.row(j) = b + anchor_weight_ * anchor.row(vj);
        x.row(j) = anchor.row(vj);
    });
    solver_.solve(rhs, x, report);
    parallel_for(threads_, unknowns, [&](int j) { out.row(free_vertex_[j]) = x.row(j); });
}

void PoissonReconstruction::release_buffers() {
    Points().swap(vertex_residual_);
    Points().swap(face_residual_);
    Eigen::MatrixXd().swap(rhs_);
    Eigen::MatrixXd().swap(unknowns_);
    std::vector<FillVector<double>>().swap(column_sums_);
    solver_.release_buffers();
}

} // namespace mdn
