#include "solve/ordering.hpp"

#include "core/parallel.hpp"

#include <Eigen/OrderingMethods>

#include <chrono>
#include <future>
#include <system_error>

namespace mdn {

std::vector<int> minimum_degree(const SparseMatrix &M) {
    auto order = [&M] {
        Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> amd;
        Eigen::AMDOrdering<int>()(M.selfadjointView<Eigen::Lower>(), amd);
        return std::vector<int>(amd.indices().data(), amd.indices().data() + amd.indices().size());
    };
    std::future<std::vector<int>> result;
    try {
        result = std::async(std::launch::async, order);
    } catch (const std::system_error &) {
        return order(); // no thread to be had (a process at its limit): silent, but done
    }
    try {
        while (result.wait_for(std::chrono::milliseconds(20)) != std::future_status::ready)
            heartbeat();
    } catch (...) {
        result.wait(); // the worker reads M: it must end before the cancel unwinds
        throw;
    }
    return result.get(); // rethrows the worker's exception (std::bad_alloc)
}

} // namespace mdn
