#include "core/fast_exp.hpp"

#include <cmath>

namespace mdn::detail {
namespace {

struct ExpPowers {
    ExpPowers() {
        for (int i = 0; i < kExpTableSize; ++i)
            values[i] = std::exp2(static_cast<double>(i) / kExpTableSize);
    }
    double values[kExpTableSize];
};
const ExpPowers powers;

} // namespace

const double *const kExpPowers = powers.values;

} // namespace mdn::detail
