// Each hot kernel's time per instruction-set variant (src/kernels/kernels.hpp), on one thread:
// the gradient filter's window passes over every face's search window, the conjugate
// gradients' passes on a mesh Laplacian plus identity (3 right-hand sides), the fusion model's
// layers (blocks of 128 faces), the umbrella step; then the search window walk (not a kernel:
// one build for every variant).
// The mesh: a file (default CGAL's armadillo, scripts/fetch_data.sh) subdivided `--subdivide`
// times, with the paper's noise (0.2 mean edges).
//
// usage: meshdenoise-bench-kernels [--mesh PATH] [--subdivide K] [--repeat N] [--markdown]
// Prints ns per item (window face, matrix row, vertex) per variant, the best of N repeats.
#include "kernels/kernels.hpp"
#include "core/buffers.hpp"
#include "geometry/face_gradients.hpp"
#include "geometry/laplacian.hpp"
#include "geometry/measures.hpp"
#include "geometry/neighbourhood.hpp"
#include "methods/fusion_model.hpp"
#include "tools/mesh_data.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace {

using namespace mdn;

struct Workload {
    Mesh mesh;
    FaceGradients g;
    Vec3Array frames, gradients;
    std::vector<int> window_offsets, window_faces;
    SparseMatrix matrix;
    Eigen::VectorXd inverse_diagonal;
};

Workload prepare(const std::string &path, int subdivide) {
    tools::MeshData data = tools::read_mesh(path);
    for (int i = 0; i < subdivide; ++i)
        tools::subdivide_midpoints(data);
    tools::add_gaussian_noise(data, 0.2, 1);
    Workload w{import_mesh({data.xyz.data(), MDN_FLOAT64, 0, data.vertex_count()},
                           {data.triangles.data(), MDN_UINT32, 0, data.triangle_count()}),
               {},
               {},
               {},
               {},
               {},
               {},
               {}};
    const Mesh &mesh = w.mesh;
    compute_face_gradients(mesh, mesh.positions, 1, w.g);
    const int m = mesh.triangle_count();
    w.frames = w.g.normals;
    w.gradients.resize(m);
    for (int t = 0; t < m; ++t)
        w.gradients[t] = position_gradient_vector(mesh, w.g, mesh.positions, t);
    // The default's windows: faces within 3 mean edges.
    const double mean_edge = mean_edge_length(mesh, mesh.positions, 1);
    NeighbourhoodWalker walker(mesh);
    FillVector<int> window;
    w.window_offsets.push_back(0);
    for (int t = 0; t < m; ++t) {
        walker.faces_within(t, w.g.barycenters, 3.0 * mean_edge, most_faces_within(3.0), window);
        w.window_faces.insert(w.window_faces.end(), window.begin(), window.end());
        w.window_offsets.push_back(static_cast<int>(w.window_faces.size()));
    }
    // A symmetric positive definite matrix of the Poisson systems' pattern: I + uniform L.
    const Adjacency &nb = mesh.topology.vertex_neighbours;
    std::vector<Eigen::Triplet<double>> entries;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
        entries.emplace_back(v, v, 1.0 + nb.size(v));
        for (int s = nb.begin(v); s < nb.end(v); ++s)
            entries.emplace_back(v, nb.items[s], -1.0);
    }
    w.matrix.resize(mesh.vertex_count(), mesh.vertex_count());
    w.matrix.setFromTriplets(entries.begin(), entries.end());
    w.matrix.makeCompressed();
    w.inverse_diagonal = w.matrix.diagonal().cwiseInverse();
    return w;
}

