// The kernels for x86-64-v4: AVX-512 F/BW/CD/DQ/VL, 512-bit vectors (CMakeLists.txt sets
// -march=x86-64-v4).
#define MDN_KERNEL_VARIANT avx512
#include "kernels/variant.inl"
