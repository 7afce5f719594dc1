// Failure atomicity under injected faults (linked against meshdenoise_faults): whichever fault
// point throws, in whichever method and stage (including inside parallel loops), the call
// returns the mapped status with a message and the vertices are bit-identical to before.
#include "support.hpp"

#include "core/fault_injection.hpp"

using mdn::testing::Fault;
using test::MeshData;

namespace {

struct Case {
    Fault fault;
    mdn_status status;
    const char *message;
};
constexpr Case kCases[] = {
    {Fault::BadAlloc, MDN_ERROR_OUT_OF_MEMORY, "out of memory"},
    {Fault::Numerical, MDN_ERROR_NUMERICAL, "injected numerical failure"},
    {Fault::StdException, MDN_ERROR_INTERNAL, "injected failure"},
    {Fault::Unknown, MDN_ERROR_INTERNAL, "unknown internal error"},
};

void test_denoise_fails_atomically(void **) {
    const MeshData noisy = test::noisy(mdn::tools::box(10, 1.0), 0.2, 51);
    for (std::size_t method = 0; method < mdn_method_count(); ++method) {
        mdn_params *p = test::params(static_cast<mdn_method>(method));
        mdn_mesh *mesh = test::create(noisy);
        // How many fault points a full run reaches.
        mdn::testing::arm_fault(Fault::BadAlloc, 0);
        assert_int_equal(mdn_denoise(mesh, p, nullptr, nullptr), MDN_OK);
        const long points = mdn::testing::disarm_fault();
        assert_true(points >= 2);
        mdn_mesh_destroy(mesh);
        mesh = test::create(noisy);

        int failures = 0;
        for (const Case &c : kCases)
            for (long at : {1L, 2L, points / 3, points / 2, points - 1, points}) {
                if (at < 1) continue;
                mdn::testing::arm_fault(c.fault, at);
                const mdn_status status = mdn_denoise(mesh, p, nullptr, nullptr);
                mdn::testing::disarm_fault();
                assert_int_equal(status, c.status);
                assert_true(test::contains(mdn_last_error(), c.message));
                assert_true(test::bit_identical(test::fetch(mesh, noisy), noisy));
                ++failures;
            }
        print_message("%s: %ld fault points, %d injected failures, mesh intact after each\n",
                      mdn_method_name(static_cast<mdn_method>(method)), points, failures);
        // After all that the handle still works.
        assert_int_equal(mdn_denoise(mesh, p, nullptr, nullptr), MDN_OK);
        assert_false(test::bit_identical(test::fetch(mesh, noisy), noisy));
        mdn_mesh_destroy(mesh);
        mdn_params_destroy(p);
    }
}

void test_create_fails_cleanly(void **) {
    const MeshData m = mdn::tools::icosphere(1, 1.0);
    for (const Case &c : kCases) {
        mdn_mesh *mesh = reinterpret_cast<mdn_mesh *>(0x1);
        mdn::testing::arm_fault(c.fault, 1);
        const mdn_status status = mdn_mesh_create(m.xyz.data(), m.vertex_count(),
                                                  m.triangles.data(), m.triangle_count(), &mesh);
        mdn::testing::disarm_fault();
        assert_int_equal(status, c.status);
        assert_null(mesh);
    }
}

} // namespace

int main() {
    const CMUnitTest tests[] = {
        cmocka_unit_test(test_denoise_fails_atomically),
        cmocka_unit_test(test_create_fails_cleanly),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