double best_seconds(int repeat, const std::function<void()> &work) {
    double best = 1e300;
    for (int i = 0; i < repeat; ++i) {
        const auto start = std::chrono::steady_clock::now();
        work();
        best = std::min(
            best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return best;
}

struct Kernel {
    const char *name, *unit;
    double items;
    std::function<void(const kernels::Kernels &)> run;
};

double sink = 0.0; // results read, so no pass is optimised away

} // namespace

int main(int argc, char **argv) {
    std::string path = std::string(MDN_DATA_DIR) + "/armadillo.off";
    int subdivide = 1, repeat = 5;
    bool markdown = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--mesh" && i + 1 < argc)
            path = argv[++i];
        else if (arg == "--subdivide" && i + 1 < argc)
            subdivide = std::atoi(argv[++i]);
        else if (arg == "--repeat" && i + 1 < argc)
            repeat = std::atoi(argv[++i]);
        else if (arg == "--markdown")
            markdown = true;
        else {
            std::fprintf(stderr,
                         "usage: %s [--mesh PATH] [--subdivide K] [--repeat N] "
                         "[--markdown]\n",
                         argv[0]);
            return 2;
        }
    }
    Workload w = prepare(path, subdivide);
    const Mesh &mesh = w.mesh;
    const int m = mesh.triangle_count();
    const Eigen::Index n = mesh.vertex_count();
    const double window_items = static_cast<double>(w.window_faces.size());

    std::vector<double> exponents(static_cast<std::size_t>(most_faces_within(3.0)));
    std::vector<double> weights(exponents.size());
    const double mean_edge = mean_edge_length(mesh, mesh.positions, 1);
    const double inverse_mean_edge = 1.0 / mean_edge;
    auto windows = [&](const kernels::Kernels &k, bool linear) {
        double total = 0.0;
        for (int t = 0; t < m; ++t) {
            const kernels::Window window{
                &w.window_faces[w.window_offsets[t]], w.window_offsets[t + 1] - w.window_offsets[t],
                w.frames[0].data(), w.gradients[0].data(), w.g.barycenters[0].data()};
            k.window_exponents(window, 100.0, exponents.data());
            const Vec3 u = w.frames[t].unitOrthogonal(), v = w.frames[t].cross(u);
            kernels::WindowMoments moments;
            k.window_moments(window, exponents.data(), 36.0, linear, u.data(), v.data(),
                             inverse_mean_edge, weights.data(), moments);
            total += moments.total;
        }
        sink += total;
    };
    Eigen::MatrixXd B = Eigen::MatrixXd::Ones(n, 3), x = Eigen::MatrixXd::Zero(n, 3);
    Eigen::MatrixXd r(n, 3), p(n, 3), q(n, 3);
    const kernels::CsrMatrix M{w.matrix.outerIndexPtr(), w.matrix.innerIndexPtr(),
                               w.matrix.valuePtr()};
    double sums[9] = {};
    const double alpha[3] = {1e-3, 1e-3, 1e-3}, beta[3] = {0.5, 0.5, 0.5};
    Points out(n, 3);
    const Adjacency &nb = mesh.topology.vertex_neighbours;
    // The fusion model's layers (methods/fusion_model.cpp) over blocks of 128 faces, as the
    // default evaluates them: units of one block, made-up values (the time does not depend on
    // them).
    const fusion_model::Model &model = fusion_model::kModel;
    constexpr int kModelFaces = 128;
    int widest = model.inputs;
    for (int l = 0; l < model.layer_count; ++l)
        widest = std::max(widest, model.layers[l].outputs);
    std::vector<double> units(static_cast<std::size_t>(widest) * kModelFaces),
        next_units(units.size());
    for (std::size_t i = 0; i < units.size(); ++i)
        units[i] = 0.01 * static_cast<double>(i % 97) - 0.4;
    auto model_layers = [&](const kernels::Kernels &k) {
        for (int b = 0; b < m / kModelFaces; ++b)
            for (int l = 0; l < model.layer_count; ++l) {
                const fusion_model::Layer &layer = model.layers[l];
                k.dense_layer(layer.weights, layer.bias, layer.inputs, layer.outputs, kModelFaces,
                              units.data(), l + 1 < model.layer_count, next_units.data());
            }
        sink += next_units[0];
    };

    const std::vector<Kernel> kernel_list = {
        {"filter window, mean", "window face", window_items,
         [&](const kernels::Kernels &k) { windows(k, false); }},
        {"filter window, linear fit", "window face", window_items,
         [&](const kernels::Kernels &k) { windows(k, true); }},
        {"CG start (r = B - M x)", "row", static_cast<double>(n),
         [&](const kernels::Kernels &k) {
             k.cg_start(M, n, 3, 0, n, B.data(), x.data(), w.inverse_diagonal.data(), r.data(),
                        p.data(), q.data(), sums);
         }},
        {"CG product (q = M p)", "row", static_cast<double>(n),
         [&](const kernels::Kernels &k) { k.cg_product(M, n, 3, 0, n, p.data(), q.data(), sums); }},
        {"CG update (x, r)", "row", static_cast<double>(n),
         [&](const kernels::Kernels &k) {
             k.cg_update(n, 3, 0, n, alpha, p.data(), q.data(), w.inverse_diagonal.data(), x.data(),
                         r.data(), sums);
         }},
        {"CG direction (p)", "row", static_cast<double>(n),
         [&](const kernels::Kernels &k) {
             k.cg_direction(n, 3, 0, n, beta, r.data(), w.inverse_diagonal.data(), p.data());
         }},
        {"fusion model layers", "face", static_cast<double>(m / kModelFaces * kModelFaces),
         model_layers},
        {"umbrella step (uniform)", "vertex", static_cast<double>(n),
         [&](const kernels::Kernels &k) {
             k.umbrella_step(nb.offsets.data(), nb.items.data(), nullptr, nullptr,
                             mesh.positions.data(), 0.5, 0, static_cast<int>(n), out.data());
         }},
    };

    std::vector<kernels::Isa> variants;
    for (int i = 0; i < kernels::kIsaCount; ++i)
        if (kernels::isa_available(static_cast<kernels::Isa>(i)))
            variants.push_back(static_cast<kernels::Isa>(i));
    std::printf("%s%s: %lld vertices, %d faces, %.1f faces per window; one thread, best of %d\n",
                markdown ? "" : "# ", path.c_str(), static_cast<long long>(n), m, window_items / m,
                repeat);
    if (markdown) {
        std::printf("\n| kernel | unit |");
        for (kernels::Isa isa : variants)
            std::printf(" %s ns |", kernels::isa_name(isa));
        std::printf(" best / baseline |\n|---|---|");
        for (std::size_t i = 0; i <= variants.size(); ++i)
            std::printf("---|");
        std::printf("\n");
    }
    for (const Kernel &kernel : kernel_list) {
        std::vector<double> ns;
        for (kernels::Isa isa : variants) {
            kernels::use_isa(isa);
            const kernels::Kernels &k = kernels::kernels();
            ns.push_back(best_seconds(repeat, [&] { kernel.run(k); }) * 1e9 / kernel.items);
        }
        const double ratio = *std::min_element(ns.begin(), ns.end()) / ns.front();
        if (markdown) {
            std::printf("| %s | %s |", kernel.name, kernel.unit);
            for (double v : ns)
                std::printf(" %.2f |", v);
            std::printf(" %.2f |\n", ratio);
        } else {
            std::printf("%-28s", kernel.name);
            for (std::size_t i = 0; i < ns.size(); ++i)
                std::printf("  %s %7.2f ns/%s", kernels::isa_name(variants[i]), ns[i], kernel.unit);
            std::printf("  (best %.2fx)\n", ratio);
        }
    }
    // The filter's search window walk (geometry/neighbourhood.hpp): compiled once, not per
    // variant; one face at a time and two interleaved, as the filter walks them.
    NeighbourhoodWalker walker(mesh);
    FillVector<int> window, second;
    const double radius = 3.0 * mean_edge;
    const double single = best_seconds(repeat, [&] {
        for (int t = 0; t < m; ++t)
            walker.faces_within(t, w.g.barycenters, radius, most_faces_within(3.0), window);
        sink += static_cast<double>(window.size());
    });
    const double paired = best_seconds(repeat, [&] {
        for (int t = 0; t + 1 < m; t += 2)
            walker.faces_within_pair(t, t + 1, w.g.barycenters, radius, most_faces_within(3.0),
                                     window, second);
        sink += static_cast<double>(second.size());
    });
    std::printf("%ssearch window walk (every variant): %.1f ns a window one face at a time, "
                "%.1f ns in pairs\n",
                markdown ? "\n" : "", single * 1e9 / m, paired * 1e9 / (m - m % 2));
    return sink == 12345.678 ? 1 : 0;
}
