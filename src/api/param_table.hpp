// The one table of methods and their parameters: names, types, bounds, docs and presets, each
// row pointing at a member of the method's typed options struct (methods/<method>.hpp), whose
// initialisers are the defaults. It is also the one list of methods: each method row carries
// its run function. The C API, the CLI's --help, the bindings and README all read (or are
// tested against) this table, so they cannot drift.
#pragma once

#include "core/denoise.hpp"

#include <meshdenoise/meshdenoise.h>

#include <any>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace mdn {

struct ParamSpec {
    const char *name;
    mdn_param_type type;
    double default_value; // a choice's default is the index of its option
    double lo, hi;        // inclusive bounds; a choice's are 0 .. options - 1
    const char *description;
    std::vector<const char *> options; // choice parameters only
    // The member's value in a method's options (a choice as its option's index), and the
    // writer of an already validated value.
    std::function<double(const std::any &options)> get;
    std::function<void(std::any &options, double value)> set;
};

struct PresetSetting {
    const char *name;
    double value;
};

struct Preset {
    const char *name;
    std::vector<PresetSetting> settings; // the rest stays at the defaults
};

// How the common "strength" moves one parameter the caller left alone: its value at strength
// s from its default (s = 0.5 gives the default itself).
struct StrengthRule {
    const char *name;
    double (*value)(double default_value, double strength);
};

struct MethodSpec {
    mdn_method id;
    const char *name;
    std::vector<ParamSpec> params;
    std::vector<Preset> presets;
    std::vector<StrengthRule> strength_rules;
    std::any defaults; // the method's options struct, default-initialised
    // The method bound to a value of its options struct, for core/denoise.hpp.
    std::function<MethodCall(const std::any &options)> bind;

    // The spec of a parameter, nullptr when the method has none of that name.
    const ParamSpec *find(const char *param_name) const;
    // "a, b, c": the valid names, for error messages.
    std::string param_names() const;
};

// nullptr for a value outside the enum.
const MethodSpec *find_method(mdn_method method);
const std::vector<MethodSpec> &method_table();
// The method mdn_denoise() runs when given no parameters.
const MethodSpec &default_method();

} // namespace mdn
