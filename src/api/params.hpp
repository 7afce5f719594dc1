// A method's parameter values, validated against the parameter table: a value of the method's
// typed options struct that the table's rows read and write.
#pragma once

#include "api/param_table.hpp"

#include <any>
#include <vector>

namespace mdn {

class ParamSet {
public:
    explicit ParamSet(const MethodSpec &spec);

    const MethodSpec &spec() const { return *spec_; }

    // Typed setters: throw Error(MDN_ERROR_INVALID_ARGUMENT) and leave the value unchanged for
    // an unknown name, the wrong type or a value out of bounds.
    void set_int(const char *name, long long value);
    void set_double(const char *name, double value);
    void set_choice(const char *name, const char *option);
    void apply_preset(const char *preset);

    // A parameter's value as a run uses it, the strength applied (a choice's as its option's
    // index); throws Error(MDN_ERROR_INVALID_ARGUMENT) for an unknown name.
    double value(const char *name) const { return lookup(name).get(effective_); }

    // The method bound to these values, for core/denoise.hpp.
    MethodCall call() const { return spec_->bind(effective_); }
    // The values a run uses as the method's options struct (gradient_nlm::Options, ...): those
    // set, and the parameters of the method's strength rules that were not set moved by the
    // strength (none at 0.5).
    const std::any &options() const { return effective_; }

    // The spec of a parameter; throws Error(MDN_ERROR_INVALID_ARGUMENT) for an unknown name.
    const ParamSpec &lookup(const char *name) const;

private:
    void store(const ParamSpec &p, double value);
    // effective_ from options_, the strength and what was set.
    void apply_strength();

    const MethodSpec *spec_;
    std::any options_, effective_;
    std::vector<char> set_; // per parameter row: set by a setter or a preset
};

} // namespace mdn
