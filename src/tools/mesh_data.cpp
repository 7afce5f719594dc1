#include "tools/mesh_data.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>

namespace mdn::tools {

namespace {

using Point = std::array<double, 3>;

Point at(const MeshData &data, std::size_t v) {
    return {data.xyz[3 * v], data.xyz[3 * v + 1], data.xyz[3 * v + 2]};
}

double distance(const Point &a, const Point &b) {
    const double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
    return std::sqrt(x * x + y * y + z * z);
}

Point cross(const Point &a, const Point &b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

double dot(const Point &a, const Point &b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Point minus(const Point &a, const Point &b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

void add_triangle(MeshData &data, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    data.triangles.insert(data.triangles.end(), {a, b, c});
}

std::uint32_t add_vertex(MeshData &data, double x, double y, double z) {
    data.xyz.insert(data.xyz.end(), {x, y, z});
    return static_cast<std::uint32_t>(data.vertex_count() - 1);
}

} // namespace

void subdivide_midpoints(MeshData &data) {
    // Midpoint of each undirected edge, found through a hash of (min, max) vertex pairs.
    std::unordered_map<std::uint64_t, std::uint32_t> midpoints;
    midpoints.reserve(data.triangles.size());
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
        const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
        auto [found, inserted] = midpoints.emplace(key, 0);
        if (inserted)
            found->second = add_vertex(data, (data.xyz[3 * a] + data.xyz[3 * b]) / 2,
                                       (data.xyz[3 * a + 1] + data.xyz[3 * b + 1]) / 2,
                                       (data.xyz[3 * a + 2] + data.xyz[3 * b + 2]) / 2);
        return found->second;
    };
    std::vector<std::uint32_t> coarse;
    coarse.swap(data.triangles);
    data.triangles.reserve(4 * coarse.size());
    for (std::size_t f = 0; f < coarse.size(); f += 3) {
        const std::uint32_t a = coarse[f], b = coarse[f + 1], c = coarse[f + 2];
        const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
        add_triangle(data, a, ab, ca);
        add_triangle(data, b, bc, ab);
        add_triangle(data, c, ca, bc);
        add_triangle(data, ab, bc, ca);
    }
}

MeshData icosphere(int level, double radius) {
    MeshData data;
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    const double base[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (const auto &v : base)
        add_vertex(data, v[0], v[1], v[2]);
    data.triangles = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                      4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
                      6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
    for (int l = 0; l < level; ++l)
        subdivide_midpoints(data);
    for (std::size_t v = 0; v < data.vertex_count(); ++v) {
        double *p = &data.xyz[3 * v];
        const double scale = radius / std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        for (int k = 0; k < 3; ++k)
            p[k] *= scale;
    }
    return data;
}

MeshData uv_sphere(int rings, int segments, double radius) {
    MeshData data;
    const double pi = std::acos(-1.0);
    add_vertex(data, 0, 0, radius);
    add_vertex(data, 0, 0, -radius);
    for (int i = 1; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const double theta = pi * i / rings, phi = 2 * pi * j / segments;
            add_vertex(data, radius * std::sin(theta) * std::cos(phi),
                       radius * std::sin(theta) * std::sin(phi), radius * std::cos(theta));
        }
    const auto v = [&](int i, int j) {
        return static_cast<std::uint32_t>(2 + (i - 1) * segments + j % segments);
    };
    for (int j = 0; j < segments; ++j) {
        data.triangles.insert(data.triangles.end(), {0, v(1, j), v(1, j + 1)});
        data.triangles.insert(data.triangles.end(), {1, v(rings - 1, j + 1), v(rings - 1, j)});
    }
    for (int i = 1; i + 1 < rings; ++i)
        for (int j = 0; j < segments; ++j)
            data.triangles.insert(data.triangles.end(), {v(i, j), v(i + 1, j), v(i + 1, j + 1),
                                                         v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    return data;
}

MeshData torus(double major_radius, double minor_radius, int nu, int nv) {
    MeshData data;
    const double pi = std::acos(-1.0);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
            add_vertex(data, (major_radius + minor_radius * std::cos(v)) * std::cos(u),
                       (major_radius + minor_radius * std::cos(v)) * std::sin(u),
                       minor_radius * std::sin(v));
        }
    auto id = [&](int i, int j) { return static_cast<std::uint32_t>((i % nu) * nv + (j % nv)); };
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            add_triangle(data, id(i, j), id(i + 1, j), id(i + 1, j + 1));
            add_triangle(data, id(i, j), id(i + 1, j + 1), id(i, j + 1));
        }
    return data;
}

MeshData box(int n, double size) {
    MeshData data;
    std::map<std::tuple<int, int, int>, std::uint32_t> index;
    const double h = size / 2;
    auto vertex = [&](int i, int j, int k) {
        const auto key = std::make_tuple(i, j, k);
        auto found = index.find(key);
        if (found != index.end()) return found->second;
        const std::uint32_t v =
            add_vertex(data, -h + size * i / n, -h + size * j / n, -h + size * k / n);
        index.emplace(key, v);
        return v;
    };
    // Each face: fixed axis at 0 or n; (a, b) run over the two other axes, ordered so that the
    // normal points outwards.
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side)
            for (int a = 0; a < n; ++a)
                for (int b = 0; b < n; ++b) {
                    auto grid = [&](int da, int db) {
                        int c[3];
                        c[axis] = side * n;
                        c[(axis + 1) % 3] = a + da;
                        c[(axis + 2) % 3] = b + db;
                        return vertex(c[0], c[1], c[2]);
                    };
                    const std::uint32_t v00 = grid(0, 0), v10 = grid(1, 0), v11 = grid(1, 1),
                                        v01 = grid(0, 1);
                    if (side == 1) {
                        add_triangle(data, v00, v10, v11);
                        add_triangle(data, v00, v11, v01);
                    } else {
                        add_triangle(data, v00, v11, v10);
                        add_triangle(data, v00, v01, v11);
                    }
                }
    return data;
}

MeshData grid_patch(int n, double size) {
    MeshData data;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j)
            add_vertex(data, size * i / n, size * j / n, 0.0);
    auto id = [&](int i, int j) { return static_cast<std::uint32_t>(i * (n + 1) + j); };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            add_triangle(data, id(i, j), id(i + 1, j), id(i + 1, j + 1));
            add_triangle(data, id(i, j), id(i + 1, j + 1), id(i, j + 1));
        }
    return data;
}

std::vector<bool> used_vertices(const MeshData &data) {
    std::vector<bool> used(data.vertex_count());
    for (std::uint32_t v : data.triangles)
        used[v] = true;
    return used;
}

double mean_edge_length(const MeshData &data) {
    std::vector<std::uint64_t> edges;
    edges.reserve(data.triangles.size());
    for (std::size_t f = 0; f < data.triangles.size(); f += 3)
        for (int k = 0; k < 3; ++k) {
            const std::uint64_t a = data.triangles[f + k], b = data.triangles[f + (k + 1) % 3];
            edges.push_back(std::min(a, b) << 32 | std::max(a, b));
        }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    double sum = 0.0;
    for (std::uint64_t e : edges)
        sum += distance(at(data, e >> 32), at(data, e & 0xffffffffu));
    return edges.empty() ? 0.0 : sum / static_cast<double>(edges.size());
}

std::vector<double> vertex_normals(const MeshData &data) {
    std::vector<double> normals(data.xyz.size(), 0.0);
    for (std::size_t t = 0; t < data.triangle_count(); ++t) {
        const double *p[3];
        for (int k = 0; k < 3; ++k)
            p[k] = &data.xyz[3 * data.triangles[3 * t + k]];
        const double n[3] = {
            (p[1][1] - p[0][1]) * (p[2][2] - p[0][2]) - (p[1][2] - p[0][2]) * (p[2][1] - p[0][1]),
            (p[1][2] - p[0][2]) * (p[2][0] - p[0][0]) - (p[1][0] - p[0][0]) * (p[2][2] - p[0][2]),
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0])};
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 3; ++c)
                normals[3 * data.triangles[3 * t + k] + c] += n[c];
    }
    for (std::size_t v = 0; v < data.vertex_count(); ++v) {
        double *n = &normals[3 * v];
        const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int c = 0; c < 3; ++c)
            n[c] = length > 0 ? n[c] / length : 0.0;
    }
    return normals;
}

