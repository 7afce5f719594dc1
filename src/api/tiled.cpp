#include "api/tiled.hpp"

#include "core/denoise.hpp"
#include "geometry/measures.hpp"
#include "geometry/noise_estimate.hpp"
#include "methods/gradient_nlm.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace mdn {
namespace {

// Reach of one round beyond its search window: a face's gradient and its frame normal read the
// faces sharing a vertex with it, about two edges from the window's edge.
constexpr double kRoundReach = 2.0;
// The descriptor's data: two rings around the face's corners.
constexpr double kPatchRings = 2.0;
// The least halo: where the Poisson solve's coupling to the held rim has died down
// (bench/results/tiles.md).
constexpr double kSolveMargin = 4.0;
// The parameters in mean edge lengths.
constexpr const char *kLengths[] = {"search_radius", "patch_radius", "spread_floor"};

const gradient_nlm::Options &options_of(const ParamSet &params) {
    if (params.spec().id != MDN_METHOD_GRADIENT_NLM)
        throw Error(MDN_ERROR_INVALID_ARGUMENT,
                    std::string("tiled denoising supports method gradient-nlm, not ") +
                        params.spec().name);
    return std::any_cast<const gradient_nlm::Options &>(params.options());
}

// Tiles share the first round's smoothing decision (plan_tiles); a later round's, from the
// fraction of folded faces, would be each tile's own, so tiles make none (a seam between tiles
// that decided differently would show).
ParamSet without_later_domains(ParamSet params) {
    params.set_double("domain_fold_fraction", 1.0);
    return params;
}

// params with its lengths in mean edge lengths multiplied by scale.
ParamSet scaled_lengths(const ParamSet &params, double scale) {
    ParamSet result = params;
    for (const char *name : kLengths)
        result.set_double(name, params.value(name) * scale);
    return result;
}

} // namespace

int calibrated_rounds(const Mesh &mesh, const ParamSet &params, const std::vector<double> &weights,
                      const Tile &tile, double length_scale, Progress &progress) {
    Mesh piece = tile_mesh(tile, mesh.positions);
    gradient_nlm::Options options =
        options_of(without_later_domains(scaled_lengths(params, length_scale)));
    gradient_nlm::RunRecord record;
    options.record = &record;
    denoise(piece, params.spec().bind(options), tile_weights(tile, weights), progress);
    return record.rounds;
}

// Whether the plan measures the whole mesh's noise for the fusion's model (tile_params).
bool PlanFacts::wants_noise(const gradient_nlm::Options &options, double mean_edge) {
    return options.shape == gradient_nlm::Shape::Auto && !(options.noise_level > 0.0) &&
           mean_edge > 0.0;
}

TileFacts tile_facts(const Mesh &mesh, const Tile &tile, const ParamSet &params,
                     const std::vector<double> &weights, double mean_edge, int whole_vertex_count,
                     int core_first) {
    const gradient_nlm::Options &options = options_of(params);
    const Mesh piece = tile_mesh(tile, mesh.positions);
    TileFacts facts{mean_edge / mean_edge_length(piece, piece.positions), {}, {}, true};
    if (options.domain_until_unfolded) {
        VertexMask fixed = fixed_vertices(piece.topology, options.fix_boundary);
        const std::vector<double> w = tile_weights(tile, weights);
        for (std::size_t v = 0; v < w.size(); ++v)
            if (w[v] == 0.0) fixed[v] = 1;
        std::vector<std::uint8_t> counted(piece.triangles.size());
        for (std::size_t t = 0; t < counted.size(); ++t)
            for (int corner : piece.triangles[t])
                if (corner < tile.core) counted[t] = 1;
        facts.folded =
            gradient_nlm::domain_fold_checks(piece, piece.positions, fixed, options, counted);
    }
    for (int i = 0; i < tile.core; ++i)
        if (mesh.topology.vertex_flags[static_cast<std::size_t>(tile.vertices[i])] &
            (kVertexBoundary | kVertexNonManifold))
            facts.closed = false;
    if (PlanFacts::wants_noise(options, mean_edge)) {
        // The whole mesh's samples that fall in the core, measured on the tile (core first).
        std::vector<int> sampled =
            noise_sample_vertices(whole_vertex_count, core_first, core_first + tile.core);
        for (int &v : sampled)
            v -= core_first;
        facts.noise_samples = NoiseEstimator(piece, 1, std::move(sampled)).samples(piece.positions);
    }
    return facts;
}

PlanFacts::PlanFacts(const ParamSet &params, double mean_edge)
    : options_(options_of(params)), mean_edge_(mean_edge),
      folded_(static_cast<std::size_t>(options_.domain_smoothing), 0) {}

void PlanFacts::add(TileFacts &&facts) {
    for (std::size_t step = 0; step < facts.folded.size(); ++step)
        folded_[step] |= facts.folded[step];
    noise_samples_.insert(noise_samples_.end(), facts.noise_samples.begin(),
                          facts.noise_samples.end());
    closed_ = closed_ && facts.closed;
}

void PlanFacts::finish(TilePlan &plan) const {
    // A deviation limit wins: the tiles hold their vertices to it, an offset afterwards would not.
    plan.correct_volume = options_.preserve_volume && closed_ && !(options_.max_deviation > 0.0);
    if (wants_noise(options_, mean_edge_))
        plan.noise_level = noise_sigma_of_samples(noise_samples_) / mean_edge_;
    plan.domain_steps = options_.domain_smoothing;
    if (options_.domain_until_unfolded) {
        const auto first_unfolded = std::find(folded_.begin(), folded_.end(), 0);
        plan.domain_steps = static_cast<int>(first_unfolded - folded_.begin());
    }
}

