#include "solve/ordering.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>

#include <Eigen/OrderingMethods>

namespace mdn {
namespace {

constexpr int kLeaf = 32768;                 // pieces this small are ordered by AMD
constexpr std::int64_t kBeatEvery = 1 << 16; // edge visits between two beats of the pulse

// The graph of M: for each row its other nonzero rows, both directions, from the lower triangle.
struct Graph {
    std::vector<int> offsets, adjacent;
};

Graph graph_of(const SparseMatrix &M) {
    const int n = static_cast<int>(M.rows());
    const int *outer = M.outerIndexPtr(), *inner = M.innerIndexPtr();
    const int *nonzeros = M.innerNonZeroPtr(); // null when compressed
    auto end = [&](int j) { return nonzeros ? outer[j] + nonzeros[j] : outer[j + 1]; };
    Graph g;
    g.offsets.assign(static_cast<std::size_t>(n) + 1, 0);
    for (int j = 0; j < n; ++j)
        for (int p = outer[j]; p < end(j); ++p)
            if (inner[p] > j) ++g.offsets[inner[p] + 1], ++g.offsets[j + 1];
    std::partial_sum(g.offsets.begin(), g.offsets.end(), g.offsets.begin());
    heartbeat();
    g.adjacent.resize(static_cast<std::size_t>(g.offsets[n]));
    std::vector<int> cursor(g.offsets.begin(), g.offsets.end() - 1);
    for (int j = 0; j < n; ++j)
        for (int p = outer[j]; p < end(j); ++p)
            if (inner[p] > j) {
                g.adjacent[cursor[inner[p]]++] = j;
                g.adjacent[cursor[j]++] = inner[p];
            }
    heartbeat();
    return g;
}

class Dissection {
public:
    explicit Dissection(const Graph &g)
        : g_(g), n_(static_cast<int>(g.offsets.size()) - 1), nodes_(n_), piece_(n_, -1),
          seen_(n_, -1), level_(n_), local_(n_) {
        std::iota(nodes_.begin(), nodes_.end(), 0);
    }

    // Orders the whole graph; the result is nodes_ (new -> old).
    std::vector<int> run() {
        // Depth first over pieces, each a range of nodes_ that it rearranges as [A | B | S].
        std::vector<std::pair<int, int>> pending{{0, n_}};
        while (!pending.empty()) {
            const auto [begin, end] = pending.back();
            pending.pop_back();
            heartbeat();
            split(begin, end, pending);
        }
        return std::move(nodes_);
    }

private:
    // Breadth-first search inside the current piece from root: the reached nodes in queue_
    // by level, levels_[l] the start of level l in it (and one past the last).
    void search(int root) {
        ++search_;
        queue_.clear();
        queue_.push_back(root);
        seen_[root] = search_;
        level_[root] = 0;
        for (std::size_t head = 0; head < queue_.size(); ++head) {
            const int v = queue_[head];
            for (int p = g_.offsets[v]; p < g_.offsets[v + 1]; ++p) {
                const int u = g_.adjacent[p];
                if (piece_[u] != stamp_ || seen_[u] == search_) continue;
                seen_[u] = search_;
                level_[u] = level_[v] + 1;
                queue_.push_back(u);
            }
            visits_ += g_.offsets[v + 1] - g_.offsets[v];
            if (visits_ >= kBeatEvery) {
                visits_ = 0;
                heartbeat();
            }
        }
        levels_.clear();
        for (std::size_t i = 0; i < queue_.size(); ++i)
            if (i == 0 || level_[queue_[i]] != level_[queue_[i - 1]])
                levels_.push_back(static_cast<int>(i));
        levels_.push_back(static_cast<int>(queue_.size()));
    }

    int levels() const { return static_cast<int>(levels_.size()) - 1; }
    int degree(int v) const { return g_.offsets[v + 1] - g_.offsets[v]; }

