// Gradient-field non-local means (Wu, Xu, Xia 2011), the library's default method.
//
// One iteration on the mesh P entering it:
//  1. the gradient field G(t) = sum_a grad phi_a p_a^T of the coordinates, per face;
//  2. a similarity descriptor per face (geometry/patch_descriptor.hpp): a bicubic B-spline
//     height patch over the face's 2-ring, sampled s x s;
//  3. non-local means of the field (Eqs. 10-11): w(t) = sum c(t,t') G(t') / sum c(t,t') over
//     the faces t' of a search window, c = exp(-||P_t - P_t'||^2_{2,a} / h_t^2), with
//     h_t = h_scale x (spread of the edge lengths around t);
//  4. Poisson reconstruction with barycenter constraints (solve/poisson_reconstruction.hpp),
//     Laplacian and divergence built on the "domain" mesh, barycenter targets from P.
//
// Choices where the paper is silent (also in README):
//  - The field is per face, so descriptors are built at faces: centre = barycenter, frame normal
//    = area-weighted mean normal of the faces sharing a vertex with t, data = the vertices
//    within 2 rings of t's corners.
//  - Search window: faces reached from t across shared edges whose barycenters lie within
//    search_radius x (mean edge length) of t's. search_radius 0 leaves the field unfiltered.
//  - Edge-length spread: the standard deviation of the lengths of the edges at t's corners,
//    floored at spread_floor x (mean edge length), so a perfectly regular mesh keeps h > 0.
//  - Patch distance: sum_k g_k (P_t[k] - P_t'[k])^2 with Gaussian sample weights g (standard
//    deviation patch_sigma, in samples) normalised to sum 1: a weighted mean squared height
//    difference, in length^2 like h^2.
// Beyond the paper, each 0 = the paper's behaviour:
//  - normal_sigma: the weight also has exp(-|n_t - n_t'|^2 / normal_sigma^2), which keeps the
//    two sides of a sharp edge apart (height patches alone often look alike there). n is the
//    descriptor's frame normal (area-weighted over the faces sharing a vertex with the face), not
//    the noisy face normal: measured better on all four benchmark meshes (Fandisk 3.07 -> 2.93
//    deg, dragon 15.7 -> 13.8, armadillo 12.3 -> 11.5, bunny 4.9 -> 4.0);
//  - field_fit linear: from the second round on, the window's weighted gradients are fitted by
//    a linear function of the barycenter's position in t's tangent plane (frame normal), whose
//    value at t replaces the weighted mean (gradient_nlm.hpp: FieldFit);
//  - reproject: the weighted mean of projectors is not a projector; replace it by the nearest
//    one, I - m m^T, m the dominant eigenvector of I - w(t) (the filtered normal);
//  - reuse_domain (beyond the paper for speed): keep the first iteration's domain, so the
//    system is factorised once and later iterations only re-solve;
//  - domain_smoothing: the first iteration builds its Laplacian and divergence on a copy of
//    the mesh smoothed by this many uniform-Laplacian steps (of domain_step), because the projector
//    field is blind to the orientation of folded noisy triangles, which would otherwise survive
//    the solve.
// Every constant is an option (gradient_nlm.hpp): spread_floor, domain_step.
#include "methods/gradient_nlm.hpp"

