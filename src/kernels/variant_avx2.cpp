// The kernels for x86-64-v3: AVX2, FMA, BMI2 (CMakeLists.txt sets -march=x86-64-v3).
#define MDN_KERNEL_VARIANT avx2
#include "kernels/variant.inl"
