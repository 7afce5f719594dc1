// meshdenoise: denoise a mesh file from the command line through the C API.
// Parameter flags are generated from the library's parameter table (introspection API), so
// --help and the accepted flags always match the library.
#include "tools/mesh_data.hpp"

#include <meshdenoise/meshdenoise.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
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

// Exit codes (docs/usage.md, "The command line"): what failed, for scripts that handle failures.
enum Exit { kUsage = 2, kInput = 3, kOutput = 4, kDenoise = 5 };

[[noreturn]] void fail(const std::string &message, Exit code = kUsage) {
    std::fprintf(stderr, "meshdenoise: %s\n", message.c_str());
    std::exit(code);
}

void check(mdn_status status, Exit code) {
    if (status != MDN_OK)
        fail(std::string(mdn_status_string(status)) + ": " + mdn_last_error(), code);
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

// The command line's own options, for --help and the man page alike.
struct OptionDoc {
    const char *flags, *meaning;
};
const OptionDoc kOptions[] = {
    {"-o, --output FILE", "write the denoised mesh"},
    {"--method NAME", "the denoiser (default: the library's, see below)"},
    {"--preset NAME", "start from a named preset of the method (e.g. paper)"},
    {"--subdivide K", "first split every triangle into 4, K times (scaling tests)"},
    {"--add-noise LEVEL", "first add Gaussian noise, sigma = LEVEL x mean edge length"},
    {"--noise-direction D", "isotropic (default: sigma per coordinate), normal (along the "
                            "vertex normals, like a scanner's depth noise) or scanner (depth "
                            "noise of six merged views: registration steps, grazing views "
                            "noisier, a few outliers)"},
    {"--seed S", "seed of --add-noise (default 1)"},
    {"--noisy-output FILE", "also write the noisy mesh"},
    {"--clean-output FILE", "also write the mesh before noise (the reference for "
                            "meshdenoise-eval)"},
    {"--generate SHAPE", "use a mesh made in code: box (sharp edges), sphere, torus, uvsphere "
                         "(latitude-longitude: thin triangles at the poles)"},
    {"-q, --quiet", "no progress bar"},
    {"--tsv", "print the summary as one line of tab-separated key=value"},
    {"--deviation-map MAP.ply", "also write the result with a per-vertex 'deviation' property "
                                "(signed distance moved along the input's vertex normal, float) "
                                "and vertex colours on a symmetric diverging scale (blue inwards, "
                                "white 0, red outwards; the range is printed and in a comment)"},
    {"--binary, --ascii", "the outputs' encoding for PLY and STL (default: the input's, else "
                          "binary STL and text PLY); OFF and OBJ are text"},
    {"--vertex-weights SRC", "per-vertex weights in [0, 1] (0 holds a vertex, 1 frees it): a "
                             "vertex property of the input PLY (e.g. confidence), or a text file "
                             "with one number per vertex"},
    {"--version", "the library's version"},
    {"--man-page", "print this manual as a man page (troff)"},
    {"--parameters-markdown", "print the parameter reference as Markdown (docs/parameters.md)"},
    {"-h, --help", "this help"},
};
const char kSynopsis[] = "meshdenoise INPUT [-o OUTPUT] [options] [--PARAMETER VALUE ...]\n"
                         "meshdenoise --generate SHAPE [-o OUTPUT] [options]";
const char kDescription[] =
    "Denoises a triangle mesh (OBJ, OFF, PLY, STL by extension) and prints a summary.";
const char kExitCodes[] = "0 done, 2 usage (options, parameters), 3 input (reading or "
                          "validating the mesh), 4 output (an output that cannot be written; "
                          "checked before any work), 5 denoise (the library's error)";

// Prints text wrapped at 79 columns, every line after the first indented by `indent`.
void print_wrapped(const std::string &text, std::size_t column, std::size_t indent) {
    std::size_t at = 0;
    while (at < text.size()) {
        std::size_t end = text.find(' ', at);
        if (end == std::string::npos) end = text.size();
        const std::size_t word = end - at;
        if (column > indent && column + 1 + word > 79) {
            std::printf("\n%*s", static_cast<int>(indent), "");
            column = indent;
        } else if (column > indent) {
            std::printf(" ");
            ++column;
        }
        std::printf("%.*s", static_cast<int>(word), text.c_str() + at);
        column += word;
        at = end + 1;
    }
    std::printf("\n");
}

void print_help() {
    std::printf("usage: ");
    for (const char *line = kSynopsis; *line;) {
        const char *end = std::strchr(line, '\n');
        const int length = end ? static_cast<int>(end - line) : static_cast<int>(std::strlen(line));
        std::printf("%s%.*s\n", line == kSynopsis ? "" : "       ", length, line);
        line += length + (end ? 1 : 0);
    }
    std::printf("\n");
    print_wrapped(kDescription, 0, 0);
    std::printf("\noptions:\n");
    for (const OptionDoc &option : kOptions) {
        std::printf("  %-21s", option.flags);
        const std::size_t width = std::strlen(option.flags);
        if (width > 21) std::printf("\n%23s", ""); // a long flag: its meaning on the next line
        print_wrapped(option.meaning, 23, 23);
    }
    std::printf("\nexit codes:");
    print_wrapped(kExitCodes, 11, 0);
    std::printf("\n");
    print_wrapped(std::string("methods and their parameters (--name value, '-' or '_' alike; "
                              "bounds and defaults from the library; default: the library's, ") +
                      mdn_method_name(mdn_default_method()) + "):",
                  0, 0);
    for_each_method([](const MethodInfo &method) {
        std::printf("\n  %s\n", method.name);
        for (const ParamInfo &p : method.params) {
            std::printf("    --%-20s %-6s ", p.name, type_name(p.type));
            if (p.type == MDN_PARAM_CHOICE) {
                std::printf("default %s, one of", p.options[static_cast<size_t>(p.default_value)]);
                for (const char *option : p.options)
                    std::printf(" %s", option);
            } else {
                std::printf("default %g, in [%g, %g]", p.default_value, p.lo, p.hi);
            }
            std::printf("\n        %s\n", p.description);
        }
        for (const char *preset : method.presets)
            std::printf("    preset: %s\n", preset);
    });
}

std::string number(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

// Text for a troff line: a leading dot or quote would start a request, a backslash an escape,
// and '-' must be \- to stay a minus (a flag) in every renderer.
std::string troff(const std::string &text) {
    std::string out;
    for (char c : text) {
        if (c == '\\')
            out += "\\e";
        else if (c == '-')
            out += "\\-";
        else
            out += c;
    }
    if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out.insert(0, "\\&");
    return out;
}

// The manual as a man(7) page: the same options, exit codes and parameter table as --help
// (CMake writes it to meshdenoise.1 at build time and installs it under share/man/man1).
void print_man_page() {
    std::printf(".TH MESHDENOISE 1 \"\" \"meshdenoise %s\" \"User Commands\"\n",
                mdn_version_string());
    std::printf(".SH NAME\nmeshdenoise \\- denoise a triangle mesh (gradient-field NLM, Taubin, "
                "Laplacian, bilateral)\n.SH SYNOPSIS\n");
    for (const char *line = kSynopsis; *line;) {
        const char *end = std::strchr(line, '\n');
        const std::string text(line, end ? end : line + std::strlen(line));
        std::printf(".B %s\n.br\n", troff(text).c_str());
        line += text.size() + (end ? 1 : 0);
    }
    std::printf(".SH DESCRIPTION\n%s\n.PP\nThe default method is \\fB%s\\fR. Every parameter "
                "of a method is a flag \\fB\\-\\-name value\\fR (with '_' or '\\-' alike); the "
                "table below is the "
                "library's own.\n.SH OPTIONS\n",
                troff(kDescription).c_str(), mdn_method_name(mdn_default_method()));
    for (const OptionDoc &option : kOptions)
        std::printf(".TP\n.B %s\n%s\n", troff(option.flags).c_str(), troff(option.meaning).c_str());
    std::printf(".SH PARAMETERS\n");
    for_each_method([](const MethodInfo &method) {
        std::printf(".SS %s\n", method.name);
        for (const ParamInfo &p : method.params) {
            std::printf(".TP\n.BI \"\\-\\-%s \" %s\n", troff(p.name).c_str(), type_name(p.type));
            if (p.type == MDN_PARAM_CHOICE) {
                std::printf("default %s, one of", p.options[static_cast<size_t>(p.default_value)]);
                for (const char *option : p.options)
                    std::printf(" %s", troff(option).c_str());
                std::printf(".\n");
            } else {
                std::printf("default %s, in [%s, %s].\n", troff(number(p.default_value)).c_str(),
                            troff(number(p.lo)).c_str(), troff(number(p.hi)).c_str());
            }
            std::printf("%s\n", troff(p.description).c_str());
        }
        for (const char *preset : method.presets)
            std::printf(".TP\n.B \\-\\-preset %s\na named preset of %s.\n", troff(preset).c_str(),
                        method.name);
    });
    std::printf(".SH EXIT STATUS\n%s.\n.SH SEE ALSO\nThe README (share/doc/meshdenoise/README.md) "
                "and the documents under docs/ there describe the methods, "
                "the C API and the bindings.\n",
                troff(kExitCodes).c_str());
}

// The parameter reference as Markdown: docs/parameters.md is this output, verbatim
// (tests/check_docs.sh fails when the two differ).
void print_markdown() {
    std::printf("# Parameters\n\n"
                "<!-- Generated from the library's parameter table by `meshdenoise "
                "--parameters-markdown`; do not edit. Regenerate with\n"
                "     build/src/tools/meshdenoise --parameters-markdown > docs/parameters.md -->"
                "\n\n"
                "Every parameter of every method, with its type, default and range, as the "
                "library defines\nthem. The default method is `%s`. A parameter is set by "
                "name: `mdn_params_set_int`,\n`mdn_params_set_double` or "
                "`mdn_params_set_choice` in C, `Params::set` in C++, a keyword\nargument in "
                "Python, `Params::set_int`/`set_double`/`set_choice` in Rust, `--name value` on "
                "the\ncommand line. A value outside its range is rejected, never clamped. "
                "Lengths are in mean edge\nlengths of the mesh, so results do not depend on "
                "its scale. A preset (`mdn_params_apply_preset`,\n`--preset`) resets every "
                "parameter to its default, then applies the preset's values.\n",
                mdn_method_name(mdn_default_method()));
    for_each_method([](const MethodInfo &method) {
        std::printf("\n## %s\n\n", method.name);
        if (!method.presets.empty()) {
            std::printf("Presets:");
            for (std::size_t i = 0; i < method.presets.size(); ++i)
                std::printf("%s `%s`", i ? "," : "", method.presets[i]);
            std::printf(".\n\n");
        }
        std::printf("| parameter | type | default | range | meaning |\n|---|---|---|---|---|\n");
        for (const ParamInfo &p : method.params) {
            std::printf("| `%s` | %s | ", p.name, type_name(p.type));
            if (p.type == MDN_PARAM_CHOICE) {
                std::printf("%s |", p.options[static_cast<size_t>(p.default_value)]);
                for (size_t c = 0; c < p.options.size(); ++c)
                    std::printf("%s%s", c ? ", " : " ", p.options[c]);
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

// The one number parser of every flag: the whole text must be a number (no trailing
// characters, no empty string), finite, and in range.
double parse_real(const std::string &flag, const char *text) {
    char *end = nullptr;
    errno = 0;
    const double v = std::strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        fail("--" + flag + " expects a number, got '" + text + "'");
    return v;
}

long long parse_integer(const std::string &flag, const char *text, long long lo = LLONG_MIN,
                        long long hi = LLONG_MAX) {
    char *end = nullptr;
    errno = 0;
    const long long v = std::strtoll(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE)
        fail("--" + flag + " expects an integer, got '" + text + "'");
    if (v < lo || v > hi)
        fail("--" + flag + " expects an integer in [" + std::to_string(lo) + ", " +
             std::to_string(hi) + "], got " + text);
    return v;
}

bool is_integer(const char *text) {
    char *end = nullptr;
    std::strtoll(text, &end, 10);
    return end != text && *end == '\0';
}

void set_parameter(mdn_params *params, const std::string &name, const char *value) {
    mdn_param_type type;
    if (mdn_params_type(params, name.c_str(), &type) != MDN_OK)
        fail("unknown option --" + name + " (" + mdn_last_error() + ")");
    if (type == MDN_PARAM_DOUBLE)
        check(mdn_params_set_double(params, name.c_str(), parse_real(name, value)), kUsage);
    else if (type == MDN_PARAM_INT || is_integer(value))
        check(mdn_params_set_int(params, name.c_str(), parse_integer(name, value)), kUsage);
    else
        check(mdn_params_set_choice(params, name.c_str(), value), kUsage);
}

// Progress callback state: the bar, and the seconds between reports, each charged to the
// stage named by the report that ends it (the library reports at the end of each work chunk).
struct ProgressState {
    bool bar = false;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), last = start,
                                          drawn{};
    std::vector<std::pair<std::string, double>> stage_seconds;
};

// The bar: fraction, stage, time so far and the time left at the average rate so far (shown
// once 2% is done, as the first reports come before the fraction means much).
void draw_bar(ProgressState &state, double fraction, const char *stage) {
    const auto now = std::chrono::steady_clock::now();
    if (fraction < 1.0 && now - state.drawn < std::chrono::milliseconds(100)) return;
    state.drawn = now;
    const double elapsed = std::chrono::duration<double>(now - state.start).count();
    const int width = 30, filled = static_cast<int>(fraction * width + 0.5);
    char eta[32] = "ETA --";
    if (fraction >= 1.0)
        std::snprintf(eta, sizeof eta, "done");
    else if (fraction >= 0.02)
        std::snprintf(eta, sizeof eta, "ETA %.0f s", elapsed * (1.0 - fraction) / fraction);
    std::fprintf(stderr, "\r[%.*s%*s] %3d%% %-11s %6.1f s, %-12s", filled,
                 "##############################", width - filled, "",
                 static_cast<int>(fraction * 100 + 0.5), stage, elapsed, eta);
}

int on_progress(void *user, double fraction, const char *stage) {
    auto *state = static_cast<ProgressState *>(user);
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - state->last).count();
    state->last = now;
    auto found = std::find_if(state->stage_seconds.begin(), state->stage_seconds.end(),
                              [&](const auto &entry) { return entry.first == stage; });
    if (found == state->stage_seconds.end())
        state->stage_seconds.emplace_back(stage, elapsed);
    else
        found->second += elapsed;
    if (state->bar) draw_bar(*state, fraction, stage);
    return 0;
}

MeshData generate(const std::string &shape) {
    if (std::optional<MeshData> mesh = mdn::tools::generated_shape(shape)) return *mesh;
    fail("unknown shape '" + shape + "' (box, sphere, torus, uvsphere)");
}

// Everything the command line asks for.
struct Request {
    std::string input, output, noisy_output, clean_output, method_name, preset, shape;
    std::string vertex_weights;        // a PLY vertex property of the input, or a text file
    std::string deviation_map;         // --deviation-map: a PLY path
    std::optional<bool> binary_output; // --binary / --ascii; none = like the input
    double noise_level = 0.0;
    mdn::tools::NoiseDirection noise_direction = mdn::tools::NoiseDirection::Isotropic;
    int subdivisions = 0;
    unsigned long long seed = 1;
    bool quiet = false, tsv = false;
    std::vector<std::pair<std::string, std::string>> settings; // --PARAMETER VALUE, in order
};

// Parses argv; --help and --parameters-markdown print and exit here.
Request parse(int argc, char **argv) {
    Request r;
    r.method_name = mdn_method_name(mdn_default_method());
    for (int i = 1; i < argc; ++i) {
        // Long options and parameters in either spelling: --stop-ratio is --stop_ratio,
        // --vertex_weights is --vertex-weights (the options use '-', the parameters '_').
        std::string arg = argv[i];
        if (arg.rfind("--", 0) == 0) std::replace(arg.begin() + 2, arg.end(), '_', '-');
        std::string flag = arg.rfind("--", 0) == 0 ? arg.substr(2) : arg;
        auto value = [&]() -> const char * {
            if (i + 1 >= argc) fail("option " + arg + " needs a value");
            return argv[++i];
        };
        if (arg == "-h" || arg == "--help") {
            print_help();
            std::exit(0);
        } else if (arg == "--version") {
            std::printf("meshdenoise %s\nkernels %s\n", mdn_version_string(), mdn_isa());
            std::exit(0);
        } else if (arg == "--man-page") {
            print_man_page();
            std::exit(0);
        } else if (arg == "--parameters-markdown") {
            print_markdown();
            std::exit(0);
        } else if (arg == "-o" || arg == "--output")
            r.output = value();
        else if (arg == "--method")
            r.method_name = value();
        else if (arg == "--preset")
            r.preset = value();
        else if (arg == "--add-noise")
            r.noise_level = parse_real(flag, value());
        else if (arg == "--noise-direction") {
            const std::string d = value();
            if (d == "isotropic")
                r.noise_direction = mdn::tools::NoiseDirection::Isotropic;
            else if (d == "normal")
                r.noise_direction = mdn::tools::NoiseDirection::Normal;
            else if (d == "scanner")
                r.noise_direction = mdn::tools::NoiseDirection::Scanner;
            else
                fail("--noise-direction expects isotropic, normal or scanner, got '" + d + "'");
        } else if (arg == "--subdivide")
            r.subdivisions = static_cast<int>(parse_integer(flag, value(), 0, 8));
        else if (arg == "--seed")
            r.seed = static_cast<unsigned long long>(parse_integer(flag, value(), 0, LLONG_MAX));
        else if (arg == "--noisy-output")
            r.noisy_output = value();
        else if (arg == "--clean-output")
            r.clean_output = value();
        else if (arg == "--generate")
            r.shape = value();
        else if (arg == "-q" || arg == "--quiet")
            r.quiet = true;
        else if (arg == "--binary")
            r.binary_output = true;
        else if (arg == "--ascii")
            r.binary_output = false;
        else if (arg == "--vertex-weights") {
            r.vertex_weights = value();
            if (r.vertex_weights.empty())
                fail("--vertex-weights needs a source: a vertex property of the input PLY or a "
                     "file of numbers, got ''");
        } else if (arg == "--tsv") {
            r.tsv = true;
        } else if (arg == "--deviation-map") {
            r.deviation_map = value();
            if (mdn::tools::lower_extension(r.deviation_map) != "ply")
                fail("--deviation-map writes a PLY file (vertex properties and colours), got '" +
                     r.deviation_map + "'");
        } else if (arg.rfind("--", 0) == 0) {
            std::replace(flag.begin(), flag.end(), '-', '_');
            r.settings.emplace_back(flag, value());
        } else if (r.input.empty())
            r.input = arg;
        else
            fail("unexpected argument '" + arg + "' (see --help)");
    }
    if (r.input.empty() == r.shape.empty())
        fail("give one input file or --generate SHAPE (see --help)");
    if (!(r.noise_level >= 0.0)) fail("--add-noise expects a level >= 0");
    return r;
}

// The meshes of one run: the reference, its noisy copy (the input) and the result.
struct Outcome {
    MeshData clean, noisy, result;
    mdn::tools::FileInfo file;   // what the input file held besides the mesh
    std::vector<double> weights; // --vertex-weights, one per vertex
    double seconds = 0.0;
    double read_seconds = 0.0, write_seconds = 0.0; // the input file, the -o output
    double noise_sigma = 0.0;      // the library's estimate on the input (mdn_mesh_estimate_noise)
    std::vector<double> deviation; // per vertex, signed along the input's normal (mesh_data.hpp)
    ProgressState progress;
};

// --vertex-weights: a vertex property of the input PLY, else a text file of numbers.
std::vector<double> vertex_weights(const Request &r, const Outcome &o) {
    if (const mdn::tools::VertexProperty *property = o.file.property(r.vertex_weights))
        return property->values;
    std::ifstream in(r.vertex_weights);
    if (!in)
        fail("--vertex-weights: '" + r.vertex_weights +
                 "' is neither a vertex property of the input nor a readable file",
             kInput);
    std::vector<double> weights;
    std::string token;
    while (in >> token) {
        char *end = nullptr;
        const double w = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0')
            fail("--vertex-weights: '" + token + "' in '" + r.vertex_weights +
                     "' is not a number (value " + std::to_string(weights.size()) + ")",
                 kInput);
        weights.push_back(w);
    }
    if (weights.size() != o.clean.vertex_count())
        fail("--vertex-weights: '" + r.vertex_weights + "' holds " +
                 std::to_string(weights.size()) + " numbers for " +
                 std::to_string(o.clean.vertex_count()) + " vertices",
             kInput);
    return weights;
}

// The largest |deviation|: the colour scale's half range.
double deviation_range(const std::vector<double> &deviation) {
    double range = 0.0;
    for (double d : deviation)
        range = std::max(range, std::abs(d));
    return range;
}

// --deviation-map: the result as PLY with what a PLY input held (its own colours and any
// deviation replaced), a float 'deviation' and the scale's colours, the scale in a comment.
void write_deviation_map(const Request &r, const Outcome &o, std::optional<bool> binary) {
    mdn::tools::FileInfo map;
    if (o.file.format == "ply") map = o.file;
    map.format = "ply";
    std::vector<mdn::tools::VertexProperty> kept;
    for (mdn::tools::VertexProperty &p : map.vertex_properties)
        if (p.name != "red" && p.name != "green" && p.name != "blue" && p.name != "deviation")
            kept.push_back(std::move(p));
    map.vertex_properties = std::move(kept);
    const double range = deviation_range(o.deviation);
    const std::size_t n = o.result.vertex_count();
    map.vertex_properties.push_back({"deviation", "float", o.deviation});
    for (const char *channel : {"red", "green", "blue"})
        map.vertex_properties.push_back({channel, "uchar", std::vector<double>(n)});
    const std::size_t first = map.vertex_properties.size() - 3;
    for (std::size_t v = 0; v < n; ++v) {
        const std::array<std::uint8_t, 3> colour =
            mdn::tools::deviation_colour(o.deviation[v], range);
        for (std::size_t c = 0; c < 3; ++c)
            map.vertex_properties[first + c].values[v] = colour[c];
    }
    char comment[160];
    std::snprintf(comment, sizeof comment,
                  "comment deviation colours: blue -%.9g, white 0, red +%.9g (model units)", range,
                  range);
    map.comments.emplace_back(comment);
    try {
        mdn::tools::write_mesh(r.deviation_map, o.result, binary, &map);
    } catch (const std::exception &e) {
        fail(e.what(), kOutput);
    }
}

// p50, p95, p99 and max of |deviation|.
std::array<double, 4> deviation_percentiles(const std::vector<double> &deviation) {
    std::vector<double> sizes(deviation.size());
    for (std::size_t v = 0; v < sizes.size(); ++v)
        sizes[v] = std::abs(deviation[v]);
    std::sort(sizes.begin(), sizes.end());
    const auto at = [&](double q) {
        return sizes.empty()
                   ? 0.0
                   : sizes[std::min(sizes.size() - 1, static_cast<std::size_t>(q * sizes.size()))];
    };
    return {at(0.5), at(0.95), at(0.99), sizes.empty() ? 0.0 : sizes.back()};
}

Outcome run(const Request &r) {
    mdn_method method;
    check(mdn_method_from_name(r.method_name.c_str(), &method), kUsage);
    ParamsHandle params;
    check(mdn_params_create(method, &params.params), kUsage);
    if (!r.preset.empty()) check(mdn_params_apply_preset(params.params, r.preset.c_str()), kUsage);
    // Every output is checked before any work: a typo in an extension or directory must not
    // cost a whole denoise.
    for (const std::string *path : {&r.output, &r.clean_output, &r.noisy_output, &r.deviation_map})
        if (!path->empty()) {
            std::string problem = mdn::tools::cannot_write_mesh(*path);
            if (problem.empty() && r.binary_output == true &&
                !mdn::tools::has_binary_form(mdn::tools::lower_extension(*path)))
                problem = "--binary: '" + *path + "' is a text format (PLY and STL have binary)";
            if (!problem.empty()) fail(problem, kOutput);
        }
    for (const auto &[name, value] : r.settings)
        set_parameter(params.params, name, value.c_str());

    Outcome o;
    try {
        const auto reading = std::chrono::steady_clock::now();
        o.clean = r.shape.empty() ? mdn::tools::read_mesh(r.input, &o.file) : generate(r.shape);
        o.read_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - reading).count();
        if (!r.vertex_weights.empty()) o.weights = vertex_weights(r, o);
        for (int k = 0; k < r.subdivisions; ++k)
            mdn::tools::subdivide_midpoints(o.clean);
        o.noisy = o.clean;
        if (r.noise_level > 0)
            mdn::tools::add_gaussian_noise(o.noisy, r.noise_level, r.seed, r.noise_direction);
    } catch (const std::bad_alloc &) {
        fail("out of memory while preparing the mesh", kInput);
    } catch (const std::exception &e) {
        fail(e.what(), kInput);
    }
    // Binary in, binary out, unless --binary or --ascii says otherwise.
    const std::optional<bool> binary = r.binary_output ? r.binary_output
                                       : o.file.binary ? std::optional<bool>(true)
                                                       : std::nullopt;
    // The file's other data (colours, texture coordinates, scalar properties) go with the mesh
    // into every output that can hold them; a note names what cannot.
    auto write = [&](const std::string &path, const MeshData &data) {
        if (path.empty()) return;
        try {
            const bool can = mdn::tools::has_binary_form(mdn::tools::lower_extension(path));
            mdn::tools::write_mesh(path, data, can ? binary : std::nullopt, &o.file);
        } catch (const std::exception &e) {
            fail(e.what(), kOutput);
        }
        const std::string left_out =
            mdn::tools::attributes_left_out(mdn::tools::lower_extension(path), data, o.file);
        if (!left_out.empty() && !r.quiet)
            std::fprintf(stderr, "meshdenoise: note: %s: not written: %s\n", path.c_str(),
                         left_out.c_str());
    };
    write(r.clean_output, o.clean);
    write(r.noisy_output, o.noisy);

    MeshHandle mesh;
    check(mdn_mesh_create(o.noisy.xyz.data(), o.noisy.vertex_count(), o.noisy.triangles.data(),
                          o.noisy.triangle_count(), &mesh.mesh),
          kInput);
    check(mdn_mesh_estimate_noise(mesh.mesh, &o.noise_sigma), kDenoise);
    if (!o.weights.empty())
        check(mdn_mesh_set_vertex_weights(mesh.mesh, o.weights.data(), o.weights.size()), kInput);
    o.progress.bar = !r.quiet && isatty(STDERR_FILENO);
    const auto start = o.progress.start = o.progress.last = std::chrono::steady_clock::now();
    const mdn_status status = mdn_denoise(mesh.mesh, params.params, on_progress, &o.progress);
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (o.progress.bar) std::fprintf(stderr, "\n");
    check(status, kDenoise);

    o.result = o.noisy;
    check(mdn_mesh_get_vertices(mesh.mesh, o.result.xyz.data(), o.result.vertex_count()), kDenoise);
    const auto writing = std::chrono::steady_clock::now();
    write(r.output, o.result);
    o.write_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - writing).count();
    o.deviation = mdn::tools::signed_deviation(o.noisy, o.result);
    if (!r.deviation_map.empty()) write_deviation_map(r, o, binary);
    return o;
}

void print_tsv(const Request &r, const Outcome &o) {
    const mdn::tools::Comparison vs_input = mdn::tools::compare(o.noisy, o.result);
    std::printf("method=%s\tvertices=%zu\ttriangles=%zu\tseconds=%.4f\tvolume_ratio_input=%.6f"
                "\tmethod_noise=%.6g\tmethod_noise_diag=%.6g",
                r.method_name.c_str(), o.result.vertex_count(), o.result.triangle_count(),
                o.seconds, vs_input.volume_ratio, vs_input.mean_vertex_distance,
                vs_input.mean_vertex_distance / vs_input.bbox_diagonal);
    for (const auto &[stage, stage_seconds] : o.progress.stage_seconds)
        std::printf("\tseconds_%s=%.4f", stage.c_str(), stage_seconds);
    std::printf("\tread_seconds=%.4f\twrite_seconds=%.4f\tkernels=%s", o.read_seconds,
                o.write_seconds, mdn_isa());
    const std::array<double, 4> deviation = deviation_percentiles(o.deviation);
    const double edge = mdn::tools::mean_edge_length(o.noisy);
    const char *names[] = {"p50", "p95", "p99", "max"};
    for (std::size_t k = 0; k < 4; ++k)
        std::printf("\tdeviation_%s=%.6g\tdeviation_%s_edges=%.4f", names[k], deviation[k],
                    names[k], edge > 0 ? deviation[k] / edge : 0.0);
    std::printf("\tnoise_sigma=%.6g\tnoise_sigma_edges=%.4f", o.noise_sigma,
                o.noise_sigma / mdn::tools::mean_edge_length(o.noisy));
    if (r.noise_level > 0) {
        const mdn::tools::Comparison n = mdn::tools::compare(o.clean, o.noisy);
        const mdn::tools::Comparison d = mdn::tools::compare(o.clean, o.result);
        std::printf("\tvolume_ratio_clean=%.6f\tvertex_distance_diag=%.6g\tnormal_error_deg=%.4f"
                    "\tnoisy_volume_ratio_clean=%.6f\tnoisy_vertex_distance_diag=%.6g"
                    "\tnoisy_normal_error_deg=%.4f",
                    d.volume_ratio, d.mean_vertex_distance / d.bbox_diagonal,
                    d.mean_normal_error_deg, n.volume_ratio,
                    n.mean_vertex_distance / n.bbox_diagonal, n.mean_normal_error_deg);
    }
    std::printf("\n");
}

void print_summary(const Request &r, const Outcome &o) {
    const mdn::tools::Comparison vs_input = mdn::tools::compare(o.noisy, o.result);
    std::printf("input             %s\n",
                r.shape.empty() ? r.input.c_str() : ("generated " + r.shape).c_str());
    std::printf("method            %s\n", r.method_name.c_str());
    std::printf("vertices          %zu\n", o.result.vertex_count());
    std::printf("triangles         %zu\n", o.result.triangle_count());
    std::printf("seconds           %.3f  (", o.seconds);
    for (std::size_t i = 0; i < o.progress.stage_seconds.size(); ++i)
        std::printf("%s%s %.3f", i ? ", " : "", o.progress.stage_seconds[i].first.c_str(),
                    o.progress.stage_seconds[i].second);
    std::printf(")\n");
    if (!r.input.empty() || !r.output.empty())
        std::printf("file seconds      read %.3f, write %.3f\n", o.read_seconds, o.write_seconds);
    std::printf("noise estimate    %.6g  (%.3f mean edge lengths of the input)\n", o.noise_sigma,
                o.noise_sigma / mdn::tools::mean_edge_length(o.noisy));
    if (std::isfinite(vs_input.volume_ratio))
        std::printf("volume ratio      %.5f  (denoised / input)\n", vs_input.volume_ratio);
    else
        std::printf(
            "volume ratio      n/a  (the input encloses no volume: an open or flat mesh)\n");
    std::printf(
        "method noise      %.6g  (mean |v_input - v_denoised|; %.3e of the bbox diagonal)\n",
        vs_input.mean_vertex_distance, vs_input.mean_vertex_distance / vs_input.bbox_diagonal);
    const std::array<double, 4> deviation = deviation_percentiles(o.deviation);
    const double edge = mdn::tools::mean_edge_length(o.noisy);
    std::printf("deviation         p50 %.4g, p95 %.4g, p99 %.4g, max %.4g  (|moved along the "
                "input's normal|)\n",
                deviation[0], deviation[1], deviation[2], deviation[3]);
    if (edge > 0)
        std::printf("                  p50 %.3f, p95 %.3f, p99 %.3f, max %.3f mean edges\n",
                    deviation[0] / edge, deviation[1] / edge, deviation[2] / edge,
                    deviation[3] / edge);
    if (!r.deviation_map.empty())
        std::printf("deviation map     %s  (blue -%.4g, white 0, red +%.4g)\n",
                    r.deviation_map.c_str(), deviation_range(o.deviation),
                    deviation_range(o.deviation));
    if (r.noise_level > 0) {
        const mdn::tools::Comparison n = mdn::tools::compare(o.clean, o.noisy);
        const mdn::tools::Comparison d = mdn::tools::compare(o.clean, o.result);
        std::printf("against the clean mesh       noisy      denoised\n");
        std::printf("  volume ratio           %9.5f     %9.5f\n", n.volume_ratio, d.volume_ratio);
        std::printf("  vertex distance / diag %9.3e     %9.3e\n",
                    n.mean_vertex_distance / n.bbox_diagonal,
                    d.mean_vertex_distance / d.bbox_diagonal);
        std::printf("  face normal error deg  %9.3f     %9.3f\n", n.mean_normal_error_deg,
                    d.mean_normal_error_deg);
    }
}

} // namespace

int main(int argc, char **argv) {
    const Request request = parse(argc, argv);
    const Outcome outcome = run(request);
    if (request.tsv)
        print_tsv(request, outcome);
    else
        print_summary(request, outcome);
    return 0;
}