#include "core/fault_injection.hpp"
#include "core/parallel.hpp"
#include "geometry/boundary_slide.hpp"
#include "geometry/face_gradients.hpp"
#include "geometry/laplacian.hpp"
#include "geometry/measures.hpp"
#include "geometry/neighbourhood.hpp"
#include "geometry/noise_estimate.hpp"
#include "geometry/patch_descriptor.hpp"
#include "kernels/kernels.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace mdn::gradient_nlm {
namespace {

constexpr int kChunk = 4096;            // faces between two progress reports
constexpr int kMostAdaptiveRounds = 10; // iterations 0: at most this many rounds
constexpr double kRangeReference = 0.2; // range_follows_noise: normal_sigma is for this noise
constexpr double kLeastRange = 0.1;
constexpr double kNegligibleExponent = 36.0; // e^-36 = 2e-16

// Progress in units of one round's time, so that the fraction tracks time (an estimate of the
// time to go from it stays within 2x; bench/progress.py): the preparation and the input's
// noise measurement before the first round, the first round's smoothed domain; within a
// round, the system's assembly, the
// descriptors and filter, and the solve end at these fractions of it (measured at 104k-1.66M
// vertices, 2 cores). An adaptive run does not know its round count: before the first round
// it expects kExpectedRounds (the median on the training meshes at noise 0.1-0.4), after it
// the rounds until the measured noise's ratio per round, growing by the factor between the
// last two ratios (first kRatioGrowth), reaches stop_ratio.
constexpr double kPrepareCost = 0.35, kSmoothedDomainCost = 0.2;
constexpr double kAssembledAt = 0.08, kFilteredAt = 0.75;
constexpr int kExpectedRounds = 3;
constexpr double kRatioGrowth = 2.2;

// Per-thread scratch, created once per run.
struct Scratch {
    explicit Scratch(const Mesh &mesh) : walker(mesh) {}
    NeighbourhoodWalker walker;
    std::vector<int> items;                // a descriptor's vertex rings
    FillVector<int> window, second_window; // the filter's search windows (a pair of faces)
    FillVector<double> exponents, weights; // the filter's, one per window face
    std::vector<double> heights;
};

// Area-weighted mean normal of the faces sharing a vertex with each face: the descriptor frame.
void frame_normals(const Mesh &mesh, const FaceGradients &g, int threads, Vec3Array &out) {
    fan_normals(
        mesh, threads, [&](int f) { return Vec3(g.areas[f] * g.normals[f]); },
        [&](int t) { return g.normals[t]; }, out);
}

// Faces folded over, of those with counted[t] set (nullptr: all): their normal points away
// from the area-weighted normal of the faces sharing a vertex with them (what tangential noise
// does to small triangles).
// frames: frame_normals of g.
int folded_among(const FaceGradients &g, const Vec3Array &frames,
                 const std::vector<std::uint8_t> *counted) {
    int folded = 0;
    for (std::size_t t = 0; t < frames.size(); ++t)
        folded += (!counted || (*counted)[t]) && g.normals[t].dot(frames[t]) < 0.0;
    return folded;
}

int folded_faces(const Mesh &mesh, const FaceGradients &g, int threads,
                 const std::vector<std::uint8_t> *counted) {
    Vec3Array frames;
    frame_normals(mesh, g, threads, frames);
    return folded_among(g, frames, counted);
}

// The face gradients of input smoothed by up to domain_smoothing umbrella steps (held stays).
// With domain_until_unfolded the faces are checked before each step and the steps stop once
// none is folded, unless folded_before is given: then every step is made and
// (*folded_before)[k] records whether counted faces were folded before step k (tiles, see
// domain_fold_checks).
FaceGradients smoothed_domain(const Mesh &mesh, const Points &input, const VertexMask &held,
                              const Options &o, int threads,
                              const std::vector<std::uint8_t> *counted,
                              std::vector<std::uint8_t> *folded_before) {
    Points smoothed, next;
    copy_rows(threads, input, smoothed);
    FaceGradients domain;
    for (int k = 0; k < o.domain_smoothing; ++k) {
        if (o.domain_until_unfolded) {
            compute_face_gradients(mesh, smoothed, threads, domain);
            const bool folded = folded_faces(mesh, domain, threads, counted) > 0;
            if (folded_before && folded) (*folded_before)[k] = 1;
            if (!folded_before && !folded) return domain;
        }
        umbrella_step(mesh, smoothed, nullptr, o.domain_step, held, threads, next);
        smoothed.swap(next);
    }
    compute_face_gradients(mesh, smoothed, threads, domain);
    return domain;
}

// A weighted sum of gradients of the coordinates, sum_f c_f G(f), G(f) = |r_f|^2 I - r_f r_f^T
// (face_gradients.hpp), from its moments: sum c |r|^2 and the six entries of sum c r r^T
// (kernels::WindowMoments: xx xy xz yy yz zz).
Mat3 gradient_sum(const double (&m)[7]) {
    Mat3 sum;
    sum << m[0] - m[1], -m[2], -m[3], -m[2], m[0] - m[4], -m[5], -m[3], -m[5], m[0] - m[6];
    return sum;
}

// Weighted least squares of G(q) = A + q_u B_u + q_v B_v over the window, q a barycenter's
// offset in the tangent plane (u, v) (in mean edges): the moments of the normal equations
//     [S0 S1^T; S1 S2] [A; B] = [M0; M1],
// S0 and M0 being the weighted mean's own sums (the kernel sums them all in one pass).
// A = (M0 - S1^T S2^-1 M1) / (S0 - S1^T S2^-1 S1). Replaces w by A unless the window is too
// thin for a plane: its offsets nearly on a line (the determinant of the normalised second
// moment below 1e-3) or the centre far outside them (the Schur complement below 5% of S0);
// then the mean stays. m0: gradient_sum of the moments.
void linear_fit_at_centre(const kernels::WindowMoments &m, const Mat3 &m0, Mat3 &w) {
    const double s0 = m.total;
    const Eigen::Vector2d s1(m.first[0], m.first[1]);
    Eigen::Matrix2d s2;
    s2 << m.second[0], m.second[1], m.second[1], m.second[2];
    if (!(s2.determinant() > 1e-3 * s0 * s0)) return;
    const Eigen::Vector2d a = s2.inverse() * s1;
    const double schur = s0 - s1.dot(a);
    if (schur > 0.05 * s0)
        w = (m0 - a[0] * gradient_sum(m.gradient_u) - a[1] * gradient_sum(m.gradient_v)) / schur;
}

class GradientNlm {
public:
    GradientNlm(const Mesh &mesh, const Points &input, const VertexMask &fixed,
                const Options &options, Progress &progress)
        : mesh_(mesh), input_(input), s_(options), threads_(resolve_threads(options.threads)),
          progress_(progress), fixed_(fixed), rim_(with_open_boundary(mesh.topology, fixed)),
          boundary_(mesh, fixed), poisson_(std::make_unique<PoissonReconstruction>(
                                      mesh, fixed_, input, s_.barycenter_weight, s_.formulation,
                                      SolverSettings{s_.solver, s_.solver_tolerance, threads_})),
          patches_(s_.patch_samples, s_.patch_sigma,
                   s_.patch_similarity ? mesh.triangle_count() : 0) {
        for (int i = 0; i < threads_; ++i)
            scratch_.emplace_back(mesh);
    }

