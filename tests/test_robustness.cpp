// Hostile input: every method on every hostile mesh returns OK with finite output (or a clear
// error), fixed vertices stay, scale does not matter, and concurrent calls on distinct handles
// give the sequential results.
#include "support.hpp"

#include "core/mesh.hpp"
#include "geometry/neighbourhood.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <random>
#include <thread>

#if defined(_WIN32)
#ifndef NOMINMAX // libstdc++ defines it on MinGW: std::max, not windows.h's macro
#define NOMINMAX
#endif
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
// windows.h first: tlhelp32.h needs its types.
#include <tlhelp32.h>
#else
#include <dirent.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#endif

using test::MeshData;

namespace {

MeshData sphere() { return test::noisy(mdn::tools::icosphere(2, 1.0), 0.2, 31); }

// Appends b to a, its indices shifted.
MeshData join(MeshData a, const MeshData &b) {
    const auto offset = static_cast<std::uint32_t>(a.vertex_count());
    a.xyz.insert(a.xyz.end(), b.xyz.begin(), b.xyz.end());
    for (std::uint32_t i : b.triangles)
        a.triangles.push_back(i + offset);
    return a;
}

MeshData translated(MeshData m, double dx) {
    for (std::size_t v = 0; v < m.vertex_count(); ++v)
        m.xyz[3 * v] += dx;
    return m;
}

// Runs every method; each must succeed with finite output and keep the vertices the topology
// says are fixed (isolated and non-manifold ones always, boundary ones when the method's
// fix_boundary default is 1).
void expect_all_methods_cope(const char *what, const MeshData &m) {
    const mdn::Mesh mesh = test::to_mesh(m);
    for (std::size_t method = 0; method < mdn_method_count(); ++method) {
        mdn_params *p = test::params(static_cast<mdn_method>(method));
        mdn_mesh *handle = test::create(m);
        const mdn_status status = mdn_denoise(handle, p, nullptr, nullptr);
        if (status != MDN_OK)
            fail_msg("%s, %s: %s (%s)", what, mdn_method_name(static_cast<mdn_method>(method)),
                     mdn_status_string(status), mdn_last_error());
        const MeshData out = test::fetch(handle, m);
        for (double x : out.xyz)
            assert_true(std::isfinite(x));
        long long fix_boundary = 0;
        assert_int_equal(mdn_params_get_int(p, "fix_boundary", &fix_boundary), MDN_OK);
        const std::uint8_t fixed_flags = mdn::kVertexNonManifold | mdn::kVertexIsolated |
                                         (fix_boundary ? mdn::kVertexBoundary : 0);
        for (int v = 0; v < mesh.vertex_count(); ++v)
            if (mesh.topology.vertex_flags[v] & fixed_flags)
                for (int k = 0; k < 3; ++k)
                    assert_true(out.xyz[3 * v + k] == m.xyz[3 * v + k]);
        mdn_mesh_destroy(handle);
        mdn_params_destroy(p);
    }
}

void test_non_manifold_edge(void **) {
    MeshData m = sphere();
    // A fin: a third triangle on the edge of triangle 0.
    m.xyz.insert(m.xyz.end(), {0.0, 0.0, 3.0});
    m.triangles.insert(m.triangles.end(), {m.triangles[0], m.triangles[1],
                                           static_cast<std::uint32_t>(m.vertex_count() - 1)});
    const mdn::Mesh mesh = test::to_mesh(m);
    assert_int_equal(mesh.topology.non_manifold_edge_count, 1);
    assert_true(mesh.topology.is(static_cast<int>(m.triangles[0]), mdn::kVertexNonManifold));
    expect_all_methods_cope("non-manifold edge", m);
}

void test_bow_tie_vertex(void **) {
    // Two spheres sharing one vertex: merge vertex 0 of the second into vertex 0 of the first.
    MeshData a = sphere(), b = translated(sphere(), 2.0);
    const MeshData both = join(a, b);
    MeshData m = both;
    const auto shared = static_cast<std::uint32_t>(a.vertex_count());
    for (std::size_t i = a.triangles.size(); i < m.triangles.size(); ++i)
        if (m.triangles[i] == shared) m.triangles[i] = 0;
    const mdn::Mesh mesh = test::to_mesh(m);
    assert_true(mesh.topology.is(0, mdn::kVertexNonManifold));
    assert_true(mesh.topology.is(static_cast<int>(shared), mdn::kVertexIsolated));
    expect_all_methods_cope("bow-tie vertex", m);
}

void test_inconsistent_orientation(void **) {
    MeshData m = sphere();
    for (std::size_t t = 0; t < m.triangle_count(); t += 7)
        std::swap(m.triangles[3 * t], m.triangles[3 * t + 1]);
    expect_all_methods_cope("flipped triangles", m);
}

void test_duplicate_triangles(void **) {
    MeshData m = sphere();
    m.triangles.insert(m.triangles.end(), m.triangles.begin(), m.triangles.begin() + 30);
    expect_all_methods_cope("duplicate triangles", m);
}

void test_degenerate_triangles(void **) {
    MeshData m = mdn::tools::grid_patch(8, 1.0);
    for (int k = 0; k < 3; ++k)
        m.xyz[3 * 20 + k] = m.xyz[3 * 21 + k]; // zero-area pair
    m.xyz[3 * 40 + 1] += 0.5 * (1.0 / 8);      // needles around 40
    m.xyz[3 * 30 + 2] = 1e-9;
    expect_all_methods_cope("zero-area and needle triangles", test::noisy(m, 0.05, 3));
}

void test_collinear_and_coincident(void **) {
    MeshData line;
    for (int i = 0; i < 6; ++i)
        line.xyz.insert(line.xyz.end(), {double(i), 0.0, 0.0});
    line.triangles = {0, 1, 2, 1, 2, 3, 2, 3, 4, 3, 4, 5};
    expect_all_methods_cope("collinear vertices", line);
    MeshData point = line;
    for (double &x : point.xyz)
        x = 0.25;
    expect_all_methods_cope("coincident vertices", point);
    // Coincident vertices with the boundary free to move: nothing to solve, still finite.
    for (std::size_t method = 0; method < mdn_method_count(); ++method) {
        mdn_params *p = test::params(static_cast<mdn_method>(method));
        assert_int_equal(mdn_params_set_int(p, "fix_boundary", 0), MDN_OK);
        for (const MeshData *m : {&line, &point}) {
            const MeshData out = test::denoise(*m, p);
            for (double x : out.xyz)
                assert_true(std::isfinite(x));
        }
        mdn_params_destroy(p);
    }
}

void test_tiny_meshes(void **) {
    MeshData one;
    one.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    one.triangles = {0, 1, 2};
    expect_all_methods_cope("single triangle", one);
    MeshData two = one;
    two.xyz.insert(two.xyz.end(), {1, 1, 0.3});
    two.triangles.insert(two.triangles.end(), {1, 3, 2});
    expect_all_methods_cope("two triangles", two);
    MeshData isolated = sphere();
    isolated.xyz.insert(isolated.xyz.end(), {9, 9, 9, -9, -9, -9});
    expect_all_methods_cope("isolated vertices", isolated);
}

void test_holes_and_many_components(void **) {
    MeshData holed = sphere();
    holed.triangles.erase(holed.triangles.begin(), holed.triangles.begin() + 3 * 12);
    expect_all_methods_cope("sphere with holes", holed);
    MeshData many;
    const MeshData tetra = [] {
        MeshData t;
        t.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
        t.triangles = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
        return t;
    }();
    for (int c = 0; c < 300; ++c)
        many = join(many, translated(test::noisy(tetra, 0.1, c), 3.0 * c));
    expect_all_methods_cope("300 tetrahedra", many);
}

// Denoising a mesh scaled by s gives the scaled result over the whole finite double range, down
// into the subnormals (issue #13: below 1e-162 nothing moved, above 1e154 the squared diagonal
// overflowed).
void test_scale_invariance(void **) {
    const MeshData base = test::noisy(mdn::tools::box(8, 1.0), 0.2, 32);
    for (std::size_t method = 0; method < mdn_method_count(); ++method) {
        mdn_params *p = test::params(static_cast<mdn_method>(method));
        const MeshData reference = test::denoise(base, p);
        for (double scale : {1e6, 1e-30, 1e30, 1e-300, 1e300, 1e-305, 1e-310, 1.5e308}) {
            MeshData scaled = base;
            for (double &x : scaled.xyz)
                x *= scale;
            const MeshData out = test::denoise(scaled, p);
            double worst = 0;
            for (std::size_t i = 0; i < out.xyz.size(); ++i)
                worst = std::max(worst, std::abs(out.xyz[i] / scale - reference.xyz[i]));
            if (worst > 1e-7)
                fail_msg("%s at scale %g: deviation %g (of a unit box)",
                         mdn_method_name(static_cast<mdn_method>(method)), scale, worst);
        }
        mdn_params_destroy(p);
    }
}

// Four threads, each denoising its own mesh with the library's threads inside, give the sequential
// results; a cancellation in one thread does not touch the others.
void test_concurrent_handles(void **) {
    std::vector<MeshData> inputs;
    for (int i = 0; i < 4; ++i)
        inputs.push_back(test::noisy(mdn::tools::torus(1.0, 0.4, 40, 20), 0.2, 40 + i));
    mdn_params *p = test::params(MDN_METHOD_GRADIENT_NLM);
    assert_int_equal(mdn_params_set_int(p, "threads", 2), MDN_OK);
    std::vector<MeshData> sequential;
    for (const MeshData &m : inputs)
        sequential.push_back(test::denoise(m, p));

    std::vector<MeshData> parallel(4);
    std::vector<mdn_status> statuses(4, MDN_ERROR_INTERNAL);
    std::vector<std::string> messages(4);
    std::vector<std::thread> threads;
    for (int i = 0; i < 4; ++i)
        threads.emplace_back([&, i] {
            mdn_mesh *mesh = nullptr;
            mdn_mesh_create(inputs[i].xyz.data(), inputs[i].vertex_count(),
                            inputs[i].triangles.data(), inputs[i].triangle_count(), &mesh);
            // Thread 3 cancels half-way; the others run to the end.
            auto cancel = [](void *, double fraction, const char *) {
                return fraction > 0.5 ? 1 : 0;
            };
            statuses[i] = mdn_denoise(mesh, p, i == 3 ? +cancel : nullptr, nullptr);
            messages[i] = mdn_last_error();
            parallel[i] = inputs[i];
            mdn_mesh_get_vertices(mesh, parallel[i].xyz.data(), parallel[i].vertex_count());
            mdn_mesh_destroy(mesh);
        });
    for (std::thread &t : threads)
        t.join();
    for (int i = 0; i < 3; ++i) {
        assert_int_equal(statuses[i], MDN_OK);
        assert_true(test::bit_identical(parallel[i], sequential[i]));
        assert_string_equal(messages[i].c_str(), ""); // no other thread's error leaked in
    }
    assert_int_equal(statuses[3], MDN_ERROR_CANCELLED);
    assert_true(test::bit_identical(parallel[3], inputs[3]));
    assert_true(test::contains(messages[3].c_str(), "cancelled"));
    mdn_params_destroy(p);
}

// ThreadSanitizer starts a background thread of its own, at a time of its choosing.
#ifdef __SANITIZE_THREAD__
constexpr int kSanitizerThreads = 1;
#else
constexpr int kSanitizerThreads = 0;
#endif

// The threads of this process now (Linux: /proc/self/task; Windows: a snapshot of the system's
// threads).
int process_threads() {
#if defined(_WIN32)
    const HANDLE snapshot = CreateToolhelp32Snapshot(TH32CS_SNAPTHREAD, 0);
    if (snapshot == INVALID_HANDLE_VALUE) return -1;
    THREADENTRY32 entry;
    entry.dwSize = sizeof entry;
    int count = 0;
    for (BOOL more = Thread32First(snapshot, &entry); more; more = Thread32Next(snapshot, &entry))
        count += entry.th32OwnerProcessID == GetCurrentProcessId();
    CloseHandle(snapshot);
    return count;
#else
    DIR *dir = opendir("/proc/self/task");
    if (!dir) return -1;
    int count = 0;
    while (const dirent *entry = readdir(dir))
        count += entry->d_name[0] != '.';
    closedir(dir);
    return count;
#endif
}

// threads = 1024 on a machine with fewer processors runs one thread per processor (no more
// per-thread buffers than processors), and the team is gone when the call returns (issue #13).
void test_threads_capped_at_processors(void **) {
    const MeshData input = test::noisy(mdn::tools::torus(1.0, 0.4, 60, 30), 0.2, 5);
    // The main thread, plus any a sanitizer runs (ThreadSanitizer has one of its own).
    const int before = process_threads();
    assert_true(before >= 1);
    struct Seen {
        int most = 0;
    } seen;
    auto count = [](void *user, double, const char *) {
        Seen *s = static_cast<Seen *>(user);
        s->most = std::max(s->most, process_threads());
        return 0;
    };
    for (int method = 0; method < static_cast<int>(mdn_method_count()); ++method) {
        mdn_params *p = test::params(static_cast<mdn_method>(method));
        assert_int_equal(mdn_params_set_int(p, "threads", 1024), MDN_OK);
        mdn_mesh *mesh = test::create(input);
        seen.most = 0;
        assert_int_equal(mdn_denoise(mesh, p, +count, &seen), MDN_OK);
        assert_true(seen.most >= before);
        assert_true(seen.most <= before + mdn::resolve_threads(0) - 1 + kSanitizerThreads);
        // Joined before the call returned; the kernel may list an exited thread for a moment.
        int after = process_threads();
        for (int wait = 0; wait < 2000 && after > before + kSanitizerThreads; ++wait) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            after = process_threads();
        }
        assert_true(after <= before + kSanitizerThreads);
        mdn_mesh_destroy(mesh);
        mdn_params_destroy(p);
    }
}

