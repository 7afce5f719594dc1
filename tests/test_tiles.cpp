// Tiled denoising (mdn_tiling_*, mdn_denoise_tiled): the plan's invariants, accuracy against
// the whole-mesh run, the stitch's validation and all-or-nothing failure; tiles through files
// (mdn_tiling_plan_files, mdn_tiling_run_file, mdn_tiling_results_*): the same tiles and
// results as in memory, bit for bit, and their errors.
#include "support.hpp"

#include "api/tiled_files.hpp"

#include <chrono>
#include <fstream>
#include <iterator>
#include <random>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using test::MeshData;

namespace {

// A noisy torus of 6000 vertices: closed, so the whole-mesh run corrects the volume, which the
// tiles (open pieces) do not.
MeshData noisy_torus() { return test::noisy(mdn::tools::torus(1.0, 0.4, 120, 50), 0.2, 3); }

double mean_edge(const MeshData &m) {
    double sum = 0.0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = m.triangles[3 * t + k], b = m.triangles[3 * t + (k + 1) % 3];
            double d2 = 0.0;
            for (int c = 0; c < 3; ++c)
                d2 += std::pow(m.xyz[3 * a + c] - m.xyz[3 * b + c], 2);
            sum += std::sqrt(d2);
        }
    return sum / (3.0 * m.triangle_count());
}

struct Difference {
    double mean, max;
};

Difference difference(const MeshData &a, const MeshData &b, double unit) {
    Difference d{0.0, 0.0};
    for (std::size_t v = 0; v < a.vertex_count(); ++v) {
        double d2 = 0.0;
        for (int c = 0; c < 3; ++c)
            d2 += std::pow(a.xyz[3 * v + c] - b.xyz[3 * v + c], 2);
        d.mean += std::sqrt(d2) / unit;
        d.max = std::max(d.max, std::sqrt(d2) / unit);
    }
    d.mean /= a.vertex_count();
    return d;
}

mdn_tiling *plan(const mdn_mesh *mesh, const mdn_params *p, size_t tile_vertices) {
    mdn_tiling *tiling = nullptr;
    if (mdn_tiling_create(mesh, p, tile_vertices, 0.0, nullptr, nullptr, &tiling) != MDN_OK)
        fail_msg("mdn_tiling_create: %s", mdn_last_error());
    return tiling;
}

struct TileData {
    std::vector<uint32_t> vertices, triangles;
    std::vector<double> weights;
    size_t core = 0;
};

TileData tile_data(const mdn_tiling *tiling, size_t tile) {
    size_t count = 0, core = 0, faces = 0;
    assert_int_equal(mdn_tiling_tile_size(tiling, tile, &count, &core, &faces), MDN_OK);
    TileData d;
    d.core = core;
    d.vertices.resize(count);
    d.weights.resize(count);
    d.triangles.resize(3 * faces);
    assert_int_equal(mdn_tiling_tile_vertices(tiling, tile, d.vertices.data(), count), MDN_OK);
    assert_int_equal(mdn_tiling_tile_weights(tiling, tile, d.weights.data(), count), MDN_OK);
    assert_int_equal(mdn_tiling_tile_triangles(tiling, tile, d.triangles.data(), faces), MDN_OK);
    return d;
}

// Runs tile k of m the way a remote worker would (only public calls): its result, in tile order.
std::vector<double> run_tile_by_hand(const MeshData &m, const mdn_tiling *tiling, size_t k) {
    const TileData d = tile_data(tiling, k);
    std::vector<double> xyz;
    for (uint32_t v : d.vertices)
        xyz.insert(xyz.end(), &m.xyz[3 * v], &m.xyz[3 * v] + 3);
    mdn_mesh *piece = nullptr;
    assert_int_equal(mdn_mesh_create(xyz.data(), d.vertices.size(), d.triangles.data(),
                                     d.triangles.size() / 3, &piece),
                     MDN_OK);
    assert_int_equal(mdn_mesh_set_vertex_weights(piece, d.weights.data(), d.weights.size()),
                     MDN_OK);
    mdn_params *p = nullptr;
    assert_int_equal(mdn_tiling_tile_params(tiling, k, &p), MDN_OK);
    assert_int_equal(mdn_denoise(piece, p, nullptr, nullptr), MDN_OK);
    assert_int_equal(mdn_mesh_get_vertices(piece, xyz.data(), d.vertices.size()), MDN_OK);
    mdn_params_destroy(p);
    mdn_mesh_destroy(piece);
    return xyz;
}

