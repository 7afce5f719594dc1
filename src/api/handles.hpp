// The opaque handles of the C API.
#pragma once

#include "api/params.hpp"
#include "api/tiled.hpp"
#include "api/tiled_files.hpp"
#include "core/mesh.hpp"
#include "core/progress.hpp"

#include <atomic>
#include <cstdint>
#include <vector>

// The mesh in locality order (core/locality.hpp) and, per internal vertex and triangle, the
// caller's index of it (the triangles' to rebuild the mesh from new positions exactly as
// mdn_mesh_create would).
struct mdn_mesh {
    mdn::Mesh mesh;
    std::vector<int> original_vertex, original_triangle;
    std::vector<double> weights; // mdn_mesh_set_vertex_weights, in the caller's order; empty = none
    // Set while a call writes the mesh (a denoise, new vertices or weights): another writing
    // call meanwhile, from a progress callback or another thread, fails instead of replacing
    // memory the run reads (BusyScope, api.cpp).
    std::atomic<bool> busy{false};
};

struct mdn_params {
    mdn::ParamSet set;
};

// A tile plan of a mesh, and what its accessors need of the mesh: the caller's index of each
// internal vertex, the weights (internal order, empty = none) and, for the volume correction,
// the input positions (internal order) and each stitched tile's outcome (written by
// mdn_tiling_stitch, each tile into its own slot).
struct mdn_tiling {
    mdn::ParamSet params;
    mdn::TilePlan plan;
    std::vector<int> original_vertex;
    std::vector<double> weights;
    mdn::Points input;
    mutable std::vector<mdn::TileOutcome> outcomes;
    mutable std::vector<std::uint8_t> stitched;
};

// A reader of tiles' results (api/tiled_files.hpp).
struct mdn_tiling_results {
    mdn::TileResults reader;
};

// Denoises a tile as a caller would run it (mdn_mesh_create from the tile's vertices and
// triangles, its weights in the tile's order, mdn_denoise with params): xyz, 3 per vertex in the
// tile's order, becomes the result. Shared by mdn_denoise_tiled and mdn_tiling_run_file, so a
// tile gives the same bits whichever runs it.
void denoise_tile(std::vector<double> &xyz, const std::vector<std::uint32_t> &triangles,
                  std::vector<double> weights, const mdn::ParamSet &params,
                  mdn::Progress &progress);