#if !defined(_WIN32)
// A process that may not create threads (RLIMIT_NPROC reached; as root, after dropping to an
// unprivileged user, since the limit does not bind root) still denoises: the call runs on the
// calling thread and gives the same result. Before issue #13, libgomp killed the process.
void test_thread_creation_failure_is_survived(void **) {
    MDN_REQUIRE_THREADS();
    const MeshData input = test::noisy(mdn::tools::torus(1.0, 0.4, 40, 20), 0.2, 9);
    const pid_t child = fork();
    assert_true(child >= 0);
    if (child == 0) {
        mdn_params *p = nullptr;
        mdn_params_create(MDN_METHOD_GRADIENT_NLM, &p);
        mdn_params_set_int(p, "threads", 1);
        mdn_mesh *reference = nullptr, *limited = nullptr;
        mdn_mesh_create(input.xyz.data(), input.vertex_count(), input.triangles.data(),
                        input.triangle_count(), &reference);
        mdn_mesh_create(input.xyz.data(), input.vertex_count(), input.triangles.data(),
                        input.triangle_count(), &limited);
        if (mdn_denoise(reference, p, nullptr, nullptr) != MDN_OK) _exit(10);
        if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) _exit(11);
        const rlimit none = {0, 0};
        if (setrlimit(RLIMIT_NPROC, &none) != 0) _exit(12);
        // The limit is in force: a thread cannot start.
        bool started = false;
        try {
            std::thread([] {}).join();
            started = true;
        } catch (const std::system_error &) {
        }
        if (started) _exit(13);
        mdn_params_set_int(p, "threads", 0);
        if (mdn_denoise(limited, p, nullptr, nullptr) != MDN_OK) _exit(14);
        std::vector<double> a(input.xyz.size()), b(input.xyz.size());
        mdn_mesh_get_vertices(reference, a.data(), input.vertex_count());
        mdn_mesh_get_vertices(limited, b.data(), input.vertex_count());
        _exit(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0 ? 0 : 15);
    }
    int status = 0;
    assert_int_equal(waitpid(child, &status, 0), child);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
}
#endif