// Runs every tile by hand, stitches the cores and finishes.
MeshData run_tiles_by_hand(const MeshData &m, const mdn_tiling *tiling) {
    MeshData out = m;
    for (size_t k = 0; k < mdn_tiling_count(tiling); ++k) {
        const std::vector<double> xyz = run_tile_by_hand(m, tiling, k);
        assert_int_equal(mdn_tiling_stitch(tiling, k, xyz.data(), xyz.size() / 3, out.xyz.data(),
                                           out.vertex_count()),
                         MDN_OK);
    }
    assert_int_equal(mdn_tiling_finish(tiling, out.xyz.data(), out.vertex_count()), MDN_OK);
    return out;
}

void test_cores_partition_the_vertices(void **) {
    const MeshData m = noisy_torus();
    mdn_mesh *mesh = test::create(m);
    mdn_tiling *tiling = plan(mesh, nullptr, 1000);
    assert_int_equal(mdn_tiling_count(tiling), 6);
    assert_true(mdn_tiling_halo_width(tiling) > 0.0);
    std::vector<int> core_of(m.vertex_count(), 0);
    for (size_t k = 0; k < mdn_tiling_count(tiling); ++k) {
        const TileData d = tile_data(tiling, k);
        assert_true(d.core <= 1000 && d.core < d.vertices.size()); // a halo
        for (size_t i = 0; i < d.core; ++i)
            ++core_of[d.vertices[i]];
        for (uint32_t index : d.triangles)
            assert_true(index < d.vertices.size());
        // Weights: 1 in the core (the mesh has none), 0 on the rim, which is the halo's end.
        for (size_t i = 0; i < d.core; ++i)
            assert_true(d.weights[i] == 1.0);
        assert_true(d.weights.back() == 0.0);
    }
    for (int count : core_of)
        assert_int_equal(count, 1);
    mdn_tiling_destroy(tiling);
    mdn_tiling_destroy(nullptr);
    mdn_mesh_destroy(mesh);
}

void test_tiled_matches_whole(void **) {
    const MeshData m = noisy_torus();
    const double unit = mean_edge(m);
    for (long long iterations : {0LL, 2LL}) {
        mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
        assert_int_equal(mdn_params_set_int(p, "iterations", iterations), MDN_OK);
        const MeshData whole = test::denoise(m, p);
        mdn_mesh *mesh = test::create(m);
        assert_int_equal(mdn_denoise_tiled(mesh, p, 1500, nullptr, nullptr), MDN_OK);
        const MeshData tiled = test::fetch(mesh, m);
        const Difference d = difference(tiled, whole, unit);
        print_message("iterations %lld: tiled vs whole %.4f mean, %.4f max mean edges\n",
                      iterations, d.mean, d.max);
        assert_true(d.mean < 0.005 && d.max < 0.05); // the issue asks 0.02 and 0.25
        // Tiles run by hand through the public calls give the convenience's result exactly.
        mdn_mesh *fresh = test::create(m);
        mdn_tiling *tiling = plan(fresh, p, 1500);
        assert_true(test::bit_identical(run_tiles_by_hand(m, tiling), tiled));
        mdn_tiling_destroy(tiling);
        mdn_mesh_destroy(fresh);
        mdn_mesh_destroy(mesh);
        mdn_params_destroy(p);
    }
}

