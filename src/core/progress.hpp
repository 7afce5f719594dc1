// Progress reporting and cancellation for one mdn_denoise call.
#pragma once

#include "core/error.hpp"

#include <meshdenoise/meshdenoise.h>

namespace mdn {

// Maps work-local fractions onto one non-decreasing overall fraction and calls the user's
// callback; a non-zero return throws Error(MDN_ERROR_CANCELLED). Always used on the calling
// thread, never inside a parallel region.
class Progress {
public:
    Progress(mdn_progress_fn callback, void *user) : callback_(callback), user_(user) {}

    // The sub-range [begin, end) of the overall fraction that the next reports refer to.
    void enter(double begin, double end) {
        begin_ = begin;
        end_ = end;
    }

    // Reports that fraction (0..1) of the current sub-range is done.
    void report(double fraction, const char *stage) {
        if (callback_ == nullptr) return;
        double overall = begin_ + (end_ - begin_) * fraction;
        if (overall < last_) overall = last_;
        if (overall > 1.0) overall = 1.0;
        last_ = overall;
        if (callback_(user_, overall, stage) != 0)
            throw Error(MDN_ERROR_CANCELLED,
                        std::string("cancelled by the progress callback during ") + stage);
    }

private:
    mdn_progress_fn callback_;
    void *user_;
    double begin_ = 0.0, end_ = 1.0, last_ = 0.0;
};

} // namespace mdn