// Hostile shapes cannot make the work super-linear (issue #13: k triangles on one edge built
// k^2 face-neighbour pairs; a hub vertex or a fan of slivers filled every window): the
// topology stays linear in the triangles and every neighbourhood walk stays within its cap. Work
// is counted, not timed (times are in bench/hostile.py).
void test_hostile_shapes_stay_linear(void **) {
    const int pages = 5000;
    const double pi = std::acos(-1.0);
    MeshData book; // `pages` triangles on the edge (0, 1)
    book.xyz = {0, 0, 0, 1, 0, 0};
    for (int p = 0; p < pages; ++p) {
        const double a = 2.0 * pi * p / pages;
        book.xyz.insert(book.xyz.end(), {0.5, std::cos(a), std::sin(a)});
        book.triangles.insert(book.triangles.end(), {0, 1, static_cast<std::uint32_t>(p + 2)});
    }
    MeshData fan; // a hub of valence `pages` inside a disc of slivers
    fan.xyz = {0, 0, 0};
    for (int p = 0; p < pages; ++p) {
        const double a = 2.0 * pi * p / pages;
        fan.xyz.insert(fan.xyz.end(), {std::cos(a), std::sin(a), 0.01 * std::sin(7 * a)});
        fan.triangles.insert(fan.triangles.end(),
                             {0, static_cast<std::uint32_t>(p + 1),
                              static_cast<std::uint32_t>((p + 1) % pages + 1)});
    }
    for (const MeshData *m : {&book, &fan}) {
        const mdn::Mesh mesh = test::to_mesh(*m);
        assert_true(mesh.topology.face_neighbours.items.size() <=
                    6 * static_cast<std::size_t>(mesh.triangle_count()));
        mdn::NeighbourhoodWalker walker(mesh);
        mdn::Vec3Array centres(mesh.triangle_count());
        for (int t = 0; t < mesh.triangle_count(); ++t)
            centres[t] = (mdn::point(mesh.positions, mesh.triangles[t][0]) +
                          mdn::point(mesh.positions, mesh.triangles[t][1]) +
                          mdn::point(mesh.positions, mesh.triangles[t][2])) /
                         3.0;
        mdn::FillVector<int> found;
        walker.faces_within(0, centres, 10.0, mdn::most_faces_within(3.0), found);
        assert_int_equal(found.size(), mdn::most_faces_within(3.0)); // every face is near
        std::vector<int> ring;
        walker.vertex_rings(0, 2, ring);
        assert_true(ring.size() <= static_cast<std::size_t>(mdn::kMostRingVertices));
        walker.vertices_within(0, mesh.positions, 10.0, mdn::most_vertices_within(2.0), found);
        assert_int_equal(found.size(), mdn::most_vertices_within(2.0));
    }
    expect_all_methods_cope("book of 5000 pages", book);
    expect_all_methods_cope("hub of valence 5000", fan);
}