void test_one_tile_is_the_whole_run(void **) {
    const MeshData m = noisy_torus();
    const MeshData whole = test::denoise(m, nullptr);
    mdn_mesh *mesh = test::create(m);
    mdn_tiling *tiling = plan(mesh, nullptr, m.vertex_count());
    assert_int_equal(mdn_tiling_count(tiling), 1);
    assert_true(mdn_tiling_halo_width(tiling) == 0.0);
    assert_int_equal(mdn_denoise_tiled(mesh, nullptr, m.vertex_count(), nullptr, nullptr), MDN_OK);
    assert_true(test::bit_identical(test::fetch(mesh, m), whole));
    mdn_tiling_destroy(tiling);
    mdn_mesh_destroy(mesh);
}

void test_validation(void **) {
    const MeshData m = noisy_torus();
    mdn_mesh *mesh = test::create(m);
    mdn_tiling *tiling = reinterpret_cast<mdn_tiling *>(0x1);
    assert_int_equal(mdn_tiling_create(nullptr, nullptr, 100, 0, nullptr, nullptr, &tiling),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_null(tiling);
    assert_int_equal(mdn_tiling_create(mesh, nullptr, 0, 0, nullptr, nullptr, &tiling),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_tiling_create(mesh, nullptr, 100, -1.0, nullptr, nullptr, &tiling),
                     MDN_ERROR_INVALID_ARGUMENT);
    mdn_params *taubin = test::params(MDN_METHOD_TAUBIN);
    assert_int_equal(mdn_tiling_create(mesh, taubin, 100, 0, nullptr, nullptr, &tiling),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "gradient-nlm"));
    mdn_params_destroy(taubin);
    tiling = plan(mesh, nullptr, 2000);
    const size_t tiles = mdn_tiling_count(tiling);
    // Later rounds' domain decisions would be each tile's own: tiles make none.
    mdn_params *first = nullptr;
    assert_int_equal(mdn_tiling_tile_params(tiling, 0, &first), MDN_OK);
    double fraction = 0.0;
    assert_int_equal(mdn_params_get_double(first, "domain_fold_fraction", &fraction), MDN_OK);
    assert_true(tiles > 1 && fraction == 1.0);
    mdn_params_destroy(first);
    const TileData d = tile_data(tiling, 1);
    size_t count = 0;
    assert_int_equal(mdn_tiling_tile_size(tiling, tiles, &count, nullptr, nullptr),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "does not exist"));
    assert_int_equal(mdn_tiling_tile_size(nullptr, 0, &count, nullptr, nullptr),
                     MDN_ERROR_INVALID_ARGUMENT);
    std::vector<uint32_t> small(d.vertices.size() - 1, 7);
    assert_int_equal(mdn_tiling_tile_vertices(tiling, 1, small.data(), small.size()),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(small[0] == 7); // untouched
    assert_int_equal(mdn_tiling_tile_triangles(tiling, 1, nullptr, 10), MDN_ERROR_INVALID_ARGUMENT);
    mdn_params *p = reinterpret_cast<mdn_params *>(0x1);
    assert_int_equal(mdn_tiling_tile_params(tiling, tiles, &p), MDN_ERROR_INVALID_ARGUMENT);
    assert_null(p);

    std::vector<double> tile_xyz(3 * d.vertices.size(), 0.5), out = m.xyz;
    assert_int_equal(mdn_tiling_stitch(tiling, 1, tile_xyz.data(), d.vertices.size() - 1,
                                       out.data(), m.vertex_count()),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_tiling_stitch(tiling, 1, tile_xyz.data(), d.vertices.size(), out.data(),
                                       m.vertex_count() + 1),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_tiling_stitch(tiling, tiles, tile_xyz.data(), d.vertices.size(),
                                       out.data(), m.vertex_count()),
                     MDN_ERROR_INVALID_ARGUMENT);
    tile_xyz[4] = NAN;
    assert_int_equal(mdn_tiling_stitch(tiling, 1, tile_xyz.data(), d.vertices.size(), out.data(),
                                       m.vertex_count()),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(out == m.xyz); // every failed stitch left the output untouched
    tile_xyz[4] = 0.5;
    assert_int_equal(mdn_tiling_stitch(tiling, 1, tile_xyz.data(), d.vertices.size(), out.data(),
                                       m.vertex_count()),
                     MDN_OK);
    for (size_t v = 0; v < m.vertex_count(); ++v) { // the core and nothing else
        const bool core = std::find(d.vertices.begin(), d.vertices.begin() + d.core, v) !=
                          d.vertices.begin() + d.core;
        assert_true((out[3 * v] == 0.5) == core || m.xyz[3 * v] == 0.5);
    }
    assert_int_equal(mdn_denoise_tiled(nullptr, nullptr, 100, nullptr, nullptr),
                     MDN_ERROR_INVALID_ARGUMENT);
    mdn_tiling_destroy(tiling);
    mdn_mesh_destroy(mesh);
}

// Cancels once the run has reached `at` of its progress.
int cancel_at(void *user, double fraction, const char *) {
    return fraction >= *static_cast<const double *>(user) ? 1 : 0;
}

void test_cancelled_run_leaves_mesh_unchanged(void **) {
    const MeshData m = noisy_torus();
    for (double at : {0.1, 0.6, 0.95}) {
        mdn_mesh *mesh = test::create(m);
        assert_int_equal(mdn_denoise_tiled(mesh, nullptr, 1500, cancel_at, &at),
                         MDN_ERROR_CANCELLED);
        assert_true(test::bit_identical(test::fetch(mesh, m), m));
        mdn_mesh_destroy(mesh);
    }
    // The plan's calibration can be cancelled too.
    double at = 0.0;
    mdn_mesh *mesh = test::create(m);
    mdn_tiling *tiling = reinterpret_cast<mdn_tiling *>(0x1);
    assert_int_equal(mdn_tiling_create(mesh, nullptr, 1500, 0, cancel_at, &at, &tiling),
                     MDN_ERROR_CANCELLED);
    assert_null(tiling);
    mdn_mesh_destroy(mesh);
}

// A closed mesh keeps its volume tiled as whole: mdn_tiling_finish moves the stitched result by
// one common offset so that its volume is the input's, as the whole-mesh run's is.
void test_finish_restores_the_volume(void **) {
    const MeshData m = noisy_torus();
    mdn_mesh *mesh = test::create(m);
    mdn_tiling *tiling = plan(mesh, nullptr, 1500);
    MeshData stitched = m;
    for (size_t k = 0; k < mdn_tiling_count(tiling); ++k) {
        const std::vector<double> xyz = run_tile_by_hand(m, tiling, k);
        if (k + 1 == mdn_tiling_count(tiling)) { // not all stitched yet
            MeshData before = stitched;
            assert_int_equal(mdn_tiling_finish(tiling, stitched.xyz.data(), m.vertex_count()),
                             MDN_ERROR_INVALID_ARGUMENT);
            assert_true(test::contains(mdn_last_error(), "is not stitched"));
            assert_true(test::bit_identical(before, stitched));
        }
        assert_int_equal(mdn_tiling_stitch(tiling, k, xyz.data(), xyz.size() / 3,
                                           stitched.xyz.data(), m.vertex_count()),
                         MDN_OK);
    }
    MeshData finished = stitched;
    assert_int_equal(mdn_tiling_finish(tiling, finished.xyz.data(), m.vertex_count() + 1),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_tiling_finish(nullptr, finished.xyz.data(), m.vertex_count()),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_tiling_finish(tiling, finished.xyz.data(), m.vertex_count()), MDN_OK);
    const double input = mdn::tools::signed_volume(m);
    const double whole = mdn::tools::signed_volume(test::denoise(m, nullptr));
    const double before = mdn::tools::signed_volume(stitched);
    const double after = mdn::tools::signed_volume(finished);
    print_message("volume: input %.9f, whole run %.9f, tiles %.9f, finished %.9f\n", input, whole,
                  before, after);
    assert_true(std::abs(after - input) < 1e-6 * std::abs(input));
    assert_true(std::abs(after - input) < 0.1 * std::abs(before - input));
    assert_true(std::abs(after - whole) < 1e-6 * std::abs(input));
    mdn_tiling_destroy(tiling);
    mdn_mesh_destroy(mesh);
}

// A fresh folder holding m as the raw files mdn_tiling_plan_files reads.
std::string spill_folder(const MeshData &m, const char *name) {
    // Unique per process: CTest runs this suite for several instruction sets at once.
    static const std::string run = std::to_string(
        std::random_device{}() ^
        static_cast<unsigned>(std::chrono::steady_clock::now().time_since_epoch().count()));
    const std::filesystem::path folder =
        std::filesystem::temp_directory_path() / ("mdn-test-tiles-" + run + "-" + name);
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder);
    auto write = [&](const char *file, const void *data, size_t bytes) {
        std::FILE *f = std::fopen((folder / file).string().c_str(), "wb");
        assert_non_null(f);
        assert_int_equal(std::fwrite(data, 1, bytes, f), bytes);
        assert_int_equal(std::fclose(f), 0);
    };
    write("positions", m.xyz.data(), m.xyz.size() * sizeof(double));
    write("triangles", m.triangles.data(), m.triangles.size() * sizeof(uint32_t));
    return folder.string();
}

