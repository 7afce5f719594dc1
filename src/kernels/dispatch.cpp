// Chooses the kernels' variant (kernels/kernels.hpp) once: the best this CPU runs, or the one
// MDN_ISA names.
#include "kernels/kernels.hpp"

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace mdn::kernels {
namespace baseline {
extern const Kernels table;
}
#if MDN_KERNELS_X86_VARIANTS
namespace avx2 {
extern const Kernels table;
}
namespace avx512 {
extern const Kernels table;
}
#endif

namespace {

constexpr const char *kNames[kIsaCount] = {"baseline", "avx2", "avx512"};

const Kernels *variant(Isa isa) {
    switch (isa) {
#if MDN_KERNELS_X86_VARIANTS
    case Isa::Avx512: return &avx512::table;
    case Isa::Avx2: return &avx2::table;
#endif
    case Isa::Baseline: return &baseline::table;
    default: return nullptr;
    }
}

// The features of x86-64-v3 and v4 the variants' code may use, by name (clang does not know
// the level names); every CPU with AVX2 also has the level's LZCNT, MOVBE and F16C.
bool cpu_runs(Isa isa) {
#if MDN_KERNELS_X86_VARIANTS
    __builtin_cpu_init();
    const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                    __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
    switch (isa) {
    case Isa::Avx512:
        return v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
               __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
               __builtin_cpu_supports("avx512vl");
    case Isa::Avx2: return v3;
    default: return isa == Isa::Baseline;
    }
#else
    return isa == Isa::Baseline;
#endif
}

// The best available variant at or below `most`.
Isa best_up_to(Isa most) {
    for (int i = static_cast<int>(most); i > 0; --i)
        if (isa_available(static_cast<Isa>(i))) return static_cast<Isa>(i);
    return Isa::Baseline;
}

Isa chosen_at_start() {
    Isa most = Isa::Avx512;
    if (const char *requested = std::getenv("MDN_ISA"))
        for (int i = 0; i < kIsaCount; ++i)
            if (std::strcmp(requested, kNames[i]) == 0) most = static_cast<Isa>(i);
    return best_up_to(most);
}

std::atomic<int> &active() {
    static std::atomic<int> isa{static_cast<int>(chosen_at_start())};
    return isa;
}

} // namespace

bool isa_available(Isa isa) { return variant(isa) != nullptr && cpu_runs(isa); }

Isa active_isa() { return static_cast<Isa>(active().load(std::memory_order_relaxed)); }

const Kernels &kernels() { return *variant(active_isa()); }

const char *isa_name(Isa isa) {
    const int i = static_cast<int>(isa);
    return i >= 0 && i < kIsaCount ? kNames[i] : "unknown";
}

bool use_isa(Isa isa) {
    if (!isa_available(isa)) return false;
    active().store(static_cast<int>(isa), std::memory_order_relaxed);
    return true;
}

} // namespace mdn::kernels