std::vector<double> signed_deviation(const MeshData &input, const MeshData &result) {
    if (input.xyz.size() != result.xyz.size())
        throw std::runtime_error("the deviation needs the same vertices before and after");
    const std::vector<double> normals = vertex_normals(input);
    std::vector<double> out(input.vertex_count());
    for (std::size_t v = 0; v < out.size(); ++v)
        for (int c = 0; c < 3; ++c)
            out[v] += (result.xyz[3 * v + c] - input.xyz[3 * v + c]) * normals[3 * v + c];
    return out;
}

std::array<std::uint8_t, 3> deviation_colour(double deviation, double range) {
    const double t = range > 0 ? std::clamp(deviation / range, -1.0, 1.0) : 0.0;
    const auto level = [](double x) { return static_cast<std::uint8_t>(std::lround(255.0 * x)); };
    if (t >= 0) return {255, level(1.0 - t), level(1.0 - t)};
    return {level(1.0 + t), level(1.0 + t), 255};
}

double bounding_box_diagonal(const MeshData &data) {
    const std::vector<bool> used = used_vertices(data);
    Point lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (std::size_t v = 0; v < data.vertex_count(); ++v)
        if (used[v])
            for (int k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], data.xyz[3 * v + k]);
                hi[k] = std::max(hi[k], data.xyz[3 * v + k]);
            }
    const double d = distance(hi, lo);
    return std::isfinite(d) ? d : 0.0;
}

