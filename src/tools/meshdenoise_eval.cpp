// meshdenoise-eval: the metrics of a denoised mesh against its clean reference (and, given, the
// noisy input it was made from), as text or JSON. The benchmark (bench/compare.py) reads the JSON.
//
// Licence: the point-to-surface distance uses CGAL's AABB tree, which is GPL-3.0-or-later. CGAL
// may be linked into this separate evaluation executable only, never into libmeshdenoise (see
// src/tools/CMakeLists.txt and the design notes' style.md), so the library stays BSD-3-Clause.
#include "tools/mesh_data.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using mdn::tools::MeshData;

// Double coordinates are enough: the closest-point computation is exact up to floating-point
// rounding, which is what "exact" means here (as opposed to sampling the surface).
using Kernel = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

[[noreturn]] void fail(const std::string &message) {
    std::fprintf(stderr, "meshdenoise-eval: %s\n", message.c_str());
    std::exit(1);
}

void print_help() {
    std::printf(
        "usage: meshdenoise-eval CLEAN DENOISED [--noisy NOISY] [--json]\n\n"
        "Metrics of DENOISED against the clean reference CLEAN (OBJ, OFF, PLY, STL). The vertex\n"
        "metrics need the same vertices and triangles in both files (as meshdenoise writes "
        "them).\n\n"
        "  volume ratio        volume(DENOISED) / volume(CLEAN)\n"
        "  method noise        mean |v_noisy - v_denoised| (against CLEAN without --noisy)\n"
        "  vertex distance     mean and max |v_clean - v_denoised|\n"
        "  point to surface    mean and max distance of DENOISED's vertices to CLEAN's surface\n"
        "  normal error        mean angle between corresponding face normals, degrees\n"
        "Distances are given raw and over CLEAN's bounding-box diagonal.\n\n"
        "options:\n"
        "  --noisy FILE   the noisy input DENOISED was made from (for the method noise)\n"
        "  --json         print one JSON object instead of text\n"
        "  -h, --help     this help\n");
}

struct SurfaceDistance {
    double mean = 0.0;
    double max = 0.0;
};

// Distances of the vertices of points that its triangles use to the surface of reference.
SurfaceDistance point_to_surface(const MeshData &reference, const MeshData &points) {
    auto corner = [&](std::uint32_t v) {
        return Kernel::Point_3(reference.xyz[3 * v], reference.xyz[3 * v + 1],
                               reference.xyz[3 * v + 2]);
    };
    Triangles triangles;
    triangles.reserve(reference.triangle_count());
    for (std::size_t t = 0; t < reference.triangle_count(); ++t) {
        const Kernel::Triangle_3 triangle(corner(reference.triangles[3 * t]),
                                          corner(reference.triangles[3 * t + 1]),
                                          corner(reference.triangles[3 * t + 2]));
        // A degenerate triangle adds no surface, and CGAL's point-triangle distance assumes none.
        if (!triangle.is_degenerate()) triangles.push_back(triangle);
    }
    if (triangles.empty())
        throw std::runtime_error("the reference mesh has no surface (all triangles degenerate)");
    Tree tree(triangles.begin(), triangles.end());
    tree.accelerate_distance_queries();

    std::vector<bool> used(points.vertex_count(), false);
    for (const std::uint32_t v : points.triangles)
        used[v] = true;
    SurfaceDistance d;
    std::size_t count = 0;
    for (std::size_t v = 0; v < points.vertex_count(); ++v) {
        if (!used[v]) continue;
        const double distance = std::sqrt(tree.squared_distance(
            Kernel::Point_3(points.xyz[3 * v], points.xyz[3 * v + 1], points.xyz[3 * v + 2])));
        d.mean += distance;
        d.max = std::max(d.max, distance);
        ++count;
    }
    d.mean /= static_cast<double>(count);
    return d;
}

} // namespace

