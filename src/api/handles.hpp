// The opaque handles of the C API.
#pragma once

#include "api/params.hpp"
#include "api/tiled.hpp"
#include "core/mesh.hpp"

#include <atomic>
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
// internal vertex and the weights (internal order, empty = none).
struct mdn_tiling {
    mdn::ParamSet params;
    mdn::TilePlan plan;
    std::vector<int> original_vertex;
    std::vector<double> weights;
};
