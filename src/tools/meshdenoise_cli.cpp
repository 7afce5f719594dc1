// meshdenoise: denoise a mesh file from the command line through the C API.
// Parameter flags are generated from the library's parameter table (introspection API), so
// --help and the accepted flags always match the library.
#include "tools/mesh_data.hpp"

#include <meshdenoise/meshdenoise.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

namespace {

using mdn::tools::MeshData;

struct ParamsHandle {
    mdn_params *params = nullptr;
    ~ParamsHandle() { mdn_params_destroy(params); }
};
struct MeshHandle {
    mdn_mesh *mesh = nullptr;
    ~MeshHandle() { mdn_mesh_destroy(mesh); }
};

[[noreturn]] void fail(const std::string &message) {
    std::fprintf(stderr, "meshdenoise: %s\n", message.c_str());
    std::exit(1);
}

void check(mdn_status status) {
    if (status != MDN_OK) fail(std::string(mdn_status_string(status)) + ": " + mdn_last_error());
}

const char *type_name(mdn_param_type type) {
    return type == MDN_PARAM_INT ? "int" : type == MDN_PARAM_DOUBLE ? "real" : "choice";
}

// What the introspection API says about a method's parameters, gathered once for the printers.
struct ParamInfo {
    const char *name, *description;
    mdn_param_type type;
    double lo, hi, default_value;
    std::vector<const char *> options;
};
struct MethodInfo {
    const char *name;
    std::vector<ParamInfo> params;
    std::vector<const char *> presets;
};

template <class Visit> void for_each_method(Visit &&visit) {
    for (size_t m = 0; m < mdn_method_count(); ++m) {
        ParamsHandle params;
        if (mdn_params_create(static_cast<mdn_method>(m), &params.params) != MDN_OK) continue;
        MethodInfo method{mdn_method_name(static_cast<mdn_method>(m)), {}, {}};
        for (size_t p = 0; p < mdn_params_count(params.params); ++p) {
            ParamInfo info{};
            info.name = mdn_params_name(params.params, p);
            info.description = mdn_params_description(params.params, info.name);
            mdn_params_type(params.params, info.name, &info.type);
            mdn_params_bounds(params.params, info.name, &info.lo, &info.hi);
            mdn_params_default(params.params, info.name, &info.default_value);
            for (size_t c = 0; mdn_params_choice_name(params.params, info.name, c); ++c)
                info.options.push_back(mdn_params_choice_name(params.params, info.name, c));
            method.params.push_back(std::move(info));
        }
        for (size_t s = 0; mdn_params_preset_name(params.params, s); ++s)
            method.presets.push_back(mdn_params_preset_name(params.params, s));
        visit(method);
    }
}

void print_help() {
    std::printf(
        "usage: meshdenoise INPUT [-o OUTPUT] [options] [--PARAMETER VALUE ...]\n"
        "       meshdenoise --generate SHAPE [-o OUTPUT] [options]\n\n"
        "Denoises a triangle mesh (OBJ, OFF, PLY, STL by extension) and prints a summary.\n\n"
        "options:\n"
        "  -o, --output FILE     write the denoised mesh\n"
        "  --method NAME         the denoiser (default gradient-nlm)\n"
        "  --preset NAME         start from a named preset of the method (e.g. paper)\n"
        "  --subdivide K         first split every triangle into 4, K times (scaling tests)\n"
        "  --add-noise LEVEL     first add Gaussian noise, sigma = LEVEL x mean edge length\n"
        "  --seed S              seed of --add-noise (default 1)\n"
        "  --noisy-output FILE   also write the noisy mesh\n"
        "  --clean-output FILE   also write the mesh before noise (the reference for meshdenoise-eval)\n"
        "  --generate SHAPE      use a mesh made in code: box (sharp edges), sphere, torus\n"
        "  -q, --quiet           no progress bar\n"
        "  --tsv                 print the summary as one line of tab-separated key=value\n"
        "  -h, --help            this help\n\n"
        "methods and their parameters (--name value; defaults and bounds from the library):\n");
    for_each_method([](const MethodInfo &method) {
        std::printf("\n  %s\n", method.name);
        for (const ParamInfo &p : method.params) {
            std::printf("    --%-20s %-6s ", p.name, type_name(p.type));
            if (p.type == MDN_PARAM_CHOICE) {
                std::printf("default %s, one of", p.options[static_cast<size_t>(p.default_value)]);
                for (const char *option : p.options) std::printf(" %s", option);
            } else {
                std::printf("default %g, in [%g, %g]", p.default_value, p.lo, p.hi);
            }
            std::printf("\n        %s\n", p.description);
        }
        for (const char *preset : method.presets) std::printf("    preset: %s\n", preset);
    });
}

// The parameter table as Markdown, for README (tests/check_readme.sh keeps the two equal).
void print_markdown() {
    for_each_method([](const MethodInfo &method) {
        std::printf("\n**%s**\n\n| parameter | type | default | range | meaning |\n|---|---|---|---|---|\n",
                    method.name);
        for (const ParamInfo &p : method.params) {
            std::printf("| `%s` | %s | ", p.name, type_name(p.type));
            if (p.type == MDN_PARAM_CHOICE) {
                std::printf("%s |", p.options[static_cast<size_t>(p.default_value)]);
                for (size_t c = 0; c < p.options.size(); ++c) std::printf("%s%s", c ? ", " : " ", p.options[c]);
            } else {
                std::printf("%g | %g .. %g", p.default_value, p.lo, p.hi);
            }
            std::string description = p.description;
            for (std::size_t at = 0; (at = description.find('|', at)) != std::string::npos; at += 2)
                description.insert(at, "\\"); // a literal | inside a Markdown table cell
            std::printf(" | %s |\n", description.c_str());
        }
    });
}

void set_parameter(mdn_params *params, const char *name, const char *value) {
    mdn_param_type type;
    if (mdn_params_type(params, name, &type) != MDN_OK)
        fail(std::string("unknown option --") + name + " (" + mdn_last_error() + ")");
    char *end = nullptr;
    if (type == MDN_PARAM_DOUBLE) {
        const double v = std::strtod(value, &end);
        if (end == value || *end) fail(std::string("--") + name + " expects a number, got '" + value + "'");
        check(mdn_params_set_double(params, name, v));
        return;
    }
    const long long v = std::strtoll(value, &end, 10);
    if (end != value && *end == '\0') {
        check(mdn_params_set_int(params, name, v));
    } else if (type == MDN_PARAM_CHOICE) {
        check(mdn_params_set_choice(params, name, value));
    } else {
        fail(std::string("--") + name + " expects an integer, got '" + value + "'");
    }
}

// Progress callback state: the bar, and the seconds between reports, each charged to the
// stage named by the report that ends it (the library reports at the end of each work chunk).
struct ProgressState {
    bool bar = false;
    std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
    std::vector<std::pair<std::string, double>> stage_seconds;
};

int on_progress(void *user, double fraction, const char *stage) {
    auto *state = static_cast<ProgressState *>(user);
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - state->last).count();
    state->last = now;
    auto found = std::find_if(state->stage_seconds.begin(), state->stage_seconds.end(),
                              [&](const auto &entry) { return entry.first == stage; });
    if (found == state->stage_seconds.end()) state->stage_seconds.emplace_back(stage, elapsed);
    else found->second += elapsed;
    if (state->bar) {
        const int width = 30, filled = static_cast<int>(fraction * width + 0.5);
        std::fprintf(stderr, "\r[%.*s%*s] %3d%% %-12s", filled, "##############################",
                     width - filled, "", static_cast<int>(fraction * 100 + 0.5), stage);
    }
    return 0;
}

