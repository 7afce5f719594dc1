// Fault injection for the failure-atomicity tests. Compiled in only when MDN_FAULT_INJECTION is
// defined (the test variant of the library, meshdenoise_faults); in the real library the fault
// points are empty.
#pragma once

#ifdef MDN_FAULT_INJECTION

namespace mdn::testing {

enum class Fault { BadAlloc, Numerical, StdException, Unknown };

// From now on (process-wide), the countdown-th fault point reached throws the given fault.
void arm_fault(Fault fault, long countdown);
// Disarms and returns how many fault points were reached since arming.
long disarm_fault();
// Called by the fault points.
void fault_point();

} // namespace mdn::testing

#define MDN_FAULT_POINT() ::mdn::testing::fault_point()
#else
#define MDN_FAULT_POINT() ((void)0)
#endif
