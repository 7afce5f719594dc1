// The library's own threads: parallel loops on std::thread, no OpenMP runtime. Why not OpenMP:
// libgomp reads OMP_* variables and prints warnings at load time (the C contract says the
// library reads no environment and never prints), and when it cannot create a thread it kills
// the process (`libgomp: Thread creation failed`). Here a thread that cannot start is an
// exception the call survives: the loop runs on the threads that did start.
#pragma once

#include "core/array_memory.hpp"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace mdn {

// The number of threads a call may use: requested, where 0 means one per processor this
// process may run on; never more than that (more threads than processors only add per-thread
// buffers, issue #13).
int resolve_threads(int requested);

// The index of the calling thread inside a parallel loop, in [0, threads); 0 outside loops.
int thread_index();

// A set of worker threads kept for one library call, so its many loops do not each start
// threads. While a TeamScope is alive on a thread, parallel_for on that thread uses its team;
// without one, each loop starts (and joins) its own workers.
class ThreadTeam;

class TeamScope {
public:
    explicit TeamScope(int threads);
    ~TeamScope();
    TeamScope(const TeamScope &) = delete;
    TeamScope &operator=(const TeamScope &) = delete;

private:
    std::unique_ptr<ThreadTeam> team_;
    ThreadTeam *previous_;
};

// Runs block(first, last) over [0, count) split over at most threads threads (the caller is one
// of them): chunk 0 gives each thread one contiguous block (static schedule); chunk > 0 hands out
// blocks of chunk items in turn (dynamic schedule, for uneven work). The first exception thrown
// by any block is rethrown on the caller after every thread has finished; the other blocks still
// run or stop at their next check. A loop inside a loop runs on the calling thread.
void parallel_blocks(int threads, std::int64_t count, std::int64_t chunk,
                     const std::function<void(std::int64_t first, std::int64_t last)> &block);

// A heartbeat for long loops: while a PulseScope is alive on a thread, every loop that thread
// runs (parallel_for, serial or as one of the team) calls beat() every kCheckpointItems items on
// that thread, so progress reports and cancellation reach the caller during any loop, however long.
// beat() may throw (a cancel): the loop is abandoned like any loop whose body throws.
class Pulse {
public:
    virtual void beat() = 0;

protected:
    ~Pulse() = default;
};

class PulseScope {
public:
    explicit PulseScope(Pulse &pulse);
    ~PulseScope();
    PulseScope(const PulseScope &) = delete;
    PulseScope &operator=(const PulseScope &) = delete;

private:
    Pulse *previous_;
};

// Beats this thread's pulse, if any: for long serial work outside loops (a factorisation).
void heartbeat();

namespace detail {
constexpr std::int64_t kCheckpointItems = 64; // items between two checkpoints of a loop
// Beats this thread's pulse, if any; false once another block of the loop has failed (the
// rest of this block is then skipped: its result is thrown away with the loop's).
bool checkpoint();
} // namespace detail

// parallel_blocks with body(i) for every item.
template <class Index, class Body>
void parallel_for(int threads, Index count, Body &&body, std::int64_t chunk = 0) {
    parallel_blocks(threads, static_cast<std::int64_t>(count), chunk,
                    [&body](std::int64_t first, std::int64_t last) {
                        for (std::int64_t i = first; i < last; ++i) {
                            body(static_cast<Index>(i));
                            if ((i - first) % detail::kCheckpointItems ==
                                    detail::kCheckpointItems - 1 &&
                                !detail::checkpoint())
                                return;
                        }
                    });
}

// The sum of term(i) over [0, count) from zero (a value with +=): fixed blocks of 4096 items
// summed in parallel, then the block sums in order, so the result does not depend on the
// number of threads.
constexpr std::int64_t kSumBlock = 4096;
template <class T, class Term>
T parallel_sum(int threads, std::int64_t count, const T &zero, Term &&term) {
    constexpr std::int64_t kBlock = kSumBlock;
    const std::int64_t blocks = (count + kBlock - 1) / kBlock;
    std::vector<T> partial(static_cast<std::size_t>(blocks), zero);
    parallel_for(threads, blocks, [&](std::int64_t b) {
        T sum = zero;
        for (std::int64_t i = b * kBlock, end = std::min(count, i + kBlock); i < end; ++i)
            sum += term(i);
        partial[static_cast<std::size_t>(b)] = sum;
    });
    T total = zero;
    for (const T &sum : partial)
        total += sum;
    return total;
}

// m.resize(rows, cols) for a matrix that a loop fills next: a fresh allocation of kLargeBytes or
// more is first asked for huge pages (Eigen's matrices do not use UninitializedAllocator, below).
template <class Matrix, class Index> void resize_for_fill(Matrix &m, Index rows, Index cols);

// to = from, row by row in parallel: the first touch of a fresh matrix's pages runs inside a
// loop that beats (a serial copy of 40 MB is 0.25-0.4 s of page faults on a VM).
template <class Matrix> void copy_rows(int threads, const Matrix &from, Matrix &to) {
    resize_for_fill(to, from.rows(), from.cols());
    parallel_for(threads, from.rows(), [&](auto row) { to.row(row) = from.row(row); });
}

// An allocator whose resize leaves new elements of trivial types uninitialised (default-, not
// value-initialised): a large array is then first touched by the parallel loop that fills it.
// std::vector's zero fill runs on one thread, and at scan size its page faults are a fifth of
// mesh creation (issue #14). Arrays of kPooledBytes and more come from core/array_memory.hpp
// (huge pages, kept for reuse during a call).
template <class T> struct UninitializedAllocator : std::allocator<T> {
    using value_type = T;
    template <class U> struct rebind { using other = UninitializedAllocator<U>; };
    UninitializedAllocator() = default;
    template <class U> UninitializedAllocator(const UninitializedAllocator<U> &) noexcept {}
    T *allocate(std::size_t n) {
        if (n >= kPooledBytes / sizeof(T)) return static_cast<T *>(allocate_array(n * sizeof(T)));
        return std::allocator<T>::allocate(n);
    }
    void deallocate(T *memory, std::size_t n) noexcept {
        if (n >= kPooledBytes / sizeof(T))
            deallocate_array(memory, n * sizeof(T));
        else
            std::allocator<T>::deallocate(memory, n);
    }
    template <class U> void construct(U *at) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void *>(at)) U;
    }
    template <class U, class... Args> void construct(U *at, Args &&...args) {
        ::new (static_cast<void *>(at)) U(std::forward<Args>(args)...);
    }
};

// A vector for large arrays that a parallel loop fills after resize (UninitializedAllocator).
template <class T> using FillVector = std::vector<T, UninitializedAllocator<T>>;

template <class Matrix, class Index> void resize_for_fill(Matrix &m, Index rows, Index cols) {
    const void *before = m.data();
    m.resize(rows, cols);
    const std::size_t bytes = sizeof(*m.data()) * static_cast<std::size_t>(m.size());
    if (m.data() != before && bytes >= kLargeBytes) prefer_huge_pages(m.data(), bytes);
}

// Runs body(begin, end) over [0, count) in chunks of about chunk_size items (body parallelises
// each chunk itself); between chunks calls between_chunks(done_fraction) on the calling thread
// (for progress and cancellation).
template <class Body, class Between>
void for_chunks(int count, int chunk_size, Body &&body, Between &&between_chunks) {
    for (int begin = 0; begin < count; begin += chunk_size) {
        const int end = begin + chunk_size < count ? begin + chunk_size : count;
        body(begin, end);
        between_chunks(static_cast<double>(end) / count);
    }
}

} // namespace mdn
