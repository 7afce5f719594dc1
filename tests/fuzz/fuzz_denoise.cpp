// libFuzzer target: bytes become a mesh (vertex and index buffers, sometimes with NaN/Inf or
// out-of-range indices), a method, parameter settings and a cancellation point; then create,
// denoise and fetch. The contract checked: no crash or sanitizer report, a successful run gives
// finite vertices, and a failed or cancelled one leaves them bit-identical.
#include <meshdenoise/meshdenoise.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace {

class Bytes {
public:
    Bytes(const std::uint8_t *data, std::size_t size) : data_(data), size_(size) {}
    std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
    std::uint16_t word() { return static_cast<std::uint16_t>(byte() | byte() << 8); }
    double unit() { return word() / 65535.0; }
    bool empty() const { return at_ >= size_; }

private:
    const std::uint8_t *data_;
    std::size_t size_, at_ = 0;
};

struct Cancel {
    int calls = 0, cancel_at = -1;
};

int on_progress(void *user, double fraction, const char *stage) {
    auto *c = static_cast<Cancel *>(user);
    if (!(fraction >= 0.0 && fraction <= 1.0) || stage == nullptr) __builtin_trap();
    return c->calls++ == c->cancel_at;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    Bytes in(data, size);
    const auto method = static_cast<mdn_method>(in.byte() % 5);
    const std::uint8_t flags = in.byte();
    const std::size_t n = 1 + in.byte() % 48, m = 1 + in.byte() % 96;

    std::vector<double> xyz(3 * n);
    for (double &x : xyz)
        x = (static_cast<std::int16_t>(in.word()) / 4096.0);
    if (flags & 1) xyz[in.byte() % xyz.size()] = (flags & 2) ? NAN : INFINITY;
    if (flags & 4)
        for (double &x : xyz)
            x *= (flags & 8) ? 1e-30 : 1e30;
    std::vector<std::uint32_t> triangles(3 * m);
    for (std::uint32_t &i : triangles)
        i = in.byte() % (n + ((flags & 16) ? 2 : 0));

    mdn_mesh *mesh = nullptr;
    std::vector<float> narrow(xyz.begin(), xyz.end());
    const mdn_status created =
        (flags & 32) ? mdn_mesh_create_strided(narrow.data(), MDN_FLOAT32, 0, n, triangles.data(),
                                               MDN_UINT32, 0, m, &mesh)
                     : mdn_mesh_create(xyz.data(), n, triangles.data(), m, &mesh);
    if (created != MDN_OK) {
        if (mesh != nullptr || mdn_last_error()[0] == '\0') __builtin_trap();
        return 0;
    }

    mdn_params *params = nullptr;
    if (mdn_params_create(method, &params) != MDN_OK) __builtin_trap();
    // A few settings, kept small enough that a run stays fast.
    for (int k = in.byte() % 4; k > 0 && !in.empty(); --k) {
        const char *name = mdn_params_name(params, in.byte() % mdn_params_count(params));
        double lo, hi;
        mdn_params_bounds(params, name, &lo, &hi);
        hi = std::fmin(hi, lo + 6.0);
        const double value = lo + in.unit() * (hi - lo);
        mdn_param_type type;
        mdn_params_type(params, name, &type);
        if (type == MDN_PARAM_DOUBLE)
            mdn_params_set_double(params, name, value);
        else
            mdn_params_set_int(params, name, static_cast<long long>(value));
    }

    std::vector<double> before(3 * n), after(3 * n);
    mdn_mesh_get_vertices(mesh, before.data(), n);
    Cancel cancel;
    cancel.cancel_at = (flags & 64) ? in.byte() % 16 : -1;
    const mdn_status status = mdn_denoise(mesh, params, on_progress, &cancel);
    if (mdn_mesh_get_vertices(mesh, after.data(), n) != MDN_OK) __builtin_trap();
    if (status == MDN_OK) {
        for (double x : after)
            if (!std::isfinite(x)) __builtin_trap();
    } else {
        if (std::memcmp(before.data(), after.data(), before.size() * sizeof(double)) != 0)
            __builtin_trap();
        if (status == MDN_ERROR_INTERNAL) __builtin_trap(); // every failure here has a reason
    }
    mdn_params_destroy(params);
    mdn_mesh_destroy(mesh);
    return 0;
}