int main(int argc, char **argv) {
    std::string clean_path, denoised_path, noisy_path;
    bool json = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "-h" || arg == "--help") {
            print_help();
            return 0;
        } else if (arg == "--json")
            json = true;
        else if (arg == "--noisy") {
            if (i + 1 >= argc) fail("option --noisy needs a value");
            noisy_path = argv[++i];
        } else if (arg.rfind("--", 0) == 0)
            fail("unknown option " + arg + " (see --help)");
        else if (clean_path.empty())
            clean_path = arg;
        else if (denoised_path.empty())
            denoised_path = arg;
        else
            fail("unexpected argument '" + arg + "' (see --help)");
    }
    if (denoised_path.empty()) fail("give CLEAN and DENOISED mesh files (see --help)");

    try {
        const MeshData clean = mdn::tools::read_mesh(clean_path);
        const MeshData denoised = mdn::tools::read_mesh(denoised_path);
        const mdn::tools::Comparison vs_clean = mdn::tools::compare(clean, denoised);
        // Method noise is the vertex distance to the mesh the method was given.
        const mdn::tools::Comparison vs_input =
            noisy_path.empty() ? vs_clean
                               : mdn::tools::compare(mdn::tools::read_mesh(noisy_path), denoised);
        const SurfaceDistance surface = point_to_surface(clean, denoised);
        const double diagonal = vs_clean.bbox_diagonal;
        const char *noise_reference = noisy_path.empty() ? "clean" : "noisy";

        if (json) {
            std::printf(
                "{\"vertices\": %zu, \"triangles\": %zu, \"bbox_diagonal\": %.9g,\n"
                " \"volume_ratio\": %.9g,\n"
                " \"method_noise\": %.9g, \"method_noise_diag\": %.9g, \"method_noise_against\": "
                "\"%s\",\n"
                " \"vertex_distance_mean\": %.9g, \"vertex_distance_max\": %.9g,\n"
                " \"vertex_distance_mean_diag\": %.9g, \"vertex_distance_max_diag\": %.9g,\n"
                " \"p2s_mean\": %.9g, \"p2s_max\": %.9g, \"p2s_mean_diag\": %.9g, "
                "\"p2s_max_diag\": %.9g,\n"
                " \"normal_error_deg\": %.9g}\n",
                denoised.vertex_count(), denoised.triangle_count(), diagonal, vs_clean.volume_ratio,
                vs_input.mean_vertex_distance, vs_input.mean_vertex_distance / diagonal,
                noise_reference, vs_clean.mean_vertex_distance, vs_clean.max_vertex_distance,
                vs_clean.mean_vertex_distance / diagonal, vs_clean.max_vertex_distance / diagonal,
                surface.mean, surface.max, surface.mean / diagonal, surface.max / diagonal,
                vs_clean.mean_normal_error_deg);
            return 0;
        }
        std::printf("clean             %s (%zu vertices, %zu triangles, bbox diagonal %.6g)\n",
                    clean_path.c_str(), clean.vertex_count(), clean.triangle_count(), diagonal);
        std::printf("denoised          %s\n", denoised_path.c_str());
        std::printf("volume ratio      %.5f  (denoised / clean)\n", vs_clean.volume_ratio);
        std::printf("method noise      %.6g  (mean |v_%s - v_denoised|; %.3e of the diagonal)\n",
                    vs_input.mean_vertex_distance, noise_reference,
                    vs_input.mean_vertex_distance / diagonal);
        std::printf("vertex distance   mean %.6g, max %.6g  (%.3e, %.3e of the diagonal)\n",
                    vs_clean.mean_vertex_distance, vs_clean.max_vertex_distance,
                    vs_clean.mean_vertex_distance / diagonal,
                    vs_clean.max_vertex_distance / diagonal);
        std::printf("point to surface  mean %.6g, max %.6g  (%.3e, %.3e of the diagonal)\n",
                    surface.mean, surface.max, surface.mean / diagonal, surface.max / diagonal);
        std::printf("normal error      %.4f deg  (mean angle between face normals)\n",
                    vs_clean.mean_normal_error_deg);
    } catch (const std::exception &e) {
        fail(e.what());
    }
    return 0;
}
