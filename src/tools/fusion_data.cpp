// meshdenoise-fusion-data MESH LEVEL DIRECTION SEED OUT: the training data of the fusion's
// model (bench/train_fusion.py) from one mesh (a file, or generate:box, generate:sphere,
// generate:torus, the CLI's shapes) with noise added as the CLI adds it (LEVEL x mean edge,
// DIRECTION isotropic, normal or scanner; LEVEL 0 = the clean mesh itself): the library's own
// candidates and face features (methods/fusion.hpp) at the default parameters, with the clean
// face normals the model is trained towards. Not installed: a tool
// of the training script, the one place the features are computed for both training and use.
//
// OUT, little-endian: int32 faces, features, candidates; float32 features (faces x features);
// float32 candidate face normals (faces x candidates x 3); float32 clean face normals (faces x 3).
#include "core/buffers.hpp"
#include "core/normalization.hpp"
#include "core/parallel.hpp"
#include "methods/fusion.hpp"
#include "tools/mesh_data.hpp"

#include <cstdint>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

namespace {

mdn::Mesh internal_mesh(const mdn::tools::MeshData &data) {
    return mdn::import_mesh({data.xyz.data(), MDN_FLOAT64, 0, data.vertex_count()},
                            {data.triangles.data(), MDN_UINT32, 0, data.triangle_count()});
}

void write_vectors(std::ofstream &out, const mdn::Vec3Array &normals) {
    for (const mdn::Vec3 &n : normals)
        for (int c = 0; c < 3; ++c) {
            const float value = static_cast<float>(n[c]);
            out.write(reinterpret_cast<const char *>(&value), sizeof value);
        }
}

mdn::tools::MeshData load(const std::string &source) {
    const std::string prefix = "generate:";
    if (source.rfind(prefix, 0) == 0) {
        if (auto mesh = mdn::tools::generated_shape(source.substr(prefix.size()))) return *mesh;
        throw std::runtime_error("unknown shape '" + source + "'");
    }
    return mdn::tools::read_mesh(source);
}

} // namespace

int main(int argc, char **argv) {
    if (argc != 6) {
        std::cerr << "usage: meshdenoise-fusion-data MESH LEVEL DIRECTION SEED OUT\n";
        return 2;
    }
    try {
        const mdn::tools::MeshData clean = load(argv[1]);
        mdn::tools::MeshData noisy = clean;
        const std::string direction = argv[3];
        const double level = std::stod(argv[2]);
        if (level > 0.0)
            mdn::tools::add_gaussian_noise(
                noisy, level, std::stoull(argv[4]),
                direction == "normal"    ? mdn::tools::NoiseDirection::Normal
                : direction == "scanner" ? mdn::tools::NoiseDirection::Scanner
                                         : mdn::tools::NoiseDirection::Isotropic);
        const mdn::Mesh mesh = internal_mesh(noisy);
        const std::optional<mdn::Normalization> frame = mdn::Normalization::of(mesh);
        if (!frame) throw std::runtime_error("the mesh has no extent");
        const mdn::Points input = frame->apply(mesh.positions);
        const mdn::gradient_nlm::Options options;
        const mdn::VertexMask fixed = mdn::fixed_vertices(mesh.topology, options.fix_boundary);
        const int threads = mdn::resolve_threads(0);
        const mdn::TeamScope team(threads);
        mdn::Progress progress(nullptr, nullptr);
        mdn::fusion::Candidates candidates;
        mdn::fusion::make_candidates(mesh, input, fixed, options, progress, candidates);
        mdn::fusion::CandidateNormals normals;
        mdn::fusion::candidate_normals(mesh, candidates, threads, normals);
        mdn::fusion::FaceFeatures features;
        mdn::fusion::face_features(mesh, candidates, normals, threads, features);

        std::ofstream out(argv[5], std::ios::binary);
        const std::int32_t header[3] = {mesh.triangle_count(), mdn::fusion::kFeatureCount,
                                        mdn::fusion::kCandidateCount};
        out.write(reinterpret_cast<const char *>(header), sizeof header);
        float row[mdn::fusion::kFeatureCount];
        for (int t = 0; t < mesh.triangle_count(); ++t) {
            features.row(t, row);
            out.write(reinterpret_cast<const char *>(row), sizeof row);
        }
        for (int t = 0; t < mesh.triangle_count(); ++t)
            for (int k = 0; k < mdn::fusion::kCandidateCount; ++k)
                for (int c = 0; c < 3; ++c) {
                    const float value = static_cast<float>(normals[k][t][c]);
                    out.write(reinterpret_cast<const char *>(&value), sizeof value);
                }
        const mdn::Mesh reference = internal_mesh(clean);
        mdn::Vec3Array clean_normals;
        mdn::fusion::face_normals(reference, reference.positions, threads, clean_normals);
        write_vectors(out, clean_normals);
        if (!out) throw std::runtime_error(std::string("cannot write ") + argv[5]);
        std::printf("faces=%d\tnoise_edges=%.4f\trounds=%d\n", mesh.triangle_count(),
                    candidates.noise, candidates.rounds);
    } catch (const std::exception &e) {
        std::cerr << "meshdenoise-fusion-data: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
