#include "api/params.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace mdn {

ParamSet::ParamSet(const MethodSpec &spec)
    : spec_(&spec), options_(spec.defaults), effective_(spec.defaults),
      set_(spec.params.size(), 0) {}

void ParamSet::apply_strength() {
    effective_ = options_;
    const ParamSpec *strength = spec_->find("strength");
    const double s = strength ? strength->get(options_) : 0.5;
    if (s == 0.5) return; // the defaults bit for bit
    for (const StrengthRule &rule : spec_->strength_rules) {
        const ParamSpec &p = lookup(rule.name);
        if (set_[static_cast<std::size_t>(&p - spec_->params.data())]) continue;
        const double value = std::clamp(rule.value(p.get(options_), s), p.lo, p.hi);
        p.set(effective_, value);
    }
}

const ParamSpec &ParamSet::lookup(const char *name) const {
    require_not_null(name, "parameter name");
    if (const ParamSpec *p = spec_->find(name)) return *p;
    throw Error(MDN_ERROR_INVALID_ARGUMENT, std::string("method ") + spec_->name +
                                                " has no parameter '" + name +
                                                "'; its parameters are: " + spec_->param_names());
}

void ParamSet::store(const ParamSpec &p, double value) {
    if (!(value >= p.lo && value <= p.hi)) { // also rejects NaN
        std::ostringstream msg;
        msg << "parameter '" << p.name << "' of method " << spec_->name << " must lie in [" << p.lo
            << ", " << p.hi << "], got " << value;
        throw Error(MDN_ERROR_INVALID_ARGUMENT, msg.str());
    }
    p.set(options_, value);
    set_[static_cast<std::size_t>(&p - spec_->params.data())] = 1;
    apply_strength();
}

void ParamSet::set_int(const char *name, long long value) {
    const ParamSpec &p = lookup(name);
    store(p, static_cast<double>(value));
}

void ParamSet::set_double(const char *name, double value) {
    const ParamSpec &p = lookup(name);
    if (p.type != MDN_PARAM_DOUBLE)
        throw Error(MDN_ERROR_INVALID_ARGUMENT,
                    std::string("parameter '") + name + "' of method " + spec_->name + " is " +
                        (p.type == MDN_PARAM_INT ? "an integer" : "a choice") + "; set it with " +
                        (p.type == MDN_PARAM_INT ? "mdn_params_set_int" : "mdn_params_set_choice"));
    store(p, value);
}

void ParamSet::set_choice(const char *name, const char *option) {
    const ParamSpec &p = lookup(name);
    require_not_null(option, "option");
    if (p.type != MDN_PARAM_CHOICE)
        throw Error(MDN_ERROR_INVALID_ARGUMENT, std::string("parameter '") + name + "' of method " +
                                                    spec_->name + " is not a choice");
    std::string valid;
    for (std::size_t i = 0; i < p.options.size(); ++i) {
        if (std::strcmp(p.options[i], option) == 0) {
            store(p, static_cast<double>(i));
            return;
        }
        valid += (i ? ", " : "") + std::string(p.options[i]);
    }
    throw Error(MDN_ERROR_INVALID_ARGUMENT, std::string("parameter '") + name +
                                                "' has no option '" + option +
                                                "'; valid options: " + valid);
}

void ParamSet::apply_preset(const char *preset) {
    require_not_null(preset, "preset");
    for (const Preset &candidate : spec_->presets) {
        if (std::strcmp(candidate.name, preset) != 0) continue;
        ParamSet fresh(*spec_);
        for (const PresetSetting &s : candidate.settings)
            fresh.store(fresh.lookup(s.name), s.value);
        *this = fresh;
        return;
    }
    std::string valid;
    for (const Preset &candidate : spec_->presets)
        valid += (valid.empty() ? "" : ", ") + std::string(candidate.name);
    throw Error(MDN_ERROR_INVALID_ARGUMENT,
                std::string("method ") + spec_->name + " has no preset '" + preset + "'" +
                    (valid.empty() ? std::string("; it has none") : "; its presets: " + valid));
}

} // namespace mdn
