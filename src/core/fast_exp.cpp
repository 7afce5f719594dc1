#include "core/fast_exp.hpp"

#include <cmath>

namespace mdn::detail {

const std::array<double, kExpTableSize> kExpPowers = [] {
    std::array<double, kExpTableSize> powers{};
    for (int i = 0; i < kExpTableSize; ++i)
        powers[static_cast<std::size_t>(i)] = std::exp2(static_cast<double>(i) / kExpTableSize);
    return powers;
}();

} // namespace mdn::detail
