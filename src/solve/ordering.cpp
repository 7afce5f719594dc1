#include "solve/ordering.hpp"

#include "solve/eigen_amd.hpp"

namespace mdn {

std::vector<int> minimum_degree(const SparseMatrix &M) {
    // As Eigen::AMDOrdering does for a selfadjoint view: the full pattern, then AMD.
    SparseMatrix C;
    C = M.selfadjointView<Eigen::Lower>();
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> amd;
    eigen_amd::minimum_degree_ordering(C, amd);
    return {amd.indices().data(), amd.indices().data() + amd.indices().size()};
}

} // namespace mdn
