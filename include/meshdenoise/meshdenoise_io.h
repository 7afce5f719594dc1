/**
 * @file meshdenoise_io.h
 * @brief libmeshdenoise-io: the meshdenoise CLI's mesh files as a C library.
 *
 * The readers and writers of the `meshdenoise` command, exact and lossless, for every program
 * that moves meshes in and out of libmeshdenoise (the Python binding and meshdenoise-batch use
 * it; vendors may link it too): OFF, OBJ, PLY (ASCII, binary little and big endian) and STL
 * (ASCII, binary), chosen by the file's extension (case-insensitive). A file keeps what it held
 * besides the triangles when written back in its own format with the same counts: PLY vertex
 * properties in their own types (colours, confidence, quality, texture coordinates), PLY
 * comments, float coordinates as float; OFF and OBJ colours and texture coordinates, OBJ groups
 * and materials; normals are recomputed from the new positions. Polygons are fanned into
 * triangles. Coordinates are read exactly (every float and decimal into the nearest double) and
 * written as the shortest decimal that reads back to the same value.
 *
 * Conventions are those of meshdenoise.h: every fallible call returns an mdn_status and
 * mdn_io_last_error() says why (thread-local); handles are opaque, mdn_io_destroy(NULL) does
 * nothing; nothing prints. A failed write leaves an existing file untouched (the new file is
 * written beside it and renamed over it).
 *
 * Link with -lmeshdenoise-io (pkg-config meshdenoise-io, CMake meshdenoise::meshdenoise_io).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef MESHDENOISE_MESHDENOISE_IO_H
#define MESHDENOISE_MESHDENOISE_IO_H

#include <meshdenoise/meshdenoise.h>

#include <stddef.h>
#include <stdint.h>

/**
 * @def MDN_IO_API
 * Marks the functions libmeshdenoise-io exports, as MDN_API does for libmeshdenoise
 * (MDN_BUILDING_IO while the library itself is built).
 */
#if defined(_WIN32)
#if defined(MDN_BUILDING_IO)
#define MDN_IO_API __declspec(dllexport)
#else
#define MDN_IO_API __declspec(dllimport)
#endif
#elif defined(__GNUC__)
#define MDN_IO_API __attribute__((visibility("default")))
#else
#define MDN_IO_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** A mesh file's contents: the mesh (vertices, triangles) and what the file held besides. */
typedef struct mdn_io_file mdn_io_file;

/** How mdn_io_write() encodes a format that has two encodings (PLY, STL). */
typedef enum mdn_io_encoding {
    MDN_IO_ENCODING_DEFAULT =
        0,                      /**< the file's own when read from one; else text PLY, binary STL */
    MDN_IO_ENCODING_TEXT = 1,   /**< ASCII PLY or STL */
    MDN_IO_ENCODING_BINARY = 2, /**< binary little-endian PLY, binary STL */
    MDN_IO_ENCODING_MAX_ENUM = 0x7fffffff /**< not a value: makes the enum int-sized */
} mdn_io_encoding;

/** The message of the calling thread's last failed call of this library ("" when none). */
MDN_IO_API const char *mdn_io_last_error(void);

/** Reads the mesh file at path into *out. Errors: MDN_ERROR_INVALID_ARGUMENT for NULL
 * arguments, an extension no reader knows, or a file that cannot be opened or read;
 * MDN_ERROR_INVALID_MESH for a malformed file (the message names the file and the line or
 * element: a bad number, an index out of range, a truncated file, a file without faces);
 * MDN_ERROR_OUT_OF_MEMORY. On failure *out is NULL. */
MDN_IO_API mdn_status mdn_io_read(const char *path, mdn_io_file **out);

/** A file's contents from buffers (as mdn_mesh_create() takes them; nothing else held), to be
 * written with mdn_io_write(). Errors: MDN_ERROR_INVALID_ARGUMENT for NULL pointers with
 * non-zero counts or a NULL out; MDN_ERROR_INVALID_MESH for an index out of range or a
 * non-finite coordinate; MDN_ERROR_OUT_OF_MEMORY. */
MDN_IO_API mdn_status mdn_io_create(const double *xyz, size_t vertex_count,
                                    const uint32_t *triangles, size_t triangle_count,
                                    mdn_io_file **out);

/** Releases a file's contents. NULL is a no-op. */
MDN_IO_API void mdn_io_destroy(mdn_io_file *file);

/** The number of vertices and of triangles (0 for NULL). */
MDN_IO_API size_t mdn_io_vertex_count(const mdn_io_file *file);
/** @copydoc mdn_io_vertex_count */
MDN_IO_API size_t mdn_io_triangle_count(const mdn_io_file *file);

/** Copies the vertices (3 doubles each, in the file's order) into xyz, which has room for
 * vertex_capacity vertices. Errors: MDN_ERROR_INVALID_ARGUMENT for NULL or a capacity below
 * mdn_io_vertex_count() (xyz is then untouched). */
MDN_IO_API mdn_status mdn_io_get_vertices(const mdn_io_file *file, double *xyz,
                                          size_t vertex_capacity);

/** Copies the triangles (3 zero-based vertex indices each) into triangles, which has room for
 * triangle_capacity triangles. Errors as mdn_io_get_vertices(). */
MDN_IO_API mdn_status mdn_io_get_triangles(const mdn_io_file *file, uint32_t *triangles,
                                           size_t triangle_capacity);

/** Replaces the vertices' positions (the same count; e.g. a denoise's result) for the next
 * mdn_io_write(); everything else the file held stays. Errors: MDN_ERROR_INVALID_ARGUMENT for
 * NULL or vertex_count other than mdn_io_vertex_count(); MDN_ERROR_INVALID_MESH for a
 * non-finite coordinate. On failure the file's contents are unchanged. */
