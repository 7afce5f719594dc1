#include "solve/ordering.hpp"

#include "core/parallel.hpp"

#include <Eigen/OrderingMethods>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>

namespace mdn {
namespace {

Permutation amd_order(const SparseMatrix &M) {
    Permutation amd;
    Eigen::AMDOrdering<int>()(M.selfadjointView<Eigen::Lower>(), amd);
    return amd;
}

// The workers still running, waited for when the library unloads (or the process exits), so
// that a worker left behind by a cancel never outlives the code it runs. Not on Windows: there
// ExitProcess ends the other threads before the DLL's destructors run, so a wait for a worker
// that ended part way would never return.
class Workers {
public:
    void started() {
        const std::lock_guard<std::mutex> lock(mutex_);
        ++running_;
    }
    void finished() {
        // Notified under the lock: once it is released the destructor may run and end idle_.
        const std::lock_guard<std::mutex> lock(mutex_);
        --running_;
        idle_.notify_all();
    }
    ~Workers() {
#ifndef _WIN32
        std::unique_lock<std::mutex> lock(mutex_);
        idle_.wait(lock, [this] { return running_ == 0; });
#endif
    }

private:
    std::mutex mutex_;
    std::condition_variable idle_;
    int running_ = 0;
};

Workers &workers() {
    static Workers instance; // constructed before the first worker, so destroyed after the last
    return instance;
}

// One ordering: the worker's own copy of the matrix (a cancelled caller returns at once and
// frees its own), and the result handed over under the mutex.
struct Job {
    explicit Job(const SparseMatrix &M) : matrix(M) {}
    const SparseMatrix matrix;
    std::mutex mutex;
    std::condition_variable ready;
    bool done = false;
    Permutation order;
    std::exception_ptr error;
};

} // namespace

Permutation minimum_degree(const SparseMatrix &M) {
    auto job = std::make_shared<Job>(M);
    Workers &running = workers();
    running.started();
    try {
        std::thread([job, &running]() mutable {
            Permutation order;
            std::exception_ptr error;
            try {
                order = amd_order(job->matrix);
            } catch (...) {
                error = std::current_exception(); // std::bad_alloc
            }
            {
                const std::lock_guard<std::mutex> lock(job->mutex);
                job->order = std::move(order);
                job->error = error;
                job->done = true;
                job->ready.notify_all();
            }
            job.reset(); // the last use of the job: a cancelled caller has let go of it already
            running.finished();
        }).detach();
    } catch (const std::system_error &) {
        running.finished();
        return amd_order(M); // no thread to be had (a process at its limit): silent, but done
    }
    std::unique_lock<std::mutex> lock(job->mutex);
    while (!job->ready.wait_for(lock, std::chrono::milliseconds(20), [&] { return job->done; })) {
        lock.unlock();
        heartbeat(); // a cancel throws here: the worker finishes on its copy, alone
        lock.lock();
    }
    if (job->error) std::rethrow_exception(job->error);
    return std::move(job->order);
}

} // namespace mdn
