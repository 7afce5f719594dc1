// A method's parameter values, validated against the parameter table: a value of the method's
// typed options struct that the table's rows read and write.
#pragma once

#include "api/param_table.hpp"

#include <any>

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

    // A parameter's value (a choice's as its option's index); throws
    // Error(MDN_ERROR_INVALID_ARGUMENT) for an unknown name.
    double value(const char *name) const { return lookup(name).get(options_); }

    // The method bound to these values, for core/denoise.hpp.
    MethodCall call() const { return spec_->bind(options_); }
    // The values as the method's options struct (gradient_nlm::Options, ...).
    const std::any &options() const { return options_; }

    // The spec of a parameter; throws Error(MDN_ERROR_INVALID_ARGUMENT) for an unknown name.
    const ParamSpec &lookup(const char *name) const;

private:
    void store(const ParamSpec &p, double value);

    const MethodSpec *spec_;
    std::any options_;
};

} // namespace mdn
