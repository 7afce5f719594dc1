#include "core/array_memory.hpp"

#include <cstdint>
#include <cstdlib>
#include <new>

// AddressSanitizer checks heap blocks only: its builds keep medium arrays on the heap, so an
// overrun of one is still reported.
#if defined(__SANITIZE_ADDRESS__)
#define MDN_ARRAY_POOL 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MDN_ARRAY_POOL 0
#endif
#endif
#if !defined(MDN_ARRAY_POOL) && defined(__linux__)
#define MDN_ARRAY_POOL 1
#endif
#ifndef MDN_ARRAY_POOL
#define MDN_ARRAY_POOL 0
#endif

#ifdef __linux__
#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <iterator>
#include <mutex>
#include <unordered_map>
#include <vector>
#endif

namespace mdn {

void prefer_huge_pages([[maybe_unused]] void *data, [[maybe_unused]] std::size_t bytes) {
#ifdef __linux__
    // The whole pages inside the range; the kernel backs its 2 MB-aligned stretches by huge
    // pages. Advice only: refused, the pages are ordinary ones.
    const std::uintptr_t page = 4096, begin = reinterpret_cast<std::uintptr_t>(data);
    const std::uintptr_t first = (begin + page - 1) / page * page,
                         last = (begin + bytes) / page * page;
    if (last > first) madvise(reinterpret_cast<void *>(first), last - first, MADV_HUGEPAGE);
#endif
}

#if MDN_ARRAY_POOL
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr int kFirstClass = 16; // blocks of 2^16 = 64 KB ...
constexpr int kLastClass = 21;  // ... to 2^21 = 2 MB, one a slab
static_assert(std::size_t{1} << kFirstClass == kPooledBytes);
static_assert(std::size_t{1} << kLastClass == kHugePage);

// The size class of a medium array: the least power of two that holds it.
int size_class(std::size_t bytes) {
    int k = kFirstClass;
    while ((std::size_t{1} << k) < bytes)
        ++k;
    return k;
}

// A 2 MB region aligned to 2 MB, asked for a huge page: an mmap of twice that, trimmed.
void *map_slab() {
    void *mapped =
        mmap(nullptr, 2 * kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) throw std::bad_alloc();
    const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(mapped);
    const std::uintptr_t aligned = (begin + kHugePage - 1) / kHugePage * kHugePage;
    if (aligned > begin) munmap(mapped, aligned - begin);
    const std::uintptr_t tail = aligned + kHugePage, end = begin + 2 * kHugePage;
    if (end > tail) munmap(reinterpret_cast<void *>(tail), end - tail);
    void *slab = reinterpret_cast<void *>(aligned);
    prefer_huge_pages(slab, kHugePage);
    return slab;
}

class ArrayPool {
public:
    void *allocate(std::size_t bytes) {
        const int k = size_class(bytes);
        const std::lock_guard<std::mutex> lock(mutex_);
        std::vector<char *> &free = free_[k - kFirstClass];
        if (free.empty()) {
            // Room for every block of the class up front: deallocate cannot fail.
            const std::size_t blocks = kHugePage >> k;
            free.reserve(blocks_[k - kFirstClass] + blocks);
            char *slab = static_cast<char *>(map_slab());
            try {
                slabs_.emplace(reinterpret_cast<std::uintptr_t>(slab), Slab{k, 0});
            } catch (...) {
                munmap(slab, kHugePage);
                throw;
            }
            blocks_[k - kFirstClass] += blocks;
            // Handed out from the slab's start: the pages touched are the first ones.
            for (std::size_t at = kHugePage; at > 0; at -= std::size_t{1} << k)
                free.push_back(slab + at - (std::size_t{1} << k));
        }
        char *block = free.back();
        free.pop_back();
        ++slab_of(block).used;
        return block;
    }

    void deallocate(void *memory) noexcept {
        const std::lock_guard<std::mutex> lock(mutex_);
        char *block = static_cast<char *>(memory);
        Slab &slab = slab_of(block);
        free_[slab.size_class - kFirstClass].push_back(block);
        if (--slab.used == 0 && scopes_ == 0) release(slabs_.find(base_of(block)));
    }

    void enter() {
        const std::lock_guard<std::mutex> lock(mutex_);
        ++scopes_;
    }

    void leave() noexcept {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (--scopes_ > 0) return;
        for (auto slab = slabs_.begin(); slab != slabs_.end();)
            slab = slab->second.used == 0 ? release(slab) : std::next(slab);
    }

    std::size_t slabs() {
        const std::lock_guard<std::mutex> lock(mutex_);
        return slabs_.size();
    }

private:
    struct Slab {
        int size_class;
        int used; // blocks handed out
    };

    static std::uintptr_t base_of(const char *block) {
        return reinterpret_cast<std::uintptr_t>(block) / kHugePage * kHugePage;
    }

    Slab &slab_of(const char *block) { return slabs_.find(base_of(block))->second; }

    using Slabs = std::unordered_map<std::uintptr_t, Slab>; // by base address

    // Unmaps an unused slab and forgets its free blocks; the slab after it.
    Slabs::iterator release(Slabs::iterator slab) noexcept {
        const std::uintptr_t base = slab->first;
        const int k = slab->second.size_class;
        std::vector<char *> &free = free_[k - kFirstClass];
        free.erase(std::remove_if(free.begin(), free.end(),
                                  [&](const char *block) { return base_of(block) == base; }),
                   free.end());
        blocks_[k - kFirstClass] -= kHugePage >> k;
        munmap(reinterpret_cast<void *>(base), kHugePage);
        return slabs_.erase(slab);
    }

    std::mutex mutex_;
    Slabs slabs_;
    std::array<std::vector<char *>, kLastClass - kFirstClass + 1> free_; // per class
    std::array<std::size_t, kLastClass - kFirstClass + 1> blocks_{};     // per class, all slabs'
    int scopes_ = 0;
};

// Never destroyed: arrays may be freed by static destructors after this file's would run.
ArrayPool &pool() {
    static ArrayPool *const instance = new ArrayPool;
    return *instance;
}

// Whole huge pages, aligned to one.
void *allocate_large(std::size_t bytes) {
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void *memory = std::aligned_alloc(kHugePage, rounded);
    if (memory == nullptr) throw std::bad_alloc();
    prefer_huge_pages(memory, rounded);
    return memory;
}

} // namespace

void *allocate_array(std::size_t bytes) {
    return bytes > kHugePage ? allocate_large(bytes) : pool().allocate(bytes);
}

void deallocate_array(void *memory, std::size_t bytes) noexcept {
    if (bytes > kHugePage)
        std::free(memory);
    else
        pool().deallocate(memory);
}

ArrayPoolScope::ArrayPoolScope() { pool().enter(); }

ArrayPoolScope::~ArrayPoolScope() { pool().leave(); }

bool array_pool_active() { return true; }

std::size_t array_pool_slabs() { return pool().slabs(); }

#else

void *allocate_array(std::size_t bytes) { return ::operator new(bytes); }

void deallocate_array(void *memory, std::size_t) noexcept { ::operator delete(memory); }

ArrayPoolScope::ArrayPoolScope() = default;

ArrayPoolScope::~ArrayPoolScope() = default;

bool array_pool_active() { return false; }

std::size_t array_pool_slabs() { return 0; }

#endif

} // namespace mdn
