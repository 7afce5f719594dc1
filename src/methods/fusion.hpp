// The default of gradient-nlm (shape auto): several cheap candidate denoisings of the same
// input, a small learned model (methods/fusion_model.hpp) that weighs them face by face from what
// the input and the candidates show, and the paper's Poisson reconstruction with barycenter
// constraints (solve/poisson_reconstruction.hpp) from the fused field. The filters fail in
// different places (the adapted filter rounds organic detail, Taubin and Laplacian blur sharp
// edges), so a per-region choice beats every one of them; the model learns that choice from
// examples (bench/train_fusion.py), never from the benchmark meshes.
#pragma once

#include "core/mesh.hpp"
#include "core/progress.hpp"
#include "methods/gradient_nlm.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace mdn::fusion {

// The candidates, in the model's order.
enum Candidate : int {
    kInput = 0,  // the input itself: what a clean region wants
    kAdapted,    // gradient-nlm with adaptive rounds (shape prismatic)
    kFirstRound, // its first round, a by-product
    kTaubin,     // Taubin's lambda|mu smoothing at its defaults
    kLaplacian,  // Laplacian smoothing at its defaults
    kCandidateCount
};

struct Candidates {
    std::array<Points, kCandidateCount> positions;
    double mean_edge = 0.0; // the input's mean edge length
    double noise = 0.0;     // the input's measured noise, in mean edges
    int rounds = 0;         // the rounds the adapted filter made
    // The adapted filter's Poisson system (gradient_nlm::RunRecord::keep_system): the fused
    // solve's mesh, fixed vertices and settings are the filter's.
    std::unique_ptr<PoissonReconstruction> system;
};

// Runs every candidate on input (normalised coordinates; fixed as for any method, and the
// smoothing candidates also hold the open boundary, as their own defaults do). Progress: the
// whole of progress's current outer range.
void make_candidates(const Mesh &mesh, const Points &input, const VertexMask &fixed,
                     const gradient_nlm::Options &options, Progress &progress, Candidates &out);

// What the model sees of a face: angles between the candidates' normals and the input's, the
// candidates' disagreement, the local bending of the input and of two candidates, how far each
// candidate moved the corners (mean edges), the face's size; those averaged over two
// neighbourhoods (about 2 and 5 rings); the measured noise, the rounds made and the distance to
// an open boundary. Angles in radians, lengths in mean edges: invariant to rotation and scale.
constexpr int kLocalFeatures = 18;
constexpr int kFeatureCount = 3 * kLocalFeatures + 3;

// The features of every face, kept as their parts (a face's row is gathered when the model
// reads it: at scan size the rows themselves would be the run's largest array).
struct FaceFeatures {
    FillVector<float> local, near, wide; // kLocalFeatures a face each
    std::vector<std::uint8_t> boundary;  // rings to an open boundary, at most 10
    float noise = 0.0f, rounds = 0.0f;

    int face_count() const { return static_cast<int>(boundary.size()); }
    // Face t's kFeatureCount values, the model's input order.
    void row(int t, float *out) const;
};

// Per face unit normals of positions (a face without area: zero).
void face_normals(const Mesh &mesh, const Points &positions, int threads, Vec3Array &out);

using CandidateNormals = std::array<Vec3Array, kCandidateCount>;
void candidate_normals(const Mesh &mesh, const Candidates &candidates, int threads,
                       CandidateNormals &out);

// Deterministic for any thread count. normals: candidate_normals of candidates. progress, when
// given, hears the fraction done of its current range between the passes ("fuse").
void face_features(const Mesh &mesh, const Candidates &candidates, const CandidateNormals &normals,
                   int threads, FaceFeatures &out, Progress *progress = nullptr);

// Per face kCandidateCount weights summing to 1 (face t's at t * kCandidateCount): the model's
// (shape auto). progress: as for face_features.
void fusion_weights(const FaceFeatures &features, int threads, std::vector<double> &out,
                    Progress *progress = nullptr);

// The same layout with every face given shape freeform's fixed weights.
void freeform_weights(int faces, std::vector<double> &out);

// The gradient-nlm method with its shape: prismatic runs the filter alone
// (gradient_nlm::run); auto and freeform fuse the candidates and reconstruct. Shapes and
// conventions as gradient_nlm::run.
void run(const Mesh &mesh, const Points &input, const VertexMask &fixed,
         const gradient_nlm::Options &options, Progress &progress, Points &out);

} // namespace mdn::fusion