    void run(Points &out) {
        Points current;
        copy_rows(threads_, input_, current);
        const bool adaptive = s_.iterations == 0;
        const int rounds = adaptive ? kMostAdaptiveRounds : s_.iterations;
        const double volume = preserves_volume() ? signed_volume(mesh_, input_, threads_) : 0.0;
        // The first round smooths a copy for its operators' domain.
        const double smoothing_cost = s_.domain_smoothing > 0 ? kSmoothedDomainCost : 0.0;
        progress_.enter(0.0,
                        kPrepareCost / (kPrepareCost + smoothing_cost +
                                        expected_rounds(0, rounds, adaptive) + s_.following_cost));
        progress_.report(0.0, "measure noise");
        const double input_noise =
            adaptive || s_.range_follows_noise ? measure_noise(current) : 0.0;
        progress_.report(1.0, "measure noise");
        // The range of every round (range_follows_noise: from the input's noise).
        range_ = s_.normal_sigma;
        if (s_.range_follows_noise)
            range_ = std::clamp(s_.normal_sigma * input_noise /
                                    (kRangeReference * mean_edge_length(mesh_, current, threads_)),
                                kLeastRange, s_.normal_sigma);
        double noise = input_noise;
        ratios_.clear();
        int it = 0;
        for (; it < rounds; ++it) {
            // This round's share of what is left of the fraction: one round's cost of the
            // rounds expected from here and what follows.
            const double extra = it == 0 ? smoothing_cost : 0.0;
            const double begin = progress_.fraction();
            const double span = (1.0 - begin) * (1.0 + extra) /
                                (extra + expected_rounds(it, rounds, adaptive) + s_.following_cost);
            round_noise_ = noise;
            if (s_.patch_similarity && s_.h_rule == HRule::Noise && !adaptive)
                round_noise_ = measure_noise(current);
            round_ = it;
            iterate(it, current, begin, span, extra);
            if (!boundary_.empty()) boundary_.apply(input_, current);
            if (volume != 0.0) restore_volume(mesh_, fixed_, volume, threads_, current);
            if (it == 0 && s_.record && s_.record->keep_first_round)
                copy_rows(threads_, current, s_.record->first_round);
            if (!adaptive || it + 1 == rounds) continue;
            // Stop once a round no longer lowers the measured noise by the factor stop_ratio:
            // what further rounds remove is shape (organic detail erodes round by round), not
            // noise (geometry/noise_estimate.hpp).
            const double left = measure_noise(current);
            ratios_.push_back(noise > 0.0 ? left / noise : 1.0);
            if (!(left < s_.stop_ratio * noise)) {
                ++it;
                break;
            }
            noise = left;
        }
        if (s_.record) {
            s_.record->rounds = it;
            s_.record->input_noise = input_noise;
            if (s_.record->keep_system) {
                poisson_->release_buffers();
                s_.record->system = std::move(poisson_);
            }
        }
        out.swap(current);
    }

private:
    double measure_noise(const Points &positions) {
        if (!noise_estimator_) noise_estimator_.emplace(mesh_, threads_);
        return noise_estimator_->estimate(positions);
    }

