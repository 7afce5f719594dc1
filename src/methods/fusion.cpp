// The fused default (fusion.hpp). After the candidates and their weights:
//  - the fused field: per face t the tangent projector I - m m^T of the unit normal
//    m = normalise(sum_k w_k(t) n_k(t)), n_k(t) candidate k's face normal;
//  - Poisson reconstruction with barycenter constraints (Wu et al. 2011, Eqs. 5-9) from the
//    fused field, on the adapted filter's mesh with its barycenters as the targets, then, on a
//    closed mesh, the input's volume restored (geometry/measures.hpp).
// The solve makes one surface of a per-face choice of normals, its positions staying where the
// filter put them. The alternative, the blended candidates' mesh and barycenters, measured the
// same on the six validation meshes of bench/fusion/training_meshes.txt (sigma 0.1, 0.2, 0.3,
// isotropic and scanner noise, 36 cases: normal error ratio 1.000, P2S 0.984), but on a
// latitude-longitude sphere the smoothers' tangential drift and uneven shrinkage stay in it
// (the Python example: mean distance to the sphere 0.0072 against 0.0024).
// fusion_solve 0 (the ablation) blends the candidates' positions instead: each vertex with the
// mean of its faces' weights.
#include "methods/fusion.hpp"

#include "core/parallel.hpp"
#include "geometry/boundary_slide.hpp"
#include "geometry/face_gradients.hpp"
#include "geometry/measures.hpp"
#include "geometry/noise_estimate.hpp"
#include "methods/fusion_model.hpp"
#include "methods/laplacian.hpp"
#include "methods/taubin.hpp"
#include "solve/poisson_reconstruction.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

