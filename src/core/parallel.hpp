// OpenMP helpers that also compile without OpenMP.
#pragma once

#ifdef _OPENMP
#include <omp.h>
#endif

#include <exception>
#include <mutex>

namespace mdn {

// The number of threads a parallel region of a call may use: the "threads" parameter, where
// 0 means what the OpenMP runtime offers.
inline int resolve_threads(int requested) {
#ifdef _OPENMP
    return requested > 0 ? requested : omp_get_max_threads();
#else
    (void)requested;
    return 1;
#endif
}

// The index of the calling thread inside a parallel region (0 outside, or without OpenMP).
inline int thread_index() {
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}

// An exception must not leave an OpenMP region (that terminates the process). Loop bodies that
// can throw (they allocate, or reach a fault point) run through run(); the first exception is
// kept and rethrown on the calling thread by rethrow(), after the region.
class ExceptionCollector {
public:
    template <class Body> void run(Body &&body) noexcept {
        try {
            body();
        } catch (...) {
            std::lock_guard<std::mutex> lock(mutex_);
            if (!first_) first_ = std::current_exception();
        }
    }
    void rethrow() {
        if (first_) std::rethrow_exception(first_);
    }

private:
    std::mutex mutex_;
    std::exception_ptr first_;
};

// Runs body(begin, end) over [0, count) in chunks of about chunk_size items, with each chunk's
// items split over threads by body's own "omp parallel for"; between chunks calls
// between_chunks(done_fraction) on the calling thread (for progress and cancellation).
template <class Body, class Between>
void for_chunks(int count, int chunk_size, Body &&body, Between &&between_chunks) {
    for (int begin = 0; begin < count; begin += chunk_size) {
        const int end = begin + chunk_size < count ? begin + chunk_size : count;
        body(begin, end);
        between_chunks(static_cast<double>(end) / count);
    }
}

} // namespace mdn
