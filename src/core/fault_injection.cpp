#include "core/fault_injection.hpp"

#ifdef MDN_FAULT_INJECTION
#include "core/error.hpp"

#include <atomic>
#include <new>
#include <stdexcept>

namespace mdn::testing {
namespace {
std::atomic<long> remaining{0}, reached{0};
std::atomic<int> armed_fault{0};
} // namespace

void arm_fault(Fault fault, long countdown) {
    armed_fault = static_cast<int>(fault);
    reached = 0;
    remaining = countdown;
}

long disarm_fault() {
    remaining = 0;
    return reached.load();
}

void fault_point() {
    ++reached;
    if (remaining.load() <= 0 || --remaining != 0) return;
    switch (static_cast<Fault>(armed_fault.load())) {
    case Fault::BadAlloc: throw std::bad_alloc();
    case Fault::Numerical: throw Error(MDN_ERROR_NUMERICAL, "injected numerical failure");
    case Fault::StdException: throw std::runtime_error("injected failure");
    case Fault::Unknown: throw 42;
    }
}

} // namespace mdn::testing
#endif