// Plans, runs every tile and reads the results back; xyz and normals in the mesh's order.
MeshData run_through_files(const MeshData &m, const std::string &folder, const mdn_params *p,
                           size_t tile_vertices, std::vector<double> *normals = nullptr) {
    size_t tiles = 0;
    if (mdn_tiling_plan_files(folder.c_str(), p, tile_vertices, 0.0, nullptr, nullptr, &tiles) !=
        MDN_OK)
        fail_msg("mdn_tiling_plan_files: %s", mdn_last_error());
    for (size_t k = 0; k < tiles; ++k)
        if (mdn_tiling_run_file(folder.c_str(), k, p, nullptr, nullptr) != MDN_OK)
            fail_msg("mdn_tiling_run_file %zu: %s", k, mdn_last_error());
    mdn_tiling_results *results = nullptr;
    assert_int_equal(mdn_tiling_results_open(folder.c_str(), &results), MDN_OK);
    assert_int_equal(mdn_tiling_results_vertex_count(results), m.vertex_count());
    MeshData out = m;
    std::vector<double> n(m.xyz.size());
    // In uneven pieces, so the merge's buffers are crossed mid-stream.
    size_t done = 0, count = 0;
    for (size_t piece = 1; done < m.vertex_count(); piece = piece * 3 + 1) {
        assert_int_equal(mdn_tiling_results_read(results, &out.xyz[3 * done], &n[3 * done],
                                                 std::min(piece, m.vertex_count() - done), &count),
                         MDN_OK);
        assert_true(count > 0);
        done += count;
    }
    assert_int_equal(mdn_tiling_results_read(results, out.xyz.data(), nullptr, 10, &count), MDN_OK);
    assert_int_equal(count, 0); // the end
    mdn_tiling_results_close(results);
    if (normals) *normals = n;
    return out;
}

