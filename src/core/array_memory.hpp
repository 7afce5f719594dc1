// Memory for the library's arrays (UninitializedAllocator in core/parallel.hpp): where a fresh
// page costs more than the work done on it. On our VM a first touch of a 4 KB page costs about
// 9 us and of a 2 MB huge page about 150 us (30x less per byte), so
// - large arrays (over 2 MB) are aligned to huge pages and asked to be backed by them;
// - medium arrays (kPooledBytes up to 2 MB, rounded up to a power of two) are blocks of 2 MB
//   slabs on huge pages, kept while a library call runs (ArrayPoolScope): an array freed in a
//   round is the next round's, without new faults. From glibc's heap they were mmap'd or trimmed
//   and faulted in again page by page: a tenth of a run on a 6,500-vertex mesh.
// Elsewhere than Linux, and under AddressSanitizer (which checks heap blocks only), both are
// plain operator new.
#pragma once

#include <cstddef>

namespace mdn {

// Asks (Linux: madvise) for a fresh buffer that is not yet touched to be backed by transparent
// huge pages where they are enabled; a no-op elsewhere.
void prefer_huge_pages(void *data, std::size_t bytes);

constexpr std::size_t kPooledBytes = std::size_t{64} << 10;
// From this size resize_for_fill (core/parallel.hpp) asks huge pages for Eigen's matrices too.
constexpr std::size_t kLargeBytes = std::size_t{4} << 20;

// bytes >= kPooledBytes (smaller arrays belong to the ordinary heap). Throws std::bad_alloc.
void *allocate_array(std::size_t bytes);
// memory from allocate_array(bytes), the same bytes.
void deallocate_array(void *memory, std::size_t bytes) noexcept;

// While one is alive (on any thread), medium blocks that are freed stay in the pool for the
// next allocation; when the last one ends, the slabs with no block in use are returned to the
// system (blocks that outlive the call keep their slab). Cheap: a counter and, at the end, a lock.
class ArrayPoolScope {
public:
    ArrayPoolScope();
    ~ArrayPoolScope();
    ArrayPoolScope(const ArrayPoolScope &) = delete;
    ArrayPoolScope &operator=(const ArrayPoolScope &) = delete;
};

// Whether this build pools medium arrays (Linux without AddressSanitizer), and the pool's
// slabs (2 MB each) now, in use or kept: for tests.
bool array_pool_active();
std::size_t array_pool_slabs();

} // namespace mdn
