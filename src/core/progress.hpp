// Progress reporting and cancellation for one mdn_denoise call.
#pragma once

#include "core/error.hpp"
#include "core/parallel.hpp"

#include <algorithm>
#include <chrono>
#include <string>

#include <meshdenoise/meshdenoise.h>

namespace mdn {

// Maps work-local fractions onto one non-decreasing overall fraction and calls the user's
// callback; a non-zero return throws Error(MDN_ERROR_CANCELLED). Always used on the calling
// thread, never inside a parallel region. As the pulse of the call's loops (PulseScope) it
// repeats the last report whenever kHeartbeat has passed without one, so the callback hears
// from every stage at least that often, however long its loops (issue #14: cancel within
// 0.5 s at any size).
class Progress final : public Pulse {
public:
    using Clock = std::chrono::steady_clock;
    static constexpr Clock::duration kHeartbeat = std::chrono::milliseconds(100);

    Progress(mdn_progress_fn callback, void *user) : callback_(callback), user_(user) {}

    // The sub-range [begin, end) of the overall fraction that the next reports refer to (of the
    // outer range, below).
    void enter(double begin, double end) {
        begin_ = overall(outer_begin_ + (outer_end_ - outer_begin_) * begin);
        end_ = overall(outer_begin_ + (outer_end_ - outer_begin_) * end);
    }

    // Makes [begin, end) of the method's range (below) the whole range of the next enter()
    // calls, so that a method run inside another (a fusion's candidates) reports a part of its
    // progress.
    void set_outer_range(double begin, double end) {
        outer_begin_ = begin;
        outer_end_ = end;
        enter(0.0, 1.0);
    }

    // The part [begin, end) of the overall fraction that the method's fractions (0..1 of
    // set_outer_range and fraction()) map to: the rest is the call's own work around it.
    void set_method_range(double begin, double end) {
        method_begin_ = begin;
        method_end_ = end;
        set_outer_range(0.0, 1.0);
    }

    // The fraction reported so far, within the outer range (0 without a callback): where a
    // stage whose share is planned from what is left begins.
    double fraction() const {
        const double width = (outer_end_ - outer_begin_) * (method_end_ - method_begin_);
        const double start = overall(outer_begin_);
        return width > 0.0 ? std::clamp((last_ - start) / width, 0.0, 1.0) : 0.0;
    }

    // Reports that fraction (0..1) of the current sub-range is done.
    void report(double fraction, const char *stage) {
        if (callback_ == nullptr) return;
        double overall = begin_ + (end_ - begin_) * fraction;
        if (overall < last_) overall = last_;
        if (overall > 1.0) overall = 1.0;
        last_ = overall;
        stage_ = stage;
        call();
    }

    // Not while the callback runs: a callback that runs library loops itself (another mesh's
    // noise estimate) would otherwise be re-entered from them.
    void beat() override {
        if (callback_ != nullptr && !calling_ && Clock::now() - last_call_ >= kHeartbeat) call();
    }

private:
    double overall(double method_fraction) const {
        return method_begin_ + (method_end_ - method_begin_) * method_fraction;
    }

    void call() {
        calling_ = true;
        const int answer = callback_(user_, last_, stage_);
        calling_ = false;
        last_call_ = Clock::now();
        if (answer != 0)
            throw Error(MDN_ERROR_CANCELLED,
                        std::string("cancelled by the progress callback during ") + stage_);
    }

    mdn_progress_fn callback_;
    void *user_;
    double begin_ = 0.0, end_ = 1.0, last_ = 0.0;
    double outer_begin_ = 0.0, outer_end_ = 1.0;
    double method_begin_ = 0.0, method_end_ = 1.0;
    const char *stage_ = "prepare"; // before the method's first report
    Clock::time_point last_call_ = Clock::now();
    bool calling_ = false;
};

} // namespace mdn
