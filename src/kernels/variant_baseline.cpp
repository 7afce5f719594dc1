// The kernels for baseline x86-64 (SSE2), and the one variant on other architectures.
#define MDN_KERNEL_VARIANT baseline
#include "kernels/variant.inl"
