// exp(x) for x in [-700, 0], inlined: the non-local means weigh every face of every window by
// an exp, and libm's (a call through its wrapper) was 9-12% of a large run. Same method as
// libm's: x = (k + r') ln2 / 128 with k an integer, 2^(k/128) from a table of 128 powers and the
// exponent's bits, exp of the remainder |r| <= ln2 / 256 by its Taylor polynomial to r^5 (the
// next term is below 1e-18). Within 2 ulp of std::exp (tests), and exp_nonpositive(0) == 1.
// Read by the kernels' instruction-set variants (kernels/variant.inl): always inlined, and on
// plain arrays and unsigned shifts only, so that a loop of it vectorises (the table lookup
// becomes a gather) and no out-of-line copy exists for the linker to share between variants.
#pragma once

#include <cstdint>
#include <cstring>

namespace mdn {
namespace detail {
constexpr int kExpTableBits = 7;
constexpr int kExpTableSize = 1 << kExpTableBits;
// 2^(i / 128), i = 0..127, filled when the library is loaded (core/fast_exp.cpp).
extern const double *const kExpPowers;
} // namespace detail

[[gnu::always_inline]] inline double exp_nonpositive(double x) {
    constexpr double kScale = 184.66496523378731;      // 128 / ln 2
    constexpr double kStepHigh = 0x1.62e42fefa0000p-8; // ln 2 / 128, high part: k x it is exact
    constexpr double kStepLow = 0x1.cf79abc9e3b3ap-47; // and the rest
    constexpr double kRound = 0x1.8p52;                // adding it rounds to an integer
    const double shifted = x * kScale + kRound;
    std::int64_t shifted_bits, round_bits;
    std::memcpy(&shifted_bits, &shifted, sizeof shifted);
    std::memcpy(&round_bits, &kRound, sizeof kRound);
    const std::int64_t k = shifted_bits - round_bits; // nearest integer to x x 128 / ln 2
    const double kd = shifted - kRound;
    const double r = (x - kd * kStepHigh) - kd * kStepLow;
    const double taylor =
        1.0 + r * (1.0 + r * (0.5 + r * (1.0 / 6 + r * (1.0 / 24 + r * (1.0 / 120)))));
    // 2^(k >> 7) from its exponent bits (k >> 7 >= -1011 for x >= -700: a normal number),
    // 1023 + (k >> 7) by a shift of the positive k + 1023 x 128 (no arithmetic shift needed).
    const std::uint64_t biased =
        static_cast<std::uint64_t>(k + (std::int64_t{1023} << detail::kExpTableBits));
    const std::uint64_t power_bits = (biased >> detail::kExpTableBits) << 52;
    double power;
    std::memcpy(&power, &power_bits, sizeof power);
    return detail::kExpPowers[k & (detail::kExpTableSize - 1)] * power * taylor;
}

} // namespace mdn