std::optional<MeshData> generated_shape(const std::string &name) {
    if (name == "box") return box(24, 1.0);
    if (name == "sphere") return icosphere(4, 1.0);
    if (name == "torus") return torus(1.0, 0.35, 96, 36);
    if (name == "uvsphere") return uv_sphere(48, 96, 1.0);
    return std::nullopt;
}

double signed_volume(const MeshData &data) {
    double volume = 0.0;
    for (std::size_t f = 0; f < data.triangles.size(); f += 3)
        volume += dot(at(data, data.triangles[f]),
                      cross(at(data, data.triangles[f + 1]), at(data, data.triangles[f + 2])));
    return volume / 6.0;
}

void add_gaussian_noise(MeshData &data, double level, std::uint64_t seed,
                        NoiseDirection direction) {
    const std::vector<bool> used = used_vertices(data);
    const double sigma = level * mean_edge_length(data);
    std::vector<Point> normals(data.vertex_count(), Point{0, 0, 0});
    if (direction != NoiseDirection::Isotropic)
        for (std::size_t f = 0; f < data.triangles.size(); f += 3) {
            const Point p0 = at(data, data.triangles[f]);
            const Point area = cross(minus(at(data, data.triangles[f + 1]), p0),
                                     minus(at(data, data.triangles[f + 2]), p0));
            for (int k = 0; k < 3; ++k)
                for (int c = 0; c < 3; ++c)
                    normals[data.triangles[f + k]][c] += area[c];
        }
    std::mt19937_64 engine(seed);
    const double pi = std::acos(-1.0);
    auto uniform = [&] { return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53; };
    auto gaussian = [&] {
        return std::sqrt(-2.0 * std::log(uniform())) * std::cos(2 * pi * uniform());
    };
    // Scanner: the six views, the axes of a random rotation (a normalised random quaternion),
    // each with its registration shift.
    Point views[6];
    double shifts[6];
    if (direction == NoiseDirection::Scanner) {
        double q[4], length = 0;
        for (double &c : q) {
            c = gaussian();
            length += c * c;
        }
        length = std::sqrt(length);
        const double w = q[0] / length, x = q[1] / length, y = q[2] / length, z = q[3] / length;
        const Point axes[3] = {{1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)},
                               {2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)},
                               {2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)}};
        for (int k = 0; k < 6; ++k) {
            for (int c = 0; c < 3; ++c)
                views[k][c] = (k % 2 ? -1.0 : 1.0) * axes[k / 2][c];
            shifts[k] = 0.3 * sigma * gaussian();
        }
    }
    for (std::size_t v = 0; v < data.vertex_count(); ++v) {
        if (!used[v]) continue;
        if (direction == NoiseDirection::Scanner) {
            const double length = std::sqrt(dot(normals[v], normals[v]));
            int seen = 0;
            double facing = -2.0;
            for (int k = 0; k < 6; ++k) {
                const double c = length > 0 ? dot(normals[v], views[k]) / length : 0.0;
                if (c > facing) facing = c, seen = k;
            }
            double offset = sigma * gaussian() / std::max(facing, 0.5) + shifts[seen];
            if (uniform() < 0.002) offset += (uniform() < 0.5 ? -5.0 : 5.0) * sigma;
            for (int c = 0; c < 3; ++c)
                data.xyz[3 * v + c] += offset * views[seen][c];
            continue;
        }
        if (direction == NoiseDirection::Normal) {
            const double length = std::sqrt(dot(normals[v], normals[v]));
            const double r = std::sqrt(-2.0 * std::log(uniform())), angle = 2 * pi * uniform();
            const double offset = length > 0 ? sigma * r * std::cos(angle) / length : 0.0;
            for (int c = 0; c < 3; ++c)
                data.xyz[3 * v + c] += offset * normals[v][c];
            continue;
        }
        for (int k = 0; k < 3; k += 2) {
            // Box-Muller: two independent normals per pair of uniforms.
            const double r = std::sqrt(-2.0 * std::log(uniform())), angle = 2 * pi * uniform();
            data.xyz[3 * v + k] += sigma * r * std::cos(angle);
            if (k + 1 < 3) data.xyz[3 * v + k + 1] += sigma * r * std::sin(angle);
        }
    }
}