void test_files_match_memory(void **) {
    const MeshData m = noisy_torus();
    mdn_mesh *mesh = test::create(m);
    const std::string folder = spill_folder(m, "match");
    mdn_params *fixed = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_int(fixed, "iterations", 2), MDN_OK);
    // Adaptive rounds (the calibration run), fixed rounds, and a single tile (the whole run).
    for (const auto &[p, tile_vertices] : {std::pair<mdn_params *, size_t>{nullptr, 1500},
                                           {fixed, 1000},
                                           {nullptr, m.vertex_count()}}) {
        mdn_tiling *tiling = plan(mesh, p, tile_vertices);
        const MeshData memory = run_tiles_by_hand(m, tiling);
        std::vector<double> normals;
        const MeshData files = run_through_files(m, folder, p, tile_vertices, &normals);
        assert_true(test::bit_identical(files, memory));
        assert_false(test::bit_identical(files, m));
        for (size_t v = 0; v < m.vertex_count(); ++v) {
            const double length = std::sqrt(normals[3 * v] * normals[3 * v] +
                                            normals[3 * v + 1] * normals[3 * v + 1] +
                                            normals[3 * v + 2] * normals[3 * v + 2]);
            assert_true(std::abs(length - 1.0) < 1e-12);
        }
        mdn_tiling_destroy(tiling);
    }
    // The planner's scratch is gone; the plan, tiles and results stay.
    for (const auto &entry : std::filesystem::directory_iterator(folder)) {
        const std::string name = entry.path().filename().string();
        assert_true(name == "positions" || name == "triangles" || name == "plan" ||
                    name.rfind("tile-", 0) == 0 || name.rfind("result-", 0) == 0);
    }
    mdn_params_destroy(fixed);
    mdn_mesh_destroy(mesh);
    std::filesystem::remove_all(folder);
}

