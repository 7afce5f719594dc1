// libFuzzer target of one mesh file reader (MDN_FUZZ_FORMAT: "off", "obj", "ply" or "stl"; one
// binary per format, scripts/fuzz.sh). The contract checked: a file either parses into a mesh
// whose every index is in range and every coordinate finite, or throws std::runtime_error; no
// crash, hang, sanitizer report or allocation beyond what the file's size allows.
#include "tools/mesh_data.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    const std::string text(reinterpret_cast<const char *>(data), size);
    try {
        const mdn::tools::MeshData mesh = mdn::tools::parse_mesh(text, MDN_FUZZ_FORMAT, "fuzz");
        for (double x : mesh.xyz)
            if (!std::isfinite(x)) std::abort();
        for (std::uint32_t i : mesh.triangles)
            if (i >= mesh.vertex_count()) std::abort();
        if (mesh.triangles.size() % 3 != 0 || mesh.xyz.size() % 3 != 0) std::abort();
    } catch (const std::runtime_error &) {
    }
    return 0;
}
