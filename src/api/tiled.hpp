// Tiled denoising (issue #16), the method's side of it: how wide a halo a method's support
// needs, which parameters every tile must share so that tiles decide like the whole-mesh run,
// and the plan that puts the tiles (core/tiling.hpp) and those parameters together.
#pragma once

#include "api/params.hpp"
#include "core/progress.hpp"
#include "core/tiling.hpp"
#include "methods/gradient_nlm.hpp"

#include <cstdint>

#include <vector>

namespace mdn {

struct TilePlan {
    std::vector<Tile> tiles;
    // Per tile: the whole mesh's mean edge length over the tile's own. Lengths in mean edge
    // lengths are multiplied by it, so each tile's windows have the whole-mesh run's size.
    std::vector<double> length_scale;
    int rounds = 0; // the rounds every tile runs; 0 = adaptive (a single tile)
    // The domain smoothing steps of the whole mesh's run, which tiles make without their own
    // fold check; -1 = not pinned (a single tile).
    int domain_steps = -1;
    double halo_width = 0.0; // in mean edge lengths of the whole mesh
    // The whole mesh's noise in its mean edges, for the fusion's model in every tile (0 = each
    // measures its own: a single tile, or a noise_level given).
    double noise_level = 0.0;
    // Whether the stitched result gets the whole mesh's volume correction (volume_offset): a
    // whole-mesh run of a closed mesh with preserve_volume restores its input volume after the
    // last solve; tiles, open, cannot.
    bool correct_volume = false;
};

// A tile's part in the whole mesh's volume correction: the signed volumes (x 6) of the input
// and of the stitched result over the triangles it owns (first corner in its core: each
// triangle is one tile's; the result's from the stitched positions, its halo corners' from the
// tiles that own them), and the rate at which moving its free core vertices along their
// normals changes the volume (a sixth of each one's fan of area vectors: a Newton step, where
// restore_volume takes the free area); and its core's unit normals of its result
// (area-weighted, from the tile's own result: the correction's directions, and the normals a
// file's result gets).
struct TileVolume {
    double input = 0.0, result = 0.0, rate = 0.0;
};

// Six times the signed volume of the tetrahedron of a triangle and the origin.
inline double volume6(const Vec3 &a, const Vec3 &b, const Vec3 &c) { return a.dot(b.cross(c)); }
struct TileOutcome {
    TileVolume volume;
    Vec3Array normals;
};

// The outcome but the volume of the stitched result (which needs the other tiles' cores):
// triangles in tile-local indices (core vertices first); input and result: the tile's vertices'
// positions in tile order; weights: the caller's weights in tile order (0 = fixed), empty = none.
TileOutcome tile_outcome(const Triangles &triangles, int core, const Points &input,
                         const Points &result, const std::vector<double> &weights);

// The common offset along the normals that gives the stitched result the input's volume:
// (sum of inputs - sum of results) / 6 / sum of rates, over the tiles in order; 0 when no
// vertex is free.
double volume_offset(const std::vector<TileVolume> &volumes);

// The halo a run with params needs, in mean edge lengths: what the first round reads (its
// search window, search_radius, whose faces' gradients and frame normals reach two more edges;
// with patch_similarity also patch_radius and the descriptor's two rings) and its domain
// smoothing (one edge per step), at least the margin where the Poisson solve's coupling to the
// held rim has died down. Later rounds reach further in principle, but each moves the surface
// far less than the first, and measured, a wider halo no longer brings a tile closer to the
// whole-mesh run (bench/halo_reach.py on training meshes: bench/results/halo_reach.md; the
// difference that remains has other causes, docs/scale.md "Tiles").
double halo_width_for(const ParamSet &params);

// The options of a tiled run with params, once the arguments every plan takes are checked:
// gradient-nlm only, tile_vertices >= 1, halo_width finite and >= 0 (MDN_ERROR_INVALID_ARGUMENT).
const gradient_nlm::Options &tiled_options(const ParamSet &params, int tile_vertices,
                                           double halo_width);

// Plans the tiles of mesh (gradient-nlm only: MDN_ERROR_INVALID_ARGUMENT otherwise) with at
// most tile_vertices core vertices each. halo_width: in mean edge lengths, 0 = halo_width_for.
// weights: the caller's vertex weights in internal order, or empty. An adaptive run
// (iterations 0) of more than one tile is given a fixed round count: the count the adaptive
// rule chooses on the middle tile (a calibration run, reported to progress), so that all tiles
// stop together. The domain smoothing's stop (domain_until_unfolded) is decided
// for the whole mesh from the fold checks of every tile's core faces.
TilePlan plan_tiles(const Mesh &mesh, const ParamSet &params, const std::vector<double> &weights,
                    int tile_vertices, double halo_width, Progress &progress);

// What the plan measures on each tile's own mesh (mesh: the whole mesh, or a region of it in the
// whole mesh's vertex order with every vertex of the tile and its neighbours).
struct TileFacts {
    double length_scale;               // the whole mesh's mean edge over the tile's
    std::vector<std::uint8_t> folded;  // gradient_nlm::domain_fold_checks of its core faces
    std::vector<double> noise_samples; // the whole mesh's noise samples in the core
    bool closed = true;                // no core vertex on a boundary or non-manifold edge
};

// tile's facts; whole_vertex_count: the whole mesh's vertices; core_first: the whole mesh's
// index of the tile's first core vertex (the noise samples are the whole mesh's, taken where
// they fall in the core and measured on the tile: an estimate that any plan of the same tiles
// reproduces, whether it holds the whole mesh or not).
TileFacts tile_facts(const Mesh &mesh, const Tile &tile, const ParamSet &params,
                     const std::vector<double> &weights, double mean_edge, int whole_vertex_count,
                     int core_first);

// The tiles' facts folded into what every tile shares: the domain smoothing's steps, the
// whole mesh's noise level and whether the stitched result gets the volume correction.
class PlanFacts {
public:
    PlanFacts(const ParamSet &params, double mean_edge);
    void add(TileFacts &&facts);
    // sets plan.domain_steps, plan.noise_level and plan.correct_volume
    void finish(TilePlan &plan) const;
    static bool wants_noise(const gradient_nlm::Options &options, double mean_edge);

private:
    const gradient_nlm::Options &options_;
    double mean_edge_;
    std::vector<std::uint8_t> folded_;
    std::vector<double> noise_samples_;
    bool closed_ = true;
};

// The rounds the adaptive rule chooses on one tile of mesh (a calibration run).
int calibrated_rounds(const Mesh &mesh, const ParamSet &params, const std::vector<double> &weights,
                      const Tile &tile, double length_scale, Progress &progress);

// The parameters of the run of plan.tiles[tile]: params with the pinned rounds and domain
// smoothing steps, its lengths scaled by the tile's length_scale.
ParamSet tile_params(const TilePlan &plan, const ParamSet &params, std::size_t tile);

// The weights of a tile's vertices: the caller's (1 without), 0 on the rim.
std::vector<double> tile_weights(const Tile &tile, const std::vector<double> &weights);

} // namespace mdn