    // The rounds expected from round `it` on, this one included (all of them: `rounds`).
    double expected_rounds(int it, int rounds, bool adaptive) const {
        if (!adaptive) return rounds - it;
        if (ratios_.empty()) return std::min(kExpectedRounds, rounds - it);
        const std::size_t k = ratios_.size();
        const double growth = k >= 2 && ratios_[k - 2] > 0.0
                                  ? std::clamp(ratios_[k - 1] / ratios_[k - 2], 1.2, 3.0)
                                  : kRatioGrowth;
        int count = 1;
        for (double ratio = ratios_[k - 1] * growth; ratio < s_.stop_ratio && it + count < rounds;
             ratio *= growth)
            ++count;
        return count;
    }

    // A closed mesh has a volume worth keeping.
    bool preserves_volume() const { return s_.preserve_volume && is_closed(mesh_); }

    void stage(double begin, double span, double from, double to) {
        progress_.enter(begin + span * from, begin + span * to);
    }

    // Runs body(t, u, scratch) for every pair of faces t, u = t + 1 in parallel (u = -1 for a
    // chunk's last face when its count is odd), reporting progress between chunks.
    template <class Body> void for_face_pairs(const char *name, Body &&body) {
        for_chunks(
            mesh_.triangle_count(), kChunk,
            [&](int first, int last) {
                parallel_for(
                    threads_, (last - first + 1) / 2,
                    [&](int i) {
                        MDN_FAULT_POINT();
                        const int t = first + 2 * i;
                        body(t, t + 1 < last ? t + 1 : -1, scratch_[thread_index()]);
                    },
                    32);
            },
            [&](double done) { progress_.report(done, name); });
    }

    // Runs body(t, scratch) for every face in parallel, reporting progress between chunks.
    template <class Body> void for_faces(const char *name, Body &&body) {
        for_face_pairs(name, [&](int t, int u, Scratch &scratch) {
            body(t, scratch);
            if (u >= 0) body(u, scratch);
        });
    }

    // begin, span: the round's part of the fraction; smoothing_cost: the planned cost of a
    // smoothed domain in it (rounds), which comes first.
    void iterate(int it, Points &current, double begin, double span, double smoothing_cost) {
        const double own = smoothing_cost / (1.0 + smoothing_cost);
        const auto part = [&](double from, double to) {
            stage(begin, span, own + (1.0 - own) * from, own + (1.0 - own) * to);
        };
        stage(begin, span, 0.0, own);
        const int m = mesh_.triangle_count();
        const double mean_edge = mean_edge_length(mesh_, current, threads_);

        // Every per-round array is a member, reused: at scan size a fresh one costs its page
        // faults (11 us per 4 KB page on our VM, about 1 s per round at 1.66M vertices).
        FaceGradients &g = round_gradients_;
        compute_face_gradients(mesh_, current, threads_, g);
        gradient_.resize(m);
        parallel_for(threads_, m,
                     [&](int t) { gradient_[t] = position_gradient_vector(mesh_, g, current, t); });
        // The range term's normals; they also tell which faces are folded.
        frame_normals(mesh_, g, threads_, frames_);
        // Memory at scale: a domain from a smoothed copy replaces this mesh's hat-function
        // gradients (only its normals and barycenters are read below), and the first
        // iteration's domain is not needed after it unless reused.
        const bool smoothed_domain =
            s_.domain_smoothing > 0 && (it == 0 || later_domain_smoothed(g));
        if (smoothed_domain) Mat3Array().swap(g.gradients);

        // The operators' mesh: a smoothed copy in the first iteration, the first iteration's
        // mesh for all with reuse_domain, else this iteration's mesh.
        if (smoothed_domain) {
            progress_.report(0.0, "smooth domain");
            kept_domain_ = smoothed_copy(current);
        } else if (it == 0 && s_.reuse_domain)
            kept_domain_ = g;
        const FaceGradients &domain = kept_domain_ ? *kept_domain_ : g;
        part(0.0, kAssembledAt);
        if (it == 0 || !s_.reuse_domain) {
            progress_.report(0.0, poisson_->factorises() ? "factorise" : "assemble");
            poisson_->set_domain(domain);
        }

        // The filter writes every face; without a search window the field goes to the solve as
        // it is.
        filtered_.resize(gradient_.size());
        if (s_.search_radius > 0.0) {
            // The paper preset's patch descriptors take about a third of the filter's share.
            const double described = kAssembledAt + (kFilteredAt - kAssembledAt) / 3.0;
            if (s_.patch_similarity) {
                part(kAssembledAt, described);
                describe(g, current, mean_edge);
            }
            part(s_.patch_similarity ? described : kAssembledAt, kFilteredAt);
            filter(g, mean_edge);
        }

        part(kFilteredAt, 1.0);
        progress_.report(0.0, "solve");
        if (!(s_.search_radius > 0.0))
            parallel_for(threads_, m,
                         [&](int t) { filtered_[t] = position_gradient_matrix(gradient_[t]); });
        divergence(mesh_, domain, filtered_, threads_, divergence_);
        // The solve needs the domain no longer (only the barycenters of g): a smoothed one
        // (425 MB at 3.3M faces) would otherwise be the first round's share of the run's peak.
        if (!s_.reuse_domain) kept_domain_.reset();
        poisson_->solve(divergence_, g.barycenters, current, next_,
                        [&](double fraction) { progress_.report(fraction, "solve"); });
        current.swap(next_);
        progress_.report(1.0, "solve");
    }