namespace mdn::fusion {
namespace {

// Progress: what follows the filter's rounds, in units of one of its rounds (gradient_nlm's
// following_cost): the two smoothers, the fused field (features and model), and the Poisson
// solve with its assembly. Relative to a round the fusion grows with the mesh (its
// neighbourhood passes leave the cache), and the solve beyond 416k faces (more iterations);
// measured on meshes of 5k-3.3M faces, 2 cores (bench/progress.py --eta).
struct TailCosts {
    double smooth, fuse, solve;
    double total() const { return smooth + fuse + solve; }
};

TailCosts tail_costs(int faces) {
    const double scale = std::log2(std::max(faces, 20000) / 20000.0); // 0 at 20k faces
    return {0.08, 0.35 + 0.08 * scale, 0.3 + 0.18 * std::max(0.0, scale - 5.4)};
}

constexpr double kAssembledAt = 0.35; // of the solve's cost: the system's assembly
constexpr int kFarFromBoundary = 10;  // rings: the boundary distance feature's cap
constexpr int kWideSmoothing = 4;     // neighbourhood averages of the second context scale
constexpr int kModelBlock = 128;      // faces a matrix product of the model takes
constexpr int kModelChunk = 256;      // blocks of the model between two progress reports

double angle(const Vec3 &a, const Vec3 &b) { return std::acos(std::clamp(a.dot(b), -1.0, 1.0)); }

// Twice the area vector of each face, (p1 - p0) x (p2 - p0).
Vec3 area_vector(const Points &p, const Triangle &t) {
    const Vec3 p0 = point(p, t[0]);
    return (point(p, t[1]) - p0).cross(point(p, t[2]) - p0);
}

// A face's unit normal (zero for a degenerate face).
Vec3 unit_normal(const Points &positions, const Triangle &t) {
    const Vec3 a = area_vector(positions, t);
    const double norm = a.norm();
    return norm > 0.0 ? Vec3(a / norm) : Vec3(Vec3::Zero());
}

// Per face: the unit area-weighted normal of the faces sharing a vertex with it, the local
// reference the face's bending is measured against (zero where it vanishes).
void frame_normals(const Mesh &mesh, const Points &p, int threads, Vec3Array &out) {
    fan_normals(
        mesh, threads, [&](int f) { return area_vector(p, mesh.triangles[f]); },
        [](int) { return Vec3(Vec3::Zero()); }, out);
}

// One neighbourhood average of per-face rows of width columns: each vertex the mean of its
// faces' rows, then each face the mean of its corners' (from the vertex means only, so target
// may be source: the passes after the first average in place).
// (Every array is filled by the parallel loops: a serial zero fill of them took a fifth of the
// fusion's features at 3.3M faces.)
void average_over_neighbourhood(const Mesh &mesh, const FillVector<float> &source, int width,
                                int threads, FillVector<float> &vertex_scratch,
                                FillVector<float> &target) {
    const Adjacency &vf = mesh.topology.vertex_faces;
    const std::size_t w = static_cast<std::size_t>(width);
    vertex_scratch.resize(static_cast<std::size_t>(mesh.vertex_count()) * w);
    parallel_for(threads, mesh.vertex_count(), [&](int v) {
        float *row = &vertex_scratch[static_cast<std::size_t>(v) * w];
        std::fill_n(row, w, 0.0f);
        const int count = vf.size(v);
        if (count == 0) return;
        for (int s = vf.begin(v); s < vf.end(v); ++s) {
            const float *face = &source[static_cast<std::size_t>(vf.items[s]) * w];
            for (std::size_t j = 0; j < w; ++j)
                row[j] += face[j];
        }
        for (std::size_t j = 0; j < w; ++j)
            row[j] /= static_cast<float>(count);
    });
    target.resize(source.size());
    parallel_for(threads, mesh.triangle_count(), [&](int t) {
        const Triangle &tri = mesh.triangles[t];
        float *row = &target[static_cast<std::size_t>(t) * w];
        for (std::size_t j = 0; j < w; ++j)
            row[j] = (vertex_scratch[tri[0] * w + j] + vertex_scratch[tri[1] * w + j] +
                      vertex_scratch[tri[2] * w + j]) /
                     3.0f;
    });
}

// Rings from each vertex to the nearest open-boundary vertex, at most kFarFromBoundary.
std::vector<int> boundary_rings(const Mesh &mesh) {
    const int n = mesh.vertex_count();
    std::vector<int> rings(static_cast<std::size_t>(n), kFarFromBoundary);
    std::deque<int> queue;
    for (int v = 0; v < n; ++v)
        if (mesh.topology.is(v, kVertexBoundary)) {
            rings[v] = 0;
            queue.push_back(v);
        }
    const Adjacency &nb = mesh.topology.vertex_neighbours;
    while (!queue.empty()) {
        const int v = queue.front();
        queue.pop_front();
        if (rings[v] + 1 >= kFarFromBoundary) continue;
        for (int s = nb.begin(v); s < nb.end(v); ++s)
            if (rings[nb.items[s]] > rings[v] + 1) {
                rings[nb.items[s]] = rings[v] + 1;
                queue.push_back(nb.items[s]);
            }
    }
    return rings;
}

// Each vertex the candidates' positions blended with the mean of its faces' weights (fixed and
// unused vertices stay).
void blend_positions(const Mesh &mesh, const Candidates &candidates,
                     const std::vector<double> &weights, const VertexMask &fixed, int threads,
                     Points &out) {
    const Adjacency &vf = mesh.topology.vertex_faces;
    const Points &input = candidates.positions[kInput];
    out.resize(mesh.vertex_count(), 3);
    parallel_for(threads, mesh.vertex_count(), [&](int v) {
        if (vf.size(v) == 0 || fixed[v]) {
            out.row(v) = input.row(v);
            return;
        }
        double w[kCandidateCount] = {};
        for (int s = vf.begin(v); s < vf.end(v); ++s)
            for (int k = 0; k < kCandidateCount; ++k)
                w[k] += weights[static_cast<std::size_t>(vf.items[s]) * kCandidateCount + k];
        Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
        for (int k = 0; k < kCandidateCount; ++k)
            sum += w[k] * candidates.positions[k].row(v);
        out.row(v) = sum / static_cast<double>(vf.size(v));
    });
}

} // namespace

void face_normals(const Mesh &mesh, const Points &positions, int threads, Vec3Array &out) {
    out.resize(static_cast<std::size_t>(mesh.triangle_count()));
    parallel_for(threads, mesh.triangle_count(),
                 [&](int t) { out[t] = unit_normal(positions, mesh.triangles[t]); });
}

void make_candidates(const Mesh &mesh, const Points &input, const VertexMask &fixed,
                     const gradient_nlm::Options &options, Progress &progress, Candidates &out) {
    const int threads = resolve_threads(options.threads);
    gradient_nlm::Options adapted = options;
    adapted.shape = gradient_nlm::Shape::Prismatic;
    // The filter's rounds run free: held vertices inside them cost more than the final
    // projection does (bench/results/deviation_limit.md); the smoothers below respect it.
    adapted.trust_radius = 0.0;
    gradient_nlm::RunRecord record;
    record.keep_first_round = true;
    record.keep_system = true;
    adapted.record = &record;
    const TailCosts costs = tail_costs(mesh.triangle_count());
    adapted.following_cost = costs.total();
    gradient_nlm::run(mesh, input, fixed, adapted, progress, out.positions[kAdapted]);
    // What is left of the fraction, shared by the costs of what follows.
    const double filtered = progress.fraction();
    const double smoothed = filtered + (1.0 - filtered) * costs.smooth / costs.total();
    out.positions[kFirstRound].swap(record.first_round);
    out.system = std::move(record.system);
    out.rounds = record.rounds;
    if (options.record) options.record->rounds = record.rounds;
    out.mean_edge = mean_edge_length(mesh, input, threads);
    if (options.noise_level > 0.0) {
        out.noise = options.noise_level;
    } else {
        const double noise = record.input_noise > 0.0 ? record.input_noise
                                                      : estimate_noise_sigma(mesh, input, threads);
        out.noise = out.mean_edge > 0.0 ? noise / out.mean_edge : 0.0;
    }

    // The smoothers hold the open boundary, as their own defaults do (they would shrink it).
    const VertexMask held = with_open_boundary(mesh.topology, fixed);
    taubin::Options taubin_options;
    taubin_options.threads = options.threads;
    taubin_options.trust_radius = options.trust_radius;
    progress.set_outer_range(filtered, 0.5 * (filtered + smoothed));
    taubin::run(mesh, input, held, taubin_options, progress, out.positions[kTaubin]);
    laplacian::Options laplacian_options;
    laplacian_options.threads = options.threads;
    laplacian_options.trust_radius = options.trust_radius;
    progress.set_outer_range(0.5 * (filtered + smoothed), smoothed);
    laplacian::run(mesh, input, held, laplacian_options, progress, out.positions[kLaplacian]);
    copy_rows(threads, input, out.positions[kInput]);
    progress.set_outer_range(smoothed, 1.0); // the fusion's own stages
}

void candidate_normals(const Mesh &mesh, const Candidates &candidates, int threads,
                       CandidateNormals &out) {
    for (int k = 0; k < kCandidateCount; ++k)
        face_normals(mesh, candidates.positions[k], threads, out[k]);
}

void FaceFeatures::row(int t, float *out) const {
    const std::size_t at = static_cast<std::size_t>(t) * kLocalFeatures;
    std::copy_n(&local[at], kLocalFeatures, out);
    std::copy_n(&near[at], kLocalFeatures, out + kLocalFeatures);
    std::copy_n(&wide[at], kLocalFeatures, out + 2 * kLocalFeatures);
    out[3 * kLocalFeatures] = noise;
    out[3 * kLocalFeatures + 1] = rounds;
    out[3 * kLocalFeatures + 2] = static_cast<float>(boundary[static_cast<std::size_t>(t)]) /
                                  static_cast<float>(kFarFromBoundary);
}

void face_features(const Mesh &mesh, const Candidates &candidates, const CandidateNormals &normals,
                   int threads, FaceFeatures &out, Progress *progress) {
    // The local features take about a third of the time, each neighbourhood average a sixth.
    constexpr double kLocalShare = 0.3;
    const auto report = [&](double fraction) {
        if (progress) progress->report(fraction, "fuse");
    };
    const int m = mesh.triangle_count();
    const Points &input = candidates.positions[kInput];
    const double inverse_edge = candidates.mean_edge > 0.0 ? 1.0 / candidates.mean_edge : 0.0;
    const Points &adapted = candidates.positions[kAdapted];
    const double mean_area =
        parallel_sum(
            threads, m, 0.0,
            [&](std::int64_t t) {
                return area_vector(adapted, mesh.triangles[static_cast<std::size_t>(t)]).norm();
            }) /
        std::max(m, 1);

    const std::size_t local_width = kLocalFeatures;
    out.local.resize(static_cast<std::size_t>(m) * local_width);
    {
        Vec3Array input_frames, adapted_frames, taubin_frames;
        frame_normals(mesh, input, threads, input_frames);
        frame_normals(mesh, adapted, threads, adapted_frames);
        frame_normals(mesh, candidates.positions[kTaubin], threads, taubin_frames);
        parallel_for(threads, m, [&](int t) {
            float *f = &out.local[static_cast<std::size_t>(t) * local_width];
            int j = 0;
            for (int k = kAdapted; k < kCandidateCount; ++k)
                f[j++] = static_cast<float>(angle(normals[k][t], normals[kInput][t]));
            for (int a = kAdapted; a < kCandidateCount; ++a)
                for (int b = a + 1; b < kCandidateCount; ++b)
                    f[j++] = static_cast<float>(angle(normals[a][t], normals[b][t]));
            f[j++] = static_cast<float>(angle(normals[kInput][t], input_frames[t]));
            f[j++] = static_cast<float>(angle(normals[kAdapted][t], adapted_frames[t]));
            f[j++] = static_cast<float>(angle(normals[kTaubin][t], taubin_frames[t]));
            const Triangle &tri = mesh.triangles[t];
            for (int k = kAdapted; k < kCandidateCount; ++k) {
                double moved = 0.0;
                for (int c = 0; c < 3; ++c)
                    moved += (candidates.positions[k].row(tri[c]) - input.row(tri[c])).norm();
                f[j++] = static_cast<float>(moved / 3.0 * inverse_edge);
            }
            const double area = area_vector(adapted, tri).norm();
            f[j++] = static_cast<float>(mean_area > 0.0 && area > 0.0
                                            ? std::clamp(std::log(area / mean_area), -5.0, 5.0)
                                            : -5.0);
        });
    }

    report(kLocalShare);
    const auto averaged = [&](int passes) {
        report(kLocalShare + (1.0 - kLocalShare) * passes / (kWideSmoothing + 0.5));
    };
    FillVector<float> scratch;
    average_over_neighbourhood(mesh, out.local, kLocalFeatures, threads, scratch, out.near);
    averaged(1);
    for (int pass = 1; pass < kWideSmoothing; ++pass) {
        average_over_neighbourhood(mesh, pass == 1 ? out.near : out.wide, kLocalFeatures, threads,
                                   scratch, out.wide);
        averaged(pass + 1);
    }
    const std::vector<int> rings = boundary_rings(mesh);
    out.boundary.resize(static_cast<std::size_t>(m));
    parallel_for(threads, m, [&](int t) {
        const Triangle &tri = mesh.triangles[t];
        out.boundary[static_cast<std::size_t>(t)] =
            static_cast<std::uint8_t>(std::min({rings[tri[0]], rings[tri[1]], rings[tri[2]]}));
    });
    out.noise = static_cast<float>(candidates.noise);
    out.rounds = static_cast<float>(candidates.rounds);
}

void freeform_weights(int faces, std::vector<double> &out) {
    double fixed[kCandidateCount];
    fusion_model::softmax(fusion_model::kModel.freeform, kCandidateCount, fixed);
    out.resize(static_cast<std::size_t>(faces) * kCandidateCount);
    for (std::size_t at = 0; at < out.size(); at += kCandidateCount)
        std::copy_n(fixed, kCandidateCount, &out[at]);
}

void fusion_weights(const FaceFeatures &features, int threads, std::vector<double> &out,
                    Progress *progress) {
    const fusion_model::Model &model = fusion_model::kModel;
    const int m = features.face_count();
    out.resize(static_cast<std::size_t>(m) * kCandidateCount);
    // Blocks of kModelBlock faces, the same partition for any thread count; progress between
    // chunks of them.
    const int blocks = (m + kModelBlock - 1) / kModelBlock;
    for_chunks(
        blocks, kModelChunk,
        [&](int first_block, int last_block) {
            parallel_for(threads, last_block - first_block, [&](int i) {
                const int b = first_block + i;
                const int first = b * kModelBlock, count = std::min(kModelBlock, m - first);
                float rows[kModelBlock * kFeatureCount];
                for (int r = 0; r < count; ++r)
                    features.row(first + r, rows + r * kFeatureCount);
                fusion_model::evaluate(model, rows, count,
                                       &out[static_cast<std::size_t>(first) * kCandidateCount]);
            });
        },
        [&](double done) {
            if (progress) progress->report(done, "fuse");
        });
}

void run(const Mesh &mesh, const Points &input, const VertexMask &fixed,
         const gradient_nlm::Options &options, Progress &progress, Points &out) {
    if (options.shape == gradient_nlm::Shape::Prismatic) {
        gradient_nlm::run(mesh, input, fixed, options, progress, out);
        return;
    }
    const int threads = resolve_threads(options.threads);
    const int m = mesh.triangle_count();
    Candidates candidates;
    make_candidates(mesh, input, fixed, options, progress, candidates);
    // Of the fusion's own part: the fused field (the features about three quarters of it, the
    // model most of the rest), then the solve.
    const TailCosts costs = tail_costs(m);
    const double fused = costs.fuse / (costs.fuse + costs.solve);
    const double normalled = 0.05 * fused, featured = 0.77 * fused, weighed = 0.98 * fused;
    progress.enter(0.0, normalled);
    progress.report(0.0, "fuse");
    std::vector<double> weights;
    if (options.shape == gradient_nlm::Shape::Auto) {
        FaceFeatures features;
        {
            // Memory at scale: the candidates' normals (400 MB at 3.3M faces) serve the
            // features only; the field below makes each face's own again.
            CandidateNormals normals;
            candidate_normals(mesh, candidates, threads, normals);
            progress.enter(normalled, featured);
            face_features(mesh, candidates, normals, threads, features, &progress);
        }
        progress.enter(featured, weighed);
        fusion_weights(features, threads, weights, &progress);
        progress.enter(weighed, fused);
    } else {
        freeform_weights(m, weights);
    }

    // The fused field, per face.
    Mat3Array field(static_cast<std::size_t>(m));
    parallel_for(threads, m, [&](int t) {
        const double *w = &weights[static_cast<std::size_t>(t) * kCandidateCount];
        const Triangle &tri = mesh.triangles[t];
        Vec3 normal = Vec3::Zero();
        for (int k = 0; k < kCandidateCount; ++k)
            normal += w[k] * unit_normal(candidates.positions[k], tri);
        const double norm = normal.norm();
        normal =
            norm > 0.0 ? Vec3(normal / norm) : unit_normal(candidates.positions[kAdapted], tri);
        field[t] = Mat3::Identity() - normal * normal.transpose();
    });

    progress.enter(fused, 1.0);
    if (options.fusion_solve) {
        // The adapted filter's mesh is the domain, its barycenters the targets and its
        // positions the start: the fused normals decide the shape, the filter's positions
        // anchor it (the smoothers' positions drift along the surface and shrink it unevenly).
        // Memory at scale: what made the field is not needed by the solve (at 3.3M faces the
        // weights, the other candidates, the field and the domain's gradients are about
        // 0.8 GB).
        std::vector<double>().swap(weights);
        for (int k = 0; k < kCandidateCount; ++k)
            if (k != kAdapted) Points().swap(candidates.positions[k]);
        const Points &adapted = candidates.positions[kAdapted];
        progress.enter(fused, fused + (1.0 - fused) * kAssembledAt);
        progress.report(0.0, "assemble");
        if (!candidates.system)
            candidates.system = std::make_unique<PoissonReconstruction>(
                mesh, fixed, input, options.barycenter_weight, options.formulation,
                SolverSettings{options.solver, options.solver_tolerance, threads});
        PoissonReconstruction &poisson = *candidates.system;
        if (poisson.factorises()) progress.report(0.0, "factorise");
        FaceGradients domain;
        compute_face_gradients(mesh, adapted, threads, domain);
        poisson.set_domain(domain);
        Points divergence_field;
        divergence(mesh, domain, field, threads, divergence_field);
        Mat3Array().swap(field);
        Mat3Array().swap(domain.gradients);
        Vec3Array().swap(domain.normals);
        FillVector<double>().swap(domain.areas);
        progress.enter(fused + (1.0 - fused) * kAssembledAt, 1.0);
        progress.report(0.0, "solve");
        poisson.solve(divergence_field, domain.barycenters, adapted, out,
                      [&](double fraction) { progress.report(fraction, "solve"); });
    } else {
        progress.report(0.0, "blend");
        blend_positions(mesh, candidates, weights, fixed, threads, out);
    }
    const BoundarySlide boundary(mesh, fixed);
    if (!boundary.empty()) boundary.apply(input, out);
    if (options.preserve_volume && is_closed(mesh))
        restore_volume(mesh, fixed, signed_volume(mesh, input, threads), threads, out);
    progress.report(1.0, "solve");
    progress.set_outer_range(0.0, 1.0);
}

} // namespace mdn::fusion
