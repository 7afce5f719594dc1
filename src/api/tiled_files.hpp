// Tiles planned, run and read back through files (issue #32): the out-of-core form of
// api/tiled.hpp for a mesh larger than the planning process's memory. The planner never holds
// the whole mesh: it reads the mesh from a spill folder in passes of bounded memory, and writes
// each tile there, the same tiles plan_tiles makes in memory (the same cores, halos, vertex and
// triangle order and parameters, so every tile's result is bit-identical), for workers that
// read a tile and write its result beside it; the results are read back in the mesh's vertex
// order by merging the tiles' sorted cores.
//
// The folder (a path every worker can read and write: a local disk, or a shared file system for
// a cluster), in the machine's byte order:
//   positions   the input: 3 doubles per vertex, in the mesh's vertex order
//   triangles   the input: 3 uint32 vertex indices per triangle
//   plan        the plan (counts, the shared settings, every tile's length scale)
//   tile-K      tile K: its vertices' indices and positions (core first), its triangles
//   result-K    tile K's result: its core vertices' positions and normals, by vertex index
// and the planner's scratch (vertices-K, faces-K, corner-tiles), removed when it is done.
#pragma once

#include "api/params.hpp"
#include "api/tiled.hpp"
#include "core/progress.hpp"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace mdn {

// The planner's memory: the vertices whose tiles it holds at once (more take more passes over the
// triangles), the entries a search for a core's first vertex sorts at once (more take more
// passes over the positions) and the records of a read. Smaller ones give the same plan; tests use
// them to walk every path.
struct PlanLimits {
    std::size_t map_vertices = std::size_t{1} << 25;   // 128 MiB of tile numbers
    std::size_t sorted_entries = std::size_t{1} << 20; // 16 MiB
    std::size_t chunk_records = std::size_t{1} << 16;  // vertices or triangles read at once
};

// Plans the tiles of the mesh in folder (positions, triangles) for a run with params, as
// plan_tiles(mesh, params, {}, tile_vertices, halo_width, progress) would plan them, and writes
// folder/plan and folder/tile-K. Returns the tile count. Memory: a bit per vertex and buffers
// of bounded size, plus one tile's neighbourhood at a time (and the calibration run of an
// adaptive plan).
std::size_t plan_tile_files(const std::string &folder, const ParamSet &params, int tile_vertices,
                            double halo_width, Progress &progress, const PlanLimits &limits = {});

// Denoises tile number tile of the plan in folder with params (the plan's) and writes
// folder/result-K (replacing it whole: a run that fails leaves none or the former one): the
// core's positions and normals, and the tile's part in the volume correction.
void run_tile_file(const std::string &folder, std::size_t tile, const ParamSet &params,
                   Progress &progress);

// The tiles' results in the mesh's vertex order, read in pieces of any size: a merge of the
// tiles' cores (each sorted by vertex index), with buffers of bounded size; the volume
// correction (mdn_tiling_finish's) applied.
class TileResults {
public:
    explicit TileResults(const std::string &folder);
    ~TileResults();
    TileResults(const TileResults &) = delete;
    TileResults &operator=(const TileResults &) = delete;
    std::size_t vertex_count() const { return vertex_count_; }
    // The next count vertices' positions (3 each) and unit normals (3 each; may be null), fewer
    // at the end; returns how many.
    std::size_t read(double *xyz, double *normals, std::size_t count);

private:
    struct Stream;
    void refill(Stream &stream);
    static void stitched_volumes(const std::string &folder, std::vector<TileVolume> &volumes);
    std::string folder_;
    std::size_t vertex_count_ = 0, next_ = 0;
    double offset_ = 0.0; // the volume correction's (volume_offset), 0 without one
    std::vector<Stream> streams_;
    std::vector<std::uint32_t> heap_; // streams by their next vertex
};

} // namespace mdn
