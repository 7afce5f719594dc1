// The opaque handles of the C API.
#pragma once

#include "api/params.hpp"
#include "core/mesh.hpp"

#include <vector>

// The mesh in locality order (core/locality.hpp) and, per internal vertex, the caller's index
// of it.
struct mdn_mesh {
    mdn::Mesh mesh;
    std::vector<int> original_vertex;
};

struct mdn_params {
    mdn::ParamSet set;
};
