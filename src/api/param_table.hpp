// The one table of methods and their parameters: names, types, defaults, bounds, docs and
// presets. The C API, the CLI's --help, the bindings and README all read (or are tested against)
// this table, so they cannot drift.
#pragma once

#include <meshdenoise/meshdenoise.h>

#include <cstddef>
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
};

struct PresetSetting {
    const char *name;
    double value;
};

struct Preset {
    const char *name;
    std::vector<PresetSetting> settings; // the rest stays at the defaults
};

struct MethodSpec {
    mdn_method id;
    const char *name;
    std::vector<ParamSpec> params;
    std::vector<Preset> presets;

    // The spec of a parameter, nullptr when the method has none of that name.
    const ParamSpec *find(const char *param_name) const;
    // "a, b, c": the valid names, for error messages.
    std::string param_names() const;
};

// nullptr for a value outside the enum.
const MethodSpec *find_method(mdn_method method);
const std::vector<MethodSpec> &method_table();

} // namespace mdn