    // A later round builds its operators on a smoothed copy as the first does when more than
    // domain_fold_fraction of its faces are folded (frames_ are the round's): a few folds are
    // local and the filter mends them, but a mesh with many (isotropic noise of 0.5 mean edges
    // leaves up to 2.7% after the first round, noise of 0.2 and less or along the normals at most
    // 0.4%) has operators built on broken triangles (README: the ablation).
    bool later_domain_smoothed(const FaceGradients &g) const {
        if (s_.reuse_domain || !(s_.domain_fold_fraction < 1.0)) return false;
        return folded_among(g, frames_, nullptr) >
               s_.domain_fold_fraction * static_cast<double>(mesh_.triangle_count());
    }

    FaceGradients smoothed_copy(const Points &current) const {
        return smoothed_domain(mesh_, current, rim_, s_, threads_, nullptr, nullptr);
    }

    void describe(const FaceGradients &g, const Points &current, double mean_edge) {
        const PatchDescriptor descriptor(s_.patch_samples, s_.patch_radius * mean_edge);
        patches_.set_unit(mean_edge);
        for_faces("descriptors", [&](int t, Scratch &scratch) {
            scratch.walker.face_vertex_rings(t, 2, scratch.items);
            scratch.heights.resize(descriptor.size());
            descriptor.describe(g.barycenters[t], frames_[t], current, scratch.items,
                                scratch.heights.data());
            patches_.store(t, scratch.heights.data());
        });
        Vec3Array moments;
        edge_length_moments(mesh_, current, threads_, moments);
        spread_.resize(mesh_.triangle_count());
        for (int t = 0; t < mesh_.triangle_count(); ++t) {
            const Triangle &tri = mesh_.triangles[t];
            spread_[t] = edge_length_spread(moments[tri[0]] + moments[tri[1]] + moments[tri[2]],
                                            s_.spread_floor * mean_edge);
        }
    }