    void split(int begin, int end, std::vector<std::pair<int, int>> &pending) {
        const int size = end - begin;
        if (size <= kLeaf) {
            leaf(begin, end);
            return;
        }
        ++stamp_;
        for (int i = begin; i < end; ++i)
            piece_[nodes_[i]] = stamp_;
        std::vector<std::uint8_t> &side = side_; // per node of the range: 0 A, 1 B, 2 separator
        side.assign(static_cast<std::size_t>(size), 1);
        search(nodes_[begin]);
        if (static_cast<int>(queue_.size()) < size) {
            // Not connected: the component reached is one side, the rest the other.
            for (int i = begin; i < end; ++i)
                side[i - begin] = seen_[nodes_[i]] == search_ ? 0 : 1;
        } else {
            // A pseudo-peripheral root (George and Liu): restart from the last level's node of
            // least degree while the search gets deeper.
            for (int attempt = 0; attempt < 2; ++attempt) {
                const int depth = levels();
                int best = queue_[levels_[depth - 1]];
                for (int i = levels_[depth - 1]; i < levels_[depth]; ++i)
                    if (degree(queue_[i]) < degree(best)) best = queue_[i];
                search(best);
                if (levels() <= depth) break;
            }
            const int depth = levels();
            if (depth < 3) {
                leaf(begin, end); // no separator smaller than the piece
                return;
            }
            // The smallest level among those that leave each side at least a third of the
            // piece (cross-sections of a limb or a neck, not of the torso), inside
            // [1, depth - 2] so that both sides keep nodes; the middle one if none does.
            int middle = 1;
            while (middle < depth - 2 && levels_[middle + 1] < size / 2)
                ++middle;
            for (int l = 1; l <= depth - 2; ++l) {
                const int width = levels_[l + 1] - levels_[l];
                if (levels_[l] >= size / 3 && size - levels_[l + 1] >= size / 3 &&
                    width < levels_[middle + 1] - levels_[middle])
                    middle = l;
            }
            for (int i = begin; i < end; ++i) {
                const int v = nodes_[i], l = level_[v];
                side[i - begin] = l > middle ? 1 : 0;
                if (l != middle) continue;
                for (int p = g_.offsets[v]; p < g_.offsets[v + 1]; ++p) {
                    const int u = g_.adjacent[p];
                    if (piece_[u] == stamp_ && level_[u] == middle + 1) {
                        side[i - begin] = 2;
                        break;
                    }
                }
            }
        }
        // Stable: the sides keep the order they had (deterministic, and locality-ordered).
        scratch_.clear();
        int counts[3] = {0, 0, 0};
        for (int s = 0; s < 3; ++s)
            for (int i = begin; i < end; ++i)
                if (side[i - begin] == s) scratch_.push_back(nodes_[i]), ++counts[s];
        std::copy(scratch_.begin(), scratch_.end(), nodes_.begin() + begin);
        if (counts[0] > 0) pending.emplace_back(begin, begin + counts[0]);
        if (counts[1] > 0) pending.emplace_back(begin + counts[0], begin + counts[0] + counts[1]);
    }

    // AMD on the piece's own graph.
    void leaf(int begin, int end) {
        const int size = end - begin;
        if (size <= 2) return;
        for (int i = begin; i < end; ++i) {
            local_[nodes_[i]] = i - begin;
            piece_[nodes_[i]] = kInLeaf;
        }
        entries_.clear();
        for (int i = begin; i < end; ++i) {
            const int v = nodes_[i];
            entries_.emplace_back(i - begin, i - begin, 1.0);
            for (int p = g_.offsets[v]; p < g_.offsets[v + 1]; ++p) {
                const int u = g_.adjacent[p];
                if (piece_[u] == kInLeaf) entries_.emplace_back(local_[u], i - begin, 1.0);
            }
        }
        for (int i = begin; i < end; ++i)
            piece_[nodes_[i]] = kDone;
        SparseMatrix sub(size, size);
        sub.setFromTriplets(entries_.begin(), entries_.end());
        Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> amd;
        Eigen::AMDOrdering<int>()(sub, amd);
        scratch_.assign(nodes_.begin() + begin, nodes_.begin() + end);
        for (int k = 0; k < size; ++k)
            nodes_[begin + k] = scratch_[amd.indices()[k]];
        visits_ += static_cast<std::int64_t>(entries_.size()) * 8; // AMD's work, roughly
        if (visits_ >= kBeatEvery) {
            visits_ = 0;
            heartbeat();
        }
    }

    const Graph &g_;
    int n_;
    std::vector<int> nodes_, piece_, seen_, level_, local_, queue_, levels_, scratch_;
    std::vector<std::uint8_t> side_;
    std::vector<Eigen::Triplet<double, int>> entries_;
    static constexpr int kInLeaf = -2, kDone = -1; // piece_ values besides the stamps
    int stamp_ = 0, search_ = 0;
    std::int64_t visits_ = 0;
};

} // namespace

std::vector<int> minimum_degree(const SparseMatrix &M) {
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> amd;
    Eigen::AMDOrdering<int>()(M.selfadjointView<Eigen::Lower>(), amd);
    return {amd.indices().data(), amd.indices().data() + amd.indices().size()};
}

std::vector<int> nested_dissection(const SparseMatrix &M) { return Dissection(graph_of(M)).run(); }

} // namespace mdn