MeshData generate(const std::string &shape) {
    if (shape == "box") return mdn::tools::box(24, 1.0);
    if (shape == "sphere") return mdn::tools::icosphere(4, 1.0);
    if (shape == "torus") return mdn::tools::torus(1.0, 0.35, 96, 36);
    fail("unknown shape '" + shape + "' (box, sphere, torus)");
}

} // namespace

int main(int argc, char **argv) {
    std::string input, output, noisy_output, clean_output, method_name = "gradient-nlm", preset, shape;
    double noise_level = 0.0;
    int subdivisions = 0;
    unsigned long long seed = 1;
    bool quiet = false, tsv = false;
    std::vector<std::pair<std::string, std::string>> settings;

    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> const char * {
            if (i + 1 >= argc) fail("option " + arg + " needs a value");
            return argv[++i];
        };
        if (arg == "-h" || arg == "--help") {
            print_help();
            return 0;
        } else if (arg == "--parameters-markdown") {
            print_markdown();
            return 0;
        } else if (arg == "-o" || arg == "--output") output = value();
        else if (arg == "--method") method_name = value();
        else if (arg == "--preset") preset = value();
        else if (arg == "--add-noise") noise_level = std::atof(value());
        else if (arg == "--subdivide") subdivisions = std::atoi(value());
        else if (arg == "--seed") seed = std::strtoull(value(), nullptr, 10);
        else if (arg == "--noisy-output") noisy_output = value();
        else if (arg == "--clean-output") clean_output = value();
        else if (arg == "--generate") shape = value();
        else if (arg == "-q" || arg == "--quiet") quiet = true;
        else if (arg == "--tsv") tsv = true;
        else if (arg.rfind("--", 0) == 0) settings.emplace_back(arg.substr(2), value());
        else if (input.empty()) input = arg;
        else fail("unexpected argument '" + arg + "' (see --help)");
    }
    if (input.empty() == shape.empty()) fail("give one input file or --generate SHAPE (see --help)");
    if (!(noise_level >= 0.0)) fail("--add-noise expects a level >= 0");

    mdn_method method;
    check(mdn_method_from_name(method_name.c_str(), &method));
    ParamsHandle params;
    check(mdn_params_create(method, &params.params));
    if (!preset.empty()) check(mdn_params_apply_preset(params.params, preset.c_str()));
    for (const auto &[name, value] : settings) set_parameter(params.params, name.c_str(), value.c_str());

    MeshData clean;
    try {
        clean = shape.empty() ? mdn::tools::read_mesh(input) : generate(shape);
    } catch (const std::exception &e) {
        fail(e.what());
    }
    for (int k = 0; k < subdivisions; ++k) mdn::tools::subdivide_midpoints(clean);
    MeshData noisy = clean;
    try {
        if (!clean_output.empty()) mdn::tools::write_mesh(clean_output, clean);
        if (noise_level > 0) mdn::tools::add_gaussian_noise(noisy, noise_level, seed);
        if (!noisy_output.empty()) mdn::tools::write_mesh(noisy_output, noisy);
    } catch (const std::exception &e) {
        fail(e.what());
    }

    MeshHandle mesh;
    check(mdn_mesh_create(noisy.xyz.data(), noisy.vertex_count(), noisy.triangles.data(),
                          noisy.triangle_count(), &mesh.mesh));
    ProgressState progress;
    progress.bar = !quiet && isatty(STDERR_FILENO);
    const auto start = progress.last = std::chrono::steady_clock::now();
    const mdn_status status = mdn_denoise(mesh.mesh, params.params, on_progress, &progress);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (progress.bar) std::fprintf(stderr, "\n");
    check(status);

    MeshData result = noisy;
    check(mdn_mesh_get_vertices(mesh.mesh, result.xyz.data(), result.vertex_count()));
    if (!output.empty()) {
        try {
            mdn::tools::write_mesh(output, result);
        } catch (const std::exception &e) {
            fail(e.what());
        }
    }

    const mdn::tools::Comparison vs_input = mdn::tools::compare(noisy, result);
    if (tsv) {
        std::printf("method=%s\tvertices=%zu\ttriangles=%zu\tseconds=%.4f\tvolume_ratio_input=%.6f"
                    "\tmethod_noise=%.6g\tmethod_noise_diag=%.6g",
                    method_name.c_str(), result.vertex_count(), result.triangle_count(), seconds,
                    vs_input.volume_ratio, vs_input.mean_vertex_distance,
                    vs_input.mean_vertex_distance / vs_input.bbox_diagonal);
        for (const auto &[stage, stage_seconds] : progress.stage_seconds)
            std::printf("\tseconds_%s=%.4f", stage.c_str(), stage_seconds);
        if (noise_level > 0) {
            const mdn::tools::Comparison n = mdn::tools::compare(clean, noisy);
            const mdn::tools::Comparison r = mdn::tools::compare(clean, result);
            std::printf("\tvolume_ratio_clean=%.6f\tvertex_distance_diag=%.6g\tnormal_error_deg=%.4f"
                        "\tnoisy_volume_ratio_clean=%.6f\tnoisy_vertex_distance_diag=%.6g"
                        "\tnoisy_normal_error_deg=%.4f",
                        r.volume_ratio, r.mean_vertex_distance / r.bbox_diagonal,
                        r.mean_normal_error_deg, n.volume_ratio,
                        n.mean_vertex_distance / n.bbox_diagonal, n.mean_normal_error_deg);
        }
        std::printf("\n");
        return 0;
    }
    std::printf("input             %s\n", shape.empty() ? input.c_str() : ("generated " + shape).c_str());
    std::printf("method            %s\n", method_name.c_str());
    std::printf("vertices          %zu\n", result.vertex_count());
    std::printf("triangles         %zu\n", result.triangle_count());
    std::printf("seconds           %.3f  (", seconds);
    for (std::size_t i = 0; i < progress.stage_seconds.size(); ++i)
        std::printf("%s%s %.3f", i ? ", " : "", progress.stage_seconds[i].first.c_str(),
                    progress.stage_seconds[i].second);
    std::printf(")\n");
    if (std::isfinite(vs_input.volume_ratio))
        std::printf("volume ratio      %.5f  (denoised / input)\n", vs_input.volume_ratio);
    else
        std::printf("volume ratio      n/a  (the input encloses no volume: an open or flat mesh)\n");
    std::printf("method noise      %.6g  (mean |v_input - v_denoised|; %.3e of the bbox diagonal)\n",
                vs_input.mean_vertex_distance, vs_input.mean_vertex_distance / vs_input.bbox_diagonal);
    if (noise_level > 0) {
        const mdn::tools::Comparison noisy_vs_clean = mdn::tools::compare(clean, noisy);
        const mdn::tools::Comparison result_vs_clean = mdn::tools::compare(clean, result);
        std::printf("against the clean mesh       noisy      denoised\n");
        std::printf("  volume ratio           %9.5f     %9.5f\n", noisy_vs_clean.volume_ratio,
                    result_vs_clean.volume_ratio);
        std::printf("  vertex distance / diag %9.3e     %9.3e\n",
                    noisy_vs_clean.mean_vertex_distance / noisy_vs_clean.bbox_diagonal,
                    result_vs_clean.mean_vertex_distance / result_vs_clean.bbox_diagonal);
        std::printf("  face normal error deg  %9.3f     %9.3f\n", noisy_vs_clean.mean_normal_error_deg,
                    result_vs_clean.mean_normal_error_deg);
    }
    return 0;
}