    void filter(const FaceGradients &g, double mean_edge) {
        const double radius = s_.search_radius * mean_edge;
        const int most = most_faces_within(s_.search_radius);
        const double inverse_normal2 = range_ > 0 ? 1.0 / (range_ * range_) : 0.0;
        const bool linear = s_.field_fit == FieldFit::Linear && round_ > 0;
        const double inverse_mean_edge = 1.0 / mean_edge;
        const kernels::Kernels &kernel = kernels::kernels();
        // Face t's filtered field from its search window.
        const auto weigh = [&](int t, const FillVector<int> &faces, Scratch &scratch) {
            // Patch distances are in mean_edge^2 (PatchTable's unit), so h is too.
            const double h = !s_.patch_similarity        ? 1.0
                             : s_.h_rule == HRule::Noise ? s_.h_scale * round_noise_ / mean_edge
                                                         : s_.h_scale * spread_[t] / mean_edge;
            const double inverse_h2 = 1.0 / (h * h);
            // The window's passes are the kernels' (kernels/kernels.hpp: vectorised for the
            // CPU; separate passes, so the gathers of frame normals, exp and the sums do not
            // wait on each other): the range term's exponents, the patch term added to those
            // not already negligible, then the weights (t's own is 1) and the window's moments.
            // The range term compares frame normals (see the top of this file).
            const int count = static_cast<int>(faces.size());
            const kernels::Window window{faces.data(), count, frames_[0].data(),
                                         gradient_[0].data(), g.barycenters[0].data()};
            scratch.exponents.resize(static_cast<std::size_t>(count));
            scratch.weights.resize(static_cast<std::size_t>(count));
            double *exponents = scratch.exponents.data();
            kernel.window_exponents(window, inverse_normal2, exponents);
            if (s_.patch_similarity)
                for (int i = 0; i < count; ++i)
                    if (exponents[i] <= kNegligibleExponent)
                        exponents[i] += patches_.distance2(t, window.faces[i]) * inverse_h2;
            // The linear fit's tangent frame (unused by the plain mean).
            Vec3 u = Vec3::Zero(), v = Vec3::Zero();
            if (linear) u = frames_[t].unitOrthogonal(), v = frames_[t].cross(u);
            kernels::WindowMoments moments;
            kernel.window_moments(window, exponents, kNegligibleExponent, linear, u.data(),
                                  v.data(), inverse_mean_edge, scratch.weights.data(), moments);
            const Mat3 weighted = gradient_sum(moments.gradient);
            Mat3 w = weighted / moments.total; // total >= 1: t itself has weight 1
            if (linear) linear_fit_at_centre(moments, weighted, w);
            if (s_.reproject) {
                const Vec3 normal =
                    top_eigenvector(Mat3(Mat3::Identity() - 0.5 * (w + w.transpose())));
                w = Mat3::Identity() - normal * normal.transpose();
            }
            filtered_[t] = w;
        };
        // The windows of two faces at a time: their walks overlap (geometry/neighbourhood.hpp).
        for_face_pairs("filter", [&](int t, int u, Scratch &scratch) {
            if (u < 0) {
                scratch.walker.faces_within(t, g.barycenters, radius, most, scratch.window);
                weigh(t, scratch.window, scratch);
                return;
            }
            scratch.walker.faces_within_pair(t, u, g.barycenters, radius, most, scratch.window,
                                             scratch.second_window);
            weigh(t, scratch.window, scratch);
            weigh(u, scratch.second_window, scratch);
        });
    }

    const Mesh &mesh_;
    const Points &input_;
    const Options &s_;
    const int threads_;
    Progress &progress_;
    const VertexMask &fixed_;
    int round_ = 0;              // the round being made, from 0
    std::vector<double> ratios_; // adaptive: the measured noise after each round over before
    double range_ = 0.0;         // the normal_sigma of every round
    double round_noise_ = 0.0;   // the noise measured on the mesh entering this round
    VertexMask rim_;             // fixed_ plus the open boundary, which the domain smoothing holds
    BoundarySlide boundary_;     // the free open-boundary vertices
    std::unique_ptr<PoissonReconstruction> poisson_; // handed to the caller by keep_system
    std::optional<FaceGradients> kept_domain_;       // a domain that is not the current mesh's
    std::vector<Scratch> scratch_;
    Vec3Array gradient_; // G per face as its vector (face_gradients.hpp)
    Mat3Array filtered_;
    Vec3Array frames_;
    FaceGradients round_gradients_; // of the mesh entering the round
    Points divergence_, next_;
    PatchTable patches_;
    std::vector<double> spread_;
    std::optional<NoiseEstimator> noise_estimator_; // made on first use, kept for the rounds
};

} // namespace

std::vector<std::uint8_t> domain_fold_checks(const Mesh &mesh, const Points &input,
                                             const VertexMask &fixed, const Options &options,
                                             const std::vector<std::uint8_t> &counted) {
    const VertexMask held = with_open_boundary(mesh.topology, fixed);
    std::vector<std::uint8_t> folded_before(static_cast<std::size_t>(options.domain_smoothing), 0);
    smoothed_domain(mesh, input, held, options, resolve_threads(options.threads), &counted,
                    &folded_before);
    return folded_before;
}

void run(const Mesh &mesh, const Points &input, const VertexMask &fixed, const Options &options,
         Progress &progress, Points &out) {
    GradientNlm(mesh, input, fixed, options, progress).run(out);
}

} // namespace mdn::gradient_nlm