Comparison compare(const MeshData &reference, const MeshData &result) {
    auto counts = [](const MeshData &m) {
        return std::to_string(m.vertex_count()) + " vertices, " +
               std::to_string(m.triangle_count()) + " triangles";
    };
    if (reference.vertex_count() != result.vertex_count() ||
        reference.triangle_count() != result.triangle_count())
        throw std::runtime_error("the meshes do not share their connectivity: " +
                                 counts(reference) + " against " + counts(result));
    if (reference.triangles != result.triangles)
        throw std::runtime_error("the meshes do not share their connectivity: both have " +
                                 counts(reference) + " but the triangles differ");
    const std::vector<bool> used = used_vertices(reference);
    Comparison c{};
    c.volume_ratio = signed_volume(result) / signed_volume(reference);
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t v = 0; v < reference.vertex_count(); ++v)
        if (used[v]) {
            const double d = distance(at(reference, v), at(result, v));
            sum += d;
            ++count;
            c.max_vertex_distance = std::max(c.max_vertex_distance, d);
        }
    c.mean_vertex_distance = count ? sum / static_cast<double>(count) : 0.0;
    c.bbox_diagonal = bounding_box_diagonal(reference);
    double angle_sum = 0.0;
    for (std::size_t f = 0; f < reference.triangles.size(); f += 3) {
        auto normal = [&](const MeshData &m) {
            const Point p0 = at(m, m.triangles[f]);
            return cross(minus(at(m, m.triangles[f + 1]), p0),
                         minus(at(m, m.triangles[f + 2]), p0));
        };
        const Point a = normal(reference), b = normal(result);
        const Point axb = cross(a, b);
        angle_sum += std::atan2(std::sqrt(dot(axb, axb)), dot(a, b));
    }
    c.mean_normal_error_deg =
        angle_sum / static_cast<double>(reference.triangle_count()) * 180.0 / std::acos(-1.0);
    return c;
}

} // namespace mdn::tools
