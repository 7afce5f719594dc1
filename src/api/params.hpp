// A method's parameter values, validated against the parameter table.
#pragma once

#include "api/param_table.hpp"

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

    // Readers used by the methods; an unknown name is a programming error (Error INTERNAL).
    double real(const char *name) const;
    int integer(const char *name) const;
    bool flag(const char *name) const { return integer(name) != 0; }

    // The spec of a parameter; throws Error(MDN_ERROR_INVALID_ARGUMENT) for an unknown name.
    const ParamSpec &lookup(const char *name) const;

private:
    std::size_t index_of(const char *name) const;
    void store(const ParamSpec &p, double value);

    const MethodSpec *spec_;
    std::vector<double> values_;
};

} // namespace mdn

// The opaque handle of the C API.
struct mdn_params {
    mdn::ParamSet set;
};