// A plan's or tile's file without the plan's id (bytes 8 to 16: random per plan).
std::string file_bytes(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    return bytes.size() >= 16 ? bytes.erase(8, 8) : bytes;
}

// The planner's bounded-memory paths (the corner tiles completed in several passes over the
// triangles, the cores' first vertices found by histograms, among equal codes by index) make
// the plan its one-pass, sort-in-memory paths make, in reads of any size: the same files, byte
// for byte.
void test_files_plan_is_the_same_under_any_limits(void **) {
    MeshData m = noisy_torus();
    for (int extra = 0; extra < 2500; ++extra) // vertices no triangle uses: one code, last
        m.xyz.insert(m.xyz.end(), {0.5 * extra, 1.0, -2.0});
    const std::string a = spill_folder(m, "limits-a"), b = spill_folder(m, "limits-b");
    const mdn::ParamSet params(mdn::default_method());
    mdn::Progress progress(nullptr, nullptr);
    const size_t tiles = mdn::plan_tile_files(a, params, 1100, 0.0, progress);
    const size_t small = mdn::plan_tile_files(b, params, 1100, 0.0, progress, {700, 40, 101});
    assert_true(tiles == 8 && small == tiles);
    assert_true(file_bytes(a + "/plan") == file_bytes(b + "/plan"));
    for (size_t k = 0; k < tiles; ++k) {
        const std::string name = "/tile-" + std::to_string(k);
        assert_true(file_bytes(a + name).size() > 100);
        assert_true(file_bytes(a + name) == file_bytes(b + name));
    }
    std::filesystem::remove_all(a);
    std::filesystem::remove_all(b);
}

