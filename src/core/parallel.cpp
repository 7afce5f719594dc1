#include "core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#ifdef __linux__
#include <sched.h>
#endif

namespace mdn {
namespace {

thread_local ThreadTeam *t_team = nullptr; // the team of the TeamScope alive on this thread
thread_local int t_index = 0;
thread_local bool t_inside = false;    // running a block of a parallel loop
thread_local Pulse *t_pulse = nullptr; // the pulse of the PulseScope alive on this thread
thread_local const std::atomic<bool> *t_failed = nullptr; // the running job's failure flag

int processors() {
#ifdef __linux__
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
#endif
    const unsigned count = std::thread::hardware_concurrency();
    return count > 0 ? static_cast<int>(count) : 1;
}

struct Job {
    const std::function<void(std::int64_t, std::int64_t)> *block;
    std::int64_t count, chunk;
    int participants;
    std::atomic<std::int64_t> next{0}; // dynamic schedule: the first item not handed out
    std::atomic<bool> failed{false};
    std::mutex mutex;
    std::exception_ptr error;
};

// Runs participant index's share of the job; exceptions are kept in the job, never escape.
void execute(Job &job, int index) noexcept {
    const int saved_index = t_index;
    const bool saved_inside = t_inside;
    const std::atomic<bool> *saved_failed = t_failed;
    t_index = index;
    t_inside = true;
    t_failed = &job.failed;
    try {
        if (job.chunk == 0) {
            const std::int64_t first = job.count * index / job.participants;
            const std::int64_t last = job.count * (index + 1) / job.participants;
            if (first < last) (*job.block)(first, last);
        } else {
            for (;;) {
                const std::int64_t first = job.next.fetch_add(job.chunk);
                if (first >= job.count || job.failed.load(std::memory_order_relaxed)) break;
                (*job.block)(first, std::min(first + job.chunk, job.count));
            }
        }
    } catch (...) {
        std::lock_guard<std::mutex> lock(job.mutex);
        if (!job.error) job.error = std::current_exception();
        job.failed = true;
    }
    t_index = saved_index;
    t_inside = saved_inside;
    t_failed = saved_failed;
}

} // namespace

// One pause of a waiting loop: tells the core (and a hypervisor) that this thread spins.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#elif defined(__aarch64__)
    asm volatile("yield");
#endif
}

// Spins until ready() or about kSpinTime has passed; whether ready() held. A job and the next
// one are often microseconds apart (a small mesh's loops, the solver's passes), and waking a
// thread blocked on a condition variable takes tens of microseconds on a VM (futex, scheduler):
// about a tenth of a Fandisk run. Spinning first keeps the threads ready without keeping a
// core busy once the work stops.
template <class Ready> bool spin_until(Ready &&ready) {
    constexpr auto kSpinTime = std::chrono::microseconds(200);
    const auto until = std::chrono::steady_clock::now() + kSpinTime;
    for (;;) {
        for (int i = 0; i < 64; ++i) {
            if (ready()) return true;
            cpu_relax();
        }
        if (std::chrono::steady_clock::now() >= until) return ready();
    }
}

class ThreadTeam {
public:
    // Starts threads - 1 workers; one that cannot start (std::system_error, bad_alloc) ends the
    // starting, and the team works with those it has.
    explicit ThreadTeam(int threads) {
        try {
            workers_.reserve(static_cast<std::size_t>(std::max(threads - 1, 0)));
            for (int index = 1; index < threads; ++index)
                workers_.emplace_back([this, index] { work(index); });
        } catch (...) {
        }
    }

    ~ThreadTeam() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
            generation_.fetch_add(1, std::memory_order_release);
        }
        wake_.notify_all();
        for (std::thread &worker : workers_)
            worker.join();
    }

    int size() const { return static_cast<int>(workers_.size()) + 1; }

    void run(Job &job) {
        bool sleepers = false;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            job_ = &job;
            pending_.store(job.participants - 1, std::memory_order_relaxed);
            generation_.fetch_add(1, std::memory_order_release);
            sleepers = sleeping_workers_ > 0;
        }
        if (sleepers) wake_.notify_all();
        execute(job, 0);
        const auto finished = [this] { return pending_.load(std::memory_order_acquire) == 0; };
        if (!spin_until(finished)) {
            std::unique_lock<std::mutex> lock(mutex_);
            caller_sleeping_ = true;
            done_.wait(lock, finished);
            caller_sleeping_ = false;
        }
        std::lock_guard<std::mutex> lock(mutex_);
        job_ = nullptr;
    }

private:
    void work(int index) {
        std::uint64_t seen = 0;
        const auto woken = [&] { return generation_.load(std::memory_order_acquire) != seen; };
        for (;;) {
            Job *job = nullptr;
            spin_until(woken);
            {
                std::unique_lock<std::mutex> lock(mutex_);
                if (!woken()) {
                    ++sleeping_workers_;
                    wake_.wait(lock, woken);
                    --sleeping_workers_;
                }
                seen = generation_.load(std::memory_order_relaxed);
                if (stop_) return;
                // A worker outside the job's participants (or waking after it ended) sits it
                // out; decided under the lock, as the job ends without waiting for it.
                if (job_ != nullptr && index < job_->participants) job = job_;
            }
            if (job == nullptr) continue;
            execute(*job, index);
            if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
                std::lock_guard<std::mutex> lock(mutex_);
                if (caller_sleeping_) done_.notify_one();
            }
        }
    }

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    std::atomic<std::uint64_t> generation_{0}; // changed (under mutex_) for each job and stop
    bool stop_ = false;
    Job *job_ = nullptr;
    std::atomic<int> pending_{0};  // participants besides the caller still running the job
    int sleeping_workers_ = 0;     // workers blocked on wake_ (under mutex_)
    bool caller_sleeping_ = false; // the caller blocked on done_ (under mutex_)
};

int resolve_threads(int requested) {
    const int available = processors();
    return requested > 0 ? std::min(requested, available) : available;
}

int thread_index() { return t_index; }

PulseScope::PulseScope(Pulse &pulse) : previous_(t_pulse) { t_pulse = &pulse; }

PulseScope::~PulseScope() { t_pulse = previous_; }

void heartbeat() {
    if (t_pulse != nullptr) t_pulse->beat();
}

bool detail::checkpoint() {
    if (t_failed != nullptr && t_failed->load(std::memory_order_relaxed)) return false;
    heartbeat();
    return true;
}

TeamScope::TeamScope(int threads)
    : team_(std::make_unique<ThreadTeam>(threads)), previous_(t_team) {
    t_team = team_.get();
}

TeamScope::~TeamScope() { t_team = previous_; }

void parallel_blocks(int threads, std::int64_t count, std::int64_t chunk,
                     const std::function<void(std::int64_t first, std::int64_t last)> &block) {
    if (count <= 0) return;
    const std::int64_t pieces = chunk > 0 ? (count + chunk - 1) / chunk : count;
    if (t_inside || threads <= 1 || pieces <= 1) {
        block(0, count);
        return;
    }
    std::optional<ThreadTeam> local;
    ThreadTeam *team = t_team;
    if (team == nullptr) team = &local.emplace(threads);
    Job job;
    job.block = &block;
    job.count = count;
    job.chunk = chunk;
    job.participants = static_cast<int>(std::min<std::int64_t>({threads, team->size(), pieces}));
    if (job.participants <= 1) {
        block(0, count);
        return;
    }
    team->run(job);
    if (job.error) std::rethrow_exception(job.error);
}

} // namespace mdn