double halo_width_for(const ParamSet &params) {
    const gradient_nlm::Options &o = options_of(params);
    double first_round = o.search_radius + kRoundReach;
    if (o.patch_similarity) first_round += o.patch_radius + kPatchRings;
    return std::max(first_round + o.domain_smoothing, kSolveMargin);
}

const gradient_nlm::Options &tiled_options(const ParamSet &params, int tile_vertices,
                                           double halo_width) {
    const gradient_nlm::Options &options = options_of(params);
    if (tile_vertices < 1)
        throw Error(MDN_ERROR_INVALID_ARGUMENT,
                    "tile_vertices must be at least 1, got " + std::to_string(tile_vertices));
    if (!(halo_width >= 0.0) || !std::isfinite(halo_width))
        throw Error(MDN_ERROR_INVALID_ARGUMENT,
                    "halo_width must be finite and >= 0, got " + std::to_string(halo_width));
    return options;
}

TilePlan plan_tiles(const Mesh &mesh, const ParamSet &params, const std::vector<double> &weights,
                    int tile_vertices, double halo_width, Progress &progress) {
    const gradient_nlm::Options &options = tiled_options(params, tile_vertices, halo_width);
    TilePlan plan;
    const std::vector<int> cores = tile_cores(mesh, tile_vertices);
    const std::size_t count = cores.size() - 1;
    TileBuilder builder(mesh);
    const double mean_edge = mean_edge_length(mesh, mesh.positions);
    plan.rounds = options.iterations;
    if (count == 1) { // the tile is the whole mesh: the whole-mesh run itself
        plan.tiles.push_back(builder.build(cores[0], cores[1], 0.0));
        plan.length_scale.push_back(1.0);
        progress.report(1.0, "plan");
        return plan;
    }
    if (plan.rounds == 0) {
        const std::size_t middle = count / 2;
        const Tile probe =
            builder.build(cores[middle], cores[middle + 1], halo_width_for(params) * mean_edge);
        const double scale =
            tile_facts(mesh, probe, params, weights, mean_edge, mesh.vertex_count(), cores[middle])
                .length_scale;
        plan.rounds = calibrated_rounds(mesh, params, weights, probe, scale, progress);
    }
    plan.halo_width = halo_width > 0.0 ? halo_width : halo_width_for(params);
    PlanFacts facts(params, mean_edge);
    for (std::size_t k = 0; k < count; ++k) {
        plan.tiles.push_back(builder.build(cores[k], cores[k + 1], plan.halo_width * mean_edge));
        TileFacts tile = tile_facts(mesh, plan.tiles.back(), params, weights, mean_edge,
                                    mesh.vertex_count(), cores[k]);
        plan.length_scale.push_back(tile.length_scale);
        facts.add(std::move(tile));
        progress.report(static_cast<double>(k + 1) / count, "plan");
    }
    facts.finish(plan);
    return plan;
}

ParamSet tile_params(const TilePlan &plan, const ParamSet &params, std::size_t tile) {
    ParamSet result = scaled_lengths(params, plan.length_scale[tile]);
    if (plan.length_scale.size() > 1) result = without_later_domains(result);
    result.set_int("iterations", plan.rounds);
    if (plan.noise_level > 0.0) result.set_double("noise_level", plan.noise_level);
    if (plan.domain_steps >= 0) {
        result.set_int("domain_smoothing", plan.domain_steps);
        result.set_int("domain_until_unfolded", 0);
    }
    return result;
}

std::vector<double> tile_weights(const Tile &tile, const std::vector<double> &weights) {
    std::vector<double> result(tile.vertices.size(), 1.0);
    if (!weights.empty())
        for (std::size_t i = 0; i < result.size(); ++i)
            result[i] = weights[static_cast<std::size_t>(tile.vertices[i])];
    for (std::size_t i = result.size() - static_cast<std::size_t>(tile.rim); i < result.size(); ++i)
        result[i] = 0.0;
    return result;
}

TileOutcome tile_outcome(const Triangles &triangles, int core, const Points &input,
                         const Points &result, const std::vector<double> &weights) {
    Tile whole;
    whole.vertices.resize(static_cast<std::size_t>(result.rows()));
    std::iota(whole.vertices.begin(), whole.vertices.end(), 0);
    whole.triangles.assign(triangles.begin(), triangles.end());
    const Mesh mesh = tile_mesh(whole, result);
    TileOutcome outcome;
    outcome.normals.resize(static_cast<std::size_t>(core));
    for (int v = 0; v < core; ++v) {
        // Twice the vertex's fan of area vectors: along its normal, and a move of the vertex by
        // d along it changes the volume by d |fan| / 6.
        const Vec3 fan = fan_area_vector(mesh, result, v);
        const double norm = fan.norm();
        outcome.normals[static_cast<std::size_t>(v)] = norm > 0.0 ? Vec3(fan / norm) : Vec3::Zero();
        if (weights.empty() || weights[static_cast<std::size_t>(v)] != 0.0)
            outcome.volume.rate += norm / 6.0;
    }
    for (const Triangle &t : triangles)
        if (t[0] < core) // else another tile's
            outcome.volume.input +=
                volume6(point(input, t[0]), point(input, t[1]), point(input, t[2]));
    return outcome;
}

double volume_offset(const std::vector<TileVolume> &volumes) {
    TileVolume total;
    for (const TileVolume &v : volumes) {
        total.input += v.input;
        total.result += v.result;
        total.rate += v.rate;
    }
    if (!(total.rate > 0.0)) return 0.0;
    const double offset = (total.input - total.result) / 6.0 / total.rate;
    return std::isfinite(offset) ? offset : 0.0;
}

} // namespace mdn