void test_files_validation(void **) {
    const MeshData m = noisy_torus();
    const std::string folder = spill_folder(m, "validation");
    size_t tiles = 0;
    assert_int_equal(mdn_tiling_plan_files(nullptr, nullptr, 100, 0, nullptr, nullptr, &tiles),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(
        mdn_tiling_plan_files("/nonexistent/folder", nullptr, 100, 0, nullptr, nullptr, &tiles),
        MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "/nonexistent/folder/positions"));
    assert_int_equal(mdn_tiling_plan_files(folder.c_str(), nullptr, 0, 0, nullptr, nullptr, &tiles),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(
        mdn_tiling_plan_files(folder.c_str(), nullptr, 100, -1.0, nullptr, nullptr, &tiles),
        MDN_ERROR_INVALID_ARGUMENT);
    mdn_params *taubin = test::params(MDN_METHOD_TAUBIN);
    assert_int_equal(
        mdn_tiling_plan_files(folder.c_str(), taubin, 100, 0, nullptr, nullptr, &tiles),
        MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "gradient-nlm"));
    // Bad input files: an index out of range, a non-finite coordinate, a partial record.
    MeshData bad = m;
    bad.triangles[7] = static_cast<uint32_t>(m.vertex_count());
    const std::string out_of_range = spill_folder(bad, "range");
    assert_int_equal(
        mdn_tiling_plan_files(out_of_range.c_str(), nullptr, 1500, 0, nullptr, nullptr, &tiles),
        MDN_ERROR_INVALID_MESH);
    assert_true(test::contains(mdn_last_error(), "triangle 2 has vertex index 6000"));
    bad = m;
    bad.xyz[3 * 17 + 1] = NAN;
    const std::string not_finite = spill_folder(bad, "nan");
    assert_int_equal(
        mdn_tiling_plan_files(not_finite.c_str(), nullptr, 1500, 0, nullptr, nullptr, &tiles),
        MDN_ERROR_INVALID_MESH);
    assert_true(test::contains(mdn_last_error(), "vertex 17: coordinate y is not finite"));
    bad = m;
    bad.xyz.pop_back();
    const std::string partial = spill_folder(bad, "partial");
    assert_int_equal(
        mdn_tiling_plan_files(partial.c_str(), nullptr, 1500, 0, nullptr, nullptr, &tiles),
        MDN_ERROR_INVALID_MESH);
    assert_true(test::contains(mdn_last_error(), "not a whole number of vertices"));
    // A cancelled plan writes no plan.
    double at = 0.3;
    assert_int_equal(
        mdn_tiling_plan_files(folder.c_str(), nullptr, 1500, 0, cancel_at, &at, &tiles),
        MDN_ERROR_CANCELLED);
    assert_false(std::filesystem::exists(folder + "/plan"));
    // Runs and results against the plan.
    assert_int_equal(mdn_tiling_run_file(folder.c_str(), 0, nullptr, nullptr, nullptr),
                     MDN_ERROR_INVALID_ARGUMENT); // no plan yet
    assert_int_equal(
        mdn_tiling_plan_files(folder.c_str(), nullptr, 1500, 0, nullptr, nullptr, &tiles), MDN_OK);
    assert_true(tiles == 4);
    assert_int_equal(mdn_tiling_run_file(folder.c_str(), tiles, nullptr, nullptr, nullptr),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "not in the plan"));
    mdn_params *bilateral = test::params(MDN_METHOD_BILATERAL);
    assert_int_equal(mdn_tiling_run_file(folder.c_str(), 0, bilateral, nullptr, nullptr),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "the plan is for method gradient-nlm"));
    mdn_params_destroy(bilateral);
    at = 0.5;
    assert_int_equal(mdn_tiling_run_file(folder.c_str(), 1, nullptr, cancel_at, &at),
                     MDN_ERROR_CANCELLED);
    assert_false(std::filesystem::exists(folder + "/result-1")); // no partial result
    for (size_t k = 0; k + 1 < tiles; ++k)
        assert_int_equal(mdn_tiling_run_file(folder.c_str(), k, nullptr, nullptr, nullptr), MDN_OK);
    mdn_tiling_results *results = reinterpret_cast<mdn_tiling_results *>(0x1);
    assert_int_equal(mdn_tiling_results_open(folder.c_str(), &results), MDN_ERROR_INVALID_ARGUMENT);
    assert_null(results);
    assert_true(test::contains(mdn_last_error(), "tile 3 has no result"));
    // A new plan in the same folder refuses the former plan's results.
    assert_int_equal(
        mdn_tiling_plan_files(folder.c_str(), nullptr, 1500, 0, nullptr, nullptr, &tiles), MDN_OK);
    assert_int_equal(mdn_tiling_run_file(folder.c_str(), 3, nullptr, nullptr, nullptr), MDN_OK);
    assert_int_equal(mdn_tiling_results_open(folder.c_str(), &results), MDN_ERROR_INVALID_ARGUMENT);
    assert_true(test::contains(mdn_last_error(), "result-0 is not a result of the plan"));
    assert_int_equal(mdn_tiling_results_open(nullptr, &results), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_tiling_results_read(nullptr, nullptr, nullptr, 1, nullptr),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_tiling_results_vertex_count(nullptr), 0);
    mdn_tiling_results_close(nullptr);
    mdn_params_destroy(taubin);
    for (const std::string &f : {folder, out_of_range, not_finite, partial})
        std::filesystem::remove_all(f);
}

} // namespace

int main() {
    const CMUnitTest tests[] = {
        cmocka_unit_test(test_cores_partition_the_vertices),
        cmocka_unit_test(test_tiled_matches_whole),
        cmocka_unit_test(test_one_tile_is_the_whole_run),
        cmocka_unit_test(test_validation),
        cmocka_unit_test(test_cancelled_run_leaves_mesh_unchanged),
        cmocka_unit_test(test_finish_restores_the_volume),
        cmocka_unit_test(test_files_match_memory),
        cmocka_unit_test(test_files_plan_is_the_same_under_any_limits),
        cmocka_unit_test(test_files_validation),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