// The topology of a triangle soup (non-manifold edges, bow-ties, repeated triangles) built in
// parallel is the same for any number of threads, and agrees with a brute-force count of the
// triangles on each edge.
void test_topology_is_thread_independent_and_exact(void **) {
    std::mt19937 engine(7);
    const int n = 300, m = 1500;
    mdn::Triangles triangles;
    while (static_cast<int>(triangles.size()) < m) {
        mdn::Triangle t;
        for (int &corner : t)
            corner = static_cast<int>(engine() % n);
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
        triangles.push_back(t);
        if (engine() % 8 == 0) triangles.push_back(t); // a repeated triangle
    }
    std::map<std::pair<int, int>, int> faces_on_edge;
    for (const mdn::Triangle &t : triangles)
        for (int k = 0; k < 3; ++k)
            ++faces_on_edge[std::minmax(t[k], t[(k + 1) % 3])];
    const mdn::Topology one = mdn::build_topology(n, triangles, 1);
    for (int threads : {2, 3}) {
        const mdn::Topology many = mdn::build_topology(n, triangles, threads);
        assert_true(many.vertex_faces.items == one.vertex_faces.items);
        assert_true(many.vertex_neighbours.offsets == one.vertex_neighbours.offsets);
        assert_true(many.vertex_neighbours.items == one.vertex_neighbours.items);
        assert_true(many.face_neighbours.offsets == one.face_neighbours.offsets);
        assert_true(many.face_neighbours.items == one.face_neighbours.items);
        assert_true(many.vertex_flags == one.vertex_flags);
    }
    std::size_t non_manifold = 0;
    std::vector<std::size_t> neighbours(n, 0);
    std::vector<std::uint8_t> edge_flags(n, 0);
    for (const auto &[edge, faces] : faces_on_edge) {
        non_manifold += faces > 2;
        ++neighbours[edge.first];
        ++neighbours[edge.second];
        const std::uint8_t flag = faces == 1  ? mdn::kVertexBoundary
                                  : faces > 2 ? mdn::kVertexNonManifold
                                              : 0;
        edge_flags[edge.first] |= flag;
        edge_flags[edge.second] |= flag;
    }
    assert_int_equal(one.non_manifold_edge_count, non_manifold);
    // Triangles across edges: one per manifold edge, two per non-manifold one (its cycle).
    std::size_t across = 0;
    for (const auto &[edge, faces] : faces_on_edge)
        across += faces == 2 ? 2 : faces > 2 ? 2 * faces : 0;
    assert_int_equal(one.face_neighbours.items.size(), across);
    for (int v = 0; v < n; ++v) {
        assert_int_equal(one.vertex_neighbours.size(v), neighbours[v]);
        // Bow-ties add kVertexNonManifold on manifold edges only; the edge flags are exact.
        const std::uint8_t edges =
            one.vertex_flags[v] & (mdn::kVertexBoundary | mdn::kVertexNonManifold);
        assert_true((edges & edge_flags[v]) == edge_flags[v]);
        assert_true((edges & mdn::kVertexBoundary) == (edge_flags[v] & mdn::kVertexBoundary));
    }
}

} // namespace

int main() {
    const CMUnitTest tests[] = {
        cmocka_unit_test(test_non_manifold_edge),
        cmocka_unit_test(test_bow_tie_vertex),
        cmocka_unit_test(test_inconsistent_orientation),
        cmocka_unit_test(test_duplicate_triangles),
        cmocka_unit_test(test_degenerate_triangles),
        cmocka_unit_test(test_collinear_and_coincident),
        cmocka_unit_test(test_tiny_meshes),
        cmocka_unit_test(test_holes_and_many_components),
        cmocka_unit_test(test_scale_invariance),
        cmocka_unit_test(test_concurrent_handles),
        cmocka_unit_test(test_hostile_shapes_stay_linear),
        cmocka_unit_test(test_threads_capped_at_processors),
        cmocka_unit_test(test_topology_is_thread_independent_and_exact),
// Windows has no limit on a process's threads to set (nor fork).
#if !defined(_WIN32)
        cmocka_unit_test(test_thread_creation_failure_is_survived),
#endif
    };
    // scripts/tsan.sh runs one test at a time.
    if (const char *filter = std::getenv("MDN_TEST_FILTER")) cmocka_set_test_filter(filter);
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