MDN_IO_API mdn_status mdn_io_set_vertices(mdn_io_file *file, const double *xyz,
                                          size_t vertex_count);

/** The format the contents were read as ("off", "obj", "ply", "stl"; "" for mdn_io_create(),
 * NULL for NULL), and whether the file was binary (1) or text (0). */
MDN_IO_API const char *mdn_io_format(const mdn_io_file *file);
/** @copydoc mdn_io_format */
MDN_IO_API int mdn_io_is_binary(const mdn_io_file *file);

/** The PLY vertex properties besides x, y, z, in file order (nx, ny, nz among them when the file
 * had normals): their number, and property index's name and type as the header spells it
 * ("uchar", "float", ...); NULL for NULL or an index out of range. */
MDN_IO_API size_t mdn_io_property_count(const mdn_io_file *file);
/** @copydoc mdn_io_property_count */
MDN_IO_API const char *mdn_io_property_name(const mdn_io_file *file, size_t index);
/** @copydoc mdn_io_property_count */
MDN_IO_API const char *mdn_io_property_type(const mdn_io_file *file, size_t index);

/** Copies property index's values, one per vertex (every value of a PLY scalar type is exact in
 * a double), into values (room for capacity values). Errors: MDN_ERROR_INVALID_ARGUMENT for
 * NULL, an index out of range or a capacity below the vertex count (values untouched). */
MDN_IO_API mdn_status mdn_io_get_property(const mdn_io_file *file, size_t index, double *values,
                                          size_t capacity);

/** The PLY header's comment and obj_info lines, verbatim (written back by mdn_io_write()): their
 * number, and line index (NULL for NULL or an index out of range). */
MDN_IO_API size_t mdn_io_comment_count(const mdn_io_file *file);
/** @copydoc mdn_io_comment_count */
MDN_IO_API const char *mdn_io_comment(const mdn_io_file *file, size_t index);

/** In words, what mdn_io_write(file, path, ...) would leave out of what the file held (a
 * different format, face properties, ...); "" when nothing. The string belongs to file and
 * lasts until the next call with it; NULL for NULL arguments. */
MDN_IO_API const char *mdn_io_left_out(mdn_io_file *file, const char *path);

/** Writes the contents to path in the format of its extension, with what the file held (see
 * above) when the format is the one read and the counts are the same. Errors:
 * MDN_ERROR_INVALID_ARGUMENT for NULL, an extension no writer knows, a binary encoding of OFF
 * or OBJ, an unknown encoding, or a file that cannot be written (path is then as it was);
 * MDN_ERROR_OUT_OF_MEMORY. */
MDN_IO_API mdn_status mdn_io_write(const mdn_io_file *file, const char *path,
                                   mdn_io_encoding encoding);

/* ---- streamed: files larger than a process should hold (tiles through files) ---- */

/** Supplies a streamed rewrite's vertices (mdn_io_rewrite()), in the file's vertex order: up to
 * capacity of them, positions into xyz (3 doubles each) and unit normals into normals (3 each);
 * *count receives how many (0: none left). A status other than MDN_OK stops the rewrite, which
 * returns it. mdn_tiling_results_read() has this form but for the type of its first argument:
 * a two-line function that passes user as the mdn_tiling_results is the source of a tiled run. */
typedef mdn_status (*mdn_io_vertex_source)(void *user, double *xyz, double *normals,
                                           size_t capacity, size_t *count);

/** Streams the mesh file at path (PLY, binary or ASCII, or OFF) into the raw files that
 * mdn_tiling_plan_files() reads: positions_path (3 doubles per vertex) and triangles_path
 * (3 uint32 vertex indices per triangle, polygons fanned), in the machine's byte order. Reads the
 * file once, with memory of bounded size; the checks and messages of mdn_io_read().
 * *vertex_count and *triangle_count (may be NULL) receive the counts. Errors:
 * MDN_ERROR_INVALID_ARGUMENT for NULL paths, a format other than PLY or OFF, a file that cannot
 * be read or a raw file that cannot be written; MDN_ERROR_INVALID_MESH for a malformed file;
 * MDN_ERROR_OUT_OF_MEMORY. */
MDN_IO_API mdn_status mdn_io_spill(const char *path, const char *positions_path,
                                   const char *triangles_path, size_t *vertex_count,
                                   size_t *triangle_count);

/** Writes out_path as the mesh file at path (PLY or OFF; out_path of the same format) with new
 * vertex positions from source and, where the file has vertex normals (PLY nx ny nz, OFF's N),
 * the new normals; everything else byte for byte: every other vertex property and element, the
 * comments, the faces (blank lines of an ASCII PLY body are dropped). Coordinates keep their
 * type (a float PLY stays float); text numbers are the shortest decimals that read back the
 * same. Streams both files with memory of bounded size; out_path is replaced only once
 * complete. Errors: MDN_ERROR_INVALID_ARGUMENT for NULL paths or source, formats that differ
 * or are not PLY or OFF, integer coordinates, a source of fewer or more vertices than the file,
 * files that cannot be read or written; MDN_ERROR_INVALID_MESH for a malformed file; the
 * source's own status; MDN_ERROR_OUT_OF_MEMORY. */
MDN_IO_API mdn_status mdn_io_rewrite(const char *path, const char *out_path,
                                     mdn_io_vertex_source source, void *user);

#ifdef __cplusplus
}
#endif

#endif /* MESHDENOISE_MESHDENOISE_IO_H */
