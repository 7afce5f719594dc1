/* libmeshdenoise-io (include/meshdenoise/meshdenoise_io.h) as a C11 program sees it: only the
 * public header and the shared library. A PLY with comments, float coordinates and vertex
 * properties of several types goes through read, new positions and write, and comes back with
 * all of it; the plain formats round-trip exactly; bad files, paths and arguments give their
 * status and a message, and leave the target file as it was. The streamed calls (mdn_io_spill,
 * mdn_io_rewrite) give the same vertices and triangles and keep everything else. */
#include <meshdenoise/meshdenoise_io.h>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
/* clang-format off: cmocka.h needs the headers above first */
#include <cmocka.h>
/* clang-format on */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char work[256];

/* A path in the work folder; the last four stay valid (one call may take three). */
static const char *in_work(const char *name) {
    static char paths[4][512];
    static int next = 0;
    char *path = paths[next++ % 4];
    snprintf(path, sizeof paths[0], "%s/%s", work, name);
    return path;
}

static void write_text(const char *name, const char *text) {
    FILE *f = fopen(in_work(name), "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static char *read_text(const char *path) {
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    const long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = calloc((size_t)size + 1, 1);
    assert_int_equal(fread(text, 1, (size_t)size, f), (size_t)size);
    fclose(f);
    return text;
}

static const char kTetrahedron[] =
    "ply\nformat ascii 1.0\ncomment scanned by a test\nobj_info units mm\n"
    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "property uchar red\nproperty float confidence\nproperty ushort quality\n"
    "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0 255 0.25 7\n1 0 0 1 0.5 65535\n0 1 0 2 0.75 0\n0 0 1 3 1 12\n"
    "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

static int setup(void **state) {
    (void)state;
    snprintf(work, sizeof work, "/tmp/mdn-test-io-XXXXXX");
    return mkdtemp(work) ? 0 : -1;
}

static int teardown(void **state) {
    (void)state;
    char command[600];
    snprintf(command, sizeof command, "rm -rf '%s'", work);
    return system(command) == 0 ? 0 : -1;
}

static void test_ply_keeps_properties_comments_and_types(void **state) {
    (void)state;
    write_text("tetra.ply", kTetrahedron);
    mdn_io_file *file = NULL;
    assert_int_equal(mdn_io_read(in_work("tetra.ply"), &file), MDN_OK);
    assert_int_equal(mdn_io_vertex_count(file), 4);
    assert_int_equal(mdn_io_triangle_count(file), 4);
    assert_string_equal(mdn_io_format(file), "ply");
    assert_int_equal(mdn_io_is_binary(file), 0);
    assert_int_equal(mdn_io_property_count(file), 3);
    assert_string_equal(mdn_io_property_name(file, 1), "confidence");
    assert_string_equal(mdn_io_property_type(file, 2), "ushort");
    assert_null(mdn_io_property_name(file, 3));
    double quality[4];
    assert_int_equal(mdn_io_get_property(file, 2, quality, 4), MDN_OK);
    assert_true(quality[1] == 65535.0 && quality[3] == 12.0);
    assert_int_equal(mdn_io_comment_count(file), 2);
    assert_string_equal(mdn_io_comment(file, 0), "comment scanned by a test");
    assert_string_equal(mdn_io_comment(file, 1), "obj_info units mm");
    uint32_t triangles[12];
    assert_int_equal(mdn_io_get_triangles(file, triangles, 4), MDN_OK);
    assert_int_equal(triangles[1], 2);

    /* New positions (as a denoise gives them), written back in both encodings. */
    double xyz[12];
    assert_int_equal(mdn_io_get_vertices(file, xyz, 4), MDN_OK);
    xyz[0] = 0.125;     /* exact in float */
    xyz[4] = 1.0 / 3.0; /* not: the file keeps float */
    assert_int_equal(mdn_io_set_vertices(file, xyz, 4), MDN_OK);
    assert_string_equal(mdn_io_left_out(file, in_work("same.ply")), "");
    for (int binary = 0; binary < 2; ++binary) {
        const char *name = binary ? "binary.ply" : "text.ply";
        assert_int_equal(mdn_io_write(file, in_work(name),
                                      binary ? MDN_IO_ENCODING_BINARY : MDN_IO_ENCODING_TEXT),
                         MDN_OK);
        char *text = read_text(in_work(name));
        assert_non_null(strstr(text, "comment scanned by a test\nobj_info units mm\n"));
        assert_non_null(strstr(text, "property float x\nproperty float y\nproperty float z\n"
                                     "property uchar red\nproperty float confidence\n"
                                     "property ushort quality\n"));
        free(text);
        mdn_io_file *again = NULL;
        assert_int_equal(mdn_io_read(in_work(name), &again), MDN_OK);
        assert_int_equal(mdn_io_is_binary(again), binary);
        double back[12], values[4];
        assert_int_equal(mdn_io_get_vertices(again, back, 4), MDN_OK);
        assert_true(back[0] == 0.125);
        assert_true(back[4] == (double)(float)(1.0 / 3.0));
        assert_int_equal(mdn_io_get_property(again, 1, values, 4), MDN_OK);
        assert_true(values[0] == 0.25 && values[3] == 1.0);
        assert_int_equal(mdn_io_get_property(again, 2, values, 4), MDN_OK);
        assert_true(values[1] == 65535.0);
        assert_int_equal(mdn_io_comment_count(again), 2);
        mdn_io_destroy(again);
    }
    /* Another format cannot hold them: said in words. */
    const char *lost = mdn_io_left_out(file, in_work("other.off"));
    assert_non_null(strstr(lost, "confidence"));
    assert_non_null(strstr(lost, "comments"));
    mdn_io_destroy(file);
}

static void test_created_meshes_round_trip_exactly(void **state) {
    (void)state;
    const double xyz[12] = {0.1, 0.2, 0.3, 1.0 / 3.0, 0, 0, 0, 1e-300, 0, 0, 0, -7.25};
    const uint32_t triangles[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    const char *names[] = {"a.off", "a.obj", "a.ply", "a.stl"};
    for (int k = 0; k < 4; ++k) {
        mdn_io_file *file = NULL;
        assert_int_equal(mdn_io_create(xyz, 4, triangles, 4, &file), MDN_OK);
        assert_string_equal(mdn_io_format(file), "");
        assert_int_equal(mdn_io_write(file, in_work(names[k]), MDN_IO_ENCODING_DEFAULT), MDN_OK);
        mdn_io_destroy(file);
        assert_int_equal(mdn_io_read(in_work(names[k]), &file), MDN_OK);
        assert_string_equal(mdn_io_format(file), names[k] + 2);
        assert_int_equal(mdn_io_triangle_count(file), 4);
        double back[12];
        assert_int_equal(mdn_io_get_vertices(file, back, mdn_io_vertex_count(file)), MDN_OK);
        if (k < 3) /* STL stores float and merges vertices by position */
            assert_memory_equal(back, xyz, sizeof xyz);
        mdn_io_destroy(file);
    }
}

static void test_bad_files_and_arguments(void **state) {
    (void)state;
    mdn_io_file *file = (mdn_io_file *)&file; /* must be reset to NULL */
    assert_int_equal(mdn_io_read(in_work("missing.off"), &file), MDN_ERROR_INVALID_ARGUMENT);
    assert_null(file);
    assert_non_null(strstr(mdn_io_last_error(), "missing.off"));
    write_text("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n");
    assert_int_equal(mdn_io_read(in_work("bad.off"), &file), MDN_ERROR_INVALID_MESH);
    assert_non_null(strstr(mdn_io_last_error(), "line 4"));
    write_text("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n");
    assert_int_equal(mdn_io_read(in_work("index.off"), &file), MDN_ERROR_INVALID_MESH);
    write_text("mesh.xyz", "1 2 3\n");
    assert_int_equal(mdn_io_read(in_work("mesh.xyz"), &file), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_io_read(NULL, &file), MDN_ERROR_INVALID_ARGUMENT);

    const double xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint32_t triangle[3] = {0, 1, 3};
    assert_int_equal(mdn_io_create(xyz, 3, triangle, 1, &file), MDN_ERROR_INVALID_MESH);
    const uint32_t good[3] = {0, 1, 2};
    assert_int_equal(mdn_io_create(xyz, 3, good, 1, &file), MDN_OK);
    double small[3];
    assert_int_equal(mdn_io_get_vertices(file, small, 1), MDN_ERROR_INVALID_ARGUMENT);
    const double nan_xyz[9] = {0, 0, 0, NAN, 0, 0, 0, 1, 0};
    assert_int_equal(mdn_io_set_vertices(file, nan_xyz, 3), MDN_ERROR_INVALID_MESH);
    assert_int_equal(mdn_io_set_vertices(file, xyz, 2), MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_io_write(file, in_work("a.off"), MDN_IO_ENCODING_BINARY),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_io_write(file, in_work("a.off"), (mdn_io_encoding)7),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_io_write(file, in_work("no/such/dir/a.off"), MDN_IO_ENCODING_DEFAULT),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(mdn_io_last_error(), "directory"));
    /* A failed write leaves the existing target as it was. */
    write_text("kept.xyz", "kept");
    assert_int_equal(mdn_io_write(file, in_work("kept.xyz"), MDN_IO_ENCODING_DEFAULT),
                     MDN_ERROR_INVALID_ARGUMENT);
    char *kept = read_text(in_work("kept.xyz"));
    assert_string_equal(kept, "kept");
    free(kept);
    mdn_io_destroy(file);
    mdn_io_destroy(NULL);
    assert_int_equal(mdn_io_vertex_count(NULL), 0);
    assert_null(mdn_io_format(NULL));
}

/* A vertex source: the next vertices of a table of count, each coordinate doubled, the normal
 * (0, 0, 1); status, when not MDN_OK, is returned instead. */
struct Source {
    const double *xyz;
    size_t count, next;
    mdn_status status;
};

static mdn_status next_vertices(void *user, double *xyz, double *normals, size_t capacity,
                                size_t *count) {
    struct Source *source = user;
    if (source->status != MDN_OK) return source->status;
    size_t k = 0;
    for (; k < capacity && source->next < source->count; ++k, ++source->next)
        for (int c = 0; c < 3; ++c) {
            xyz[3 * k + c] = 2.0 * source->xyz[3 * source->next + c];
            normals[3 * k + c] = c == 2 ? 1.0 : 0.0;
        }
    *count = k;
    return MDN_OK;
}

static void test_streamed_spill_and_rewrite(void **state) {
    (void)state;
    write_text("tetra.ply", kTetrahedron);
    size_t vertices = 0, triangles = 0;
    assert_int_equal(mdn_io_spill(in_work("tetra.ply"), in_work("positions"), in_work("triangles"),
                                  &vertices, &triangles),
                     MDN_OK);
    assert_int_equal(vertices, 4);
    assert_int_equal(triangles, 4);
    mdn_io_file *file = NULL;
    assert_int_equal(mdn_io_read(in_work("tetra.ply"), &file), MDN_OK);
    double whole[12], spilled[12] = {0};
    uint32_t faces[12], spilled_faces[12] = {0};
    assert_int_equal(mdn_io_get_vertices(file, whole, 4), MDN_OK);
    assert_int_equal(mdn_io_get_triangles(file, faces, 4), MDN_OK);
    mdn_io_destroy(file);
    FILE *f = fopen(in_work("positions"), "rb");
    assert_int_equal(fread(spilled, sizeof(double), 13, f), 12); /* 12 and no more */
    fclose(f);
    f = fopen(in_work("triangles"), "rb");
    assert_int_equal(fread(spilled_faces, sizeof(uint32_t), 13, f), 12);
    fclose(f);
    assert_memory_equal(spilled, whole, sizeof whole);
    assert_memory_equal(spilled_faces, faces, sizeof faces);

    struct Source source = {whole, 4, 0, MDN_OK};
    assert_int_equal(
        mdn_io_rewrite(in_work("tetra.ply"), in_work("out.ply"), next_vertices, &source), MDN_OK);
    char *out = read_text(in_work("out.ply"));
    const char *body = strstr(out, "end_header\n") + strlen("end_header\n");
    assert_memory_equal(out, kTetrahedron, (size_t)(body - out)); /* the header as it was */
    assert_string_equal(body, "0 0 0 255 0.25 7\n2 0 0 1 0.5 65535\n0 2 0 2 0.75 0\n"
                              "0 0 2 3 1 12\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    free(out);

    /* A source of fewer or more vertices, or one that fails: an error, the target as it was. */
    write_text("kept.ply", "kept");
    source = (struct Source){whole, 3, 0, MDN_OK};
    assert_int_equal(
        mdn_io_rewrite(in_work("tetra.ply"), in_work("kept.ply"), next_vertices, &source),
        MDN_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(mdn_io_last_error(), "end after 3 of its 4 vertices"));
    const double five[15] = {0};
    source = (struct Source){five, 5, 0, MDN_OK};
    assert_int_equal(
        mdn_io_rewrite(in_work("tetra.ply"), in_work("kept.ply"), next_vertices, &source),
        MDN_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(mdn_io_last_error(), "more than its 4 vertices"));
    source = (struct Source){whole, 4, 0, MDN_ERROR_CANCELLED};
    assert_int_equal(
        mdn_io_rewrite(in_work("tetra.ply"), in_work("kept.ply"), next_vertices, &source),
        MDN_ERROR_CANCELLED);
    char *kept = read_text(in_work("kept.ply"));
    assert_string_equal(kept, "kept");
    free(kept);
    assert_int_equal(
        mdn_io_rewrite(in_work("tetra.ply"), in_work("out.off"), next_vertices, &source),
        MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_io_rewrite(NULL, in_work("out.ply"), next_vertices, &source),
                     MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_io_rewrite(in_work("tetra.ply"), in_work("out.ply"), NULL, &source),
                     MDN_ERROR_INVALID_ARGUMENT);

    /* Properties in any order: z y x, a normal; each replaced where it stands. */
    write_text("zyx.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float z\n"
                          "property uchar red\nproperty float y\nproperty float nx\n"
                          "property float x\nelement face 1\n"
                          "property list uchar int vertex_indices\nend_header\n"
                          "1 7 2 0 3\n4 8 5 0 6\n7 9 8 0 9\n3 0 1 2\n");
    const double zyx[9] = {3, 2, 1, 6, 5, 4, 9, 8, 7};
    source = (struct Source){zyx, 3, 0, MDN_OK};
    assert_int_equal(
        mdn_io_rewrite(in_work("zyx.ply"), in_work("zyx-out.ply"), next_vertices, &source), MDN_OK);
    out = read_text(in_work("zyx-out.ply"));
    body = strstr(out, "end_header\n") + strlen("end_header\n");
    assert_string_equal(body, "2 7 4 0 6\n8 8 10 0 12\n14 9 16 0 18\n3 0 1 2\n");
    free(out);

    /* OFF: polygons fanned as the whole-file reader fans them; bad files and formats. */
    write_text("quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
    assert_int_equal(mdn_io_spill(in_work("quad.off"), in_work("positions"), in_work("triangles"),
                                  &vertices, &triangles),
                     MDN_OK);
    assert_int_equal(triangles, 2);
    write_text("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n");
    assert_int_equal(
        mdn_io_spill(in_work("bad.off"), in_work("positions"), in_work("triangles"), NULL, NULL),
        MDN_ERROR_INVALID_MESH);
    assert_non_null(strstr(mdn_io_last_error(), "line 4"));
    write_text("mesh.stl", "solid x\nendsolid x\n");
    assert_int_equal(
        mdn_io_spill(in_work("mesh.stl"), in_work("positions"), in_work("triangles"), NULL, NULL),
        MDN_ERROR_INVALID_ARGUMENT);
    assert_int_equal(mdn_io_spill(NULL, in_work("positions"), in_work("triangles"), NULL, NULL),
                     MDN_ERROR_INVALID_ARGUMENT);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ply_keeps_properties_comments_and_types),
        cmocka_unit_test(test_created_meshes_round_trip_exactly),
        cmocka_unit_test(test_bad_files_and_arguments),
        cmocka_unit_test(test_streamed_spill_and_rewrite),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
