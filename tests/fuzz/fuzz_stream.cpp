// libFuzzer target of the streamed reader (mesh_stream.cpp) against the whole-file one
// (MDN_FUZZ_FORMAT: "off" or "ply"; scripts/fuzz.sh). The contract checked: on any file both
// accept it with the same vertices and triangles, or both throw std::runtime_error; no crash,
// hang or sanitizer report.
#include "tools/mesh_data.hpp"
#include "tools/mesh_stream.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

template <class T> std::vector<T> read_raw(const std::string &path) {
    std::vector<T> items;
    if (std::FILE *f = std::fopen(path.c_str(), "rb")) {
        T item;
        while (std::fread(&item, sizeof item, 1, f) == 1)
            items.push_back(item);
        std::fclose(f);
    }
    return items;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    static const std::string stem = "/tmp/fuzz-stream-" + std::to_string(getpid());
    const std::string path = stem + "." MDN_FUZZ_FORMAT, positions = stem + ".positions",
                      triangles = stem + ".triangles";
    const std::string text(reinterpret_cast<const char *>(data), size);
    if (std::FILE *f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    } else {
        std::abort();
    }
    bool whole_ok = true, streamed_ok = true;
    mdn::tools::MeshData whole;
    try {
        whole = mdn::tools::parse_mesh(text, MDN_FUZZ_FORMAT, path);
        whole_ok = whole.triangle_count() > 0; // a file without faces is refused by both
    } catch (const std::runtime_error &) {
        whole_ok = false;
    }
    try {
        mdn::tools::spill_mesh(path, positions, triangles);
    } catch (const std::runtime_error &) {
        streamed_ok = false;
    }
    if (whole_ok != streamed_ok) std::abort();
    if (whole_ok && (read_raw<double>(positions) != whole.xyz ||
                     read_raw<std::uint32_t>(triangles) != whole.triangles))
        std::abort();
    std::remove(positions.c_str());
    std::remove(triangles.c_str());
    return 0;
}
