/* The public header as a strict C11 program sees it (built with -std=c11 -pedantic -Werror),
 * linked against the shared library: a C caller's smallest round trip. */
#include <meshdenoise/meshdenoise.h>

#include <stdio.h>
#include <string.h>

int main(void) {
    const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const uint32_t triangles[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    mdn_mesh *mesh = NULL;
    mdn_params *params = NULL;
    double out[12];
    if (mdn_version() != MDN_VERSION) return 1;
    if (mdn_mesh_create(xyz, 4, triangles, 4, &mesh) != MDN_OK) return 2;
    if (mdn_params_create(MDN_METHOD_TAUBIN, &params) != MDN_OK) return 3;
    if (mdn_params_set_int(params, "iterations", 2) != MDN_OK) return 4;
    if (mdn_denoise(mesh, params, NULL, NULL) != MDN_OK) return 5;
    if (mdn_mesh_get_vertices(mesh, out, 4) != MDN_OK) return 6;
    if (mdn_params_set_int(params, "no_such_name", 1) != MDN_ERROR_INVALID_ARGUMENT) return 7;
    if (strstr(mdn_last_error(), "no_such_name") == NULL) return 8;
    /* Any int may reach an enum parameter from C; negative ones are refused, not undefined
     * behaviour inside the library (UBSan checks this under scripts/sanitize.sh). */
    {
        mdn_mesh *other = NULL;
        mdn_params *none = NULL;
        if (mdn_mesh_create_strided(xyz, (mdn_scalar)-1, 0, 4, triangles, MDN_UINT32, 0, 4,
                                    &other) != MDN_ERROR_INVALID_ARGUMENT)
            return 9;
        if (strstr(mdn_last_error(), "scalar type -1") == NULL) return 10;
        if (mdn_mesh_create_strided(xyz, MDN_FLOAT64, 0, 4, triangles, (mdn_index)-5, 0, 4,
                                    &other) != MDN_ERROR_INVALID_ARGUMENT)
            return 11;
        if (mdn_mesh_get_vertices_strided(mesh, out, (mdn_scalar)-1, 0, 4) !=
            MDN_ERROR_INVALID_ARGUMENT)
            return 12;
        if (mdn_params_create((mdn_method)-1, &none) != MDN_ERROR_INVALID_ARGUMENT || none)
            return 13;
        if (mdn_method_name((mdn_method)-1) != NULL) return 14;
        if (strcmp(mdn_status_string((mdn_status)-1), "unknown status") != 0) return 15;
    }
    mdn_params_destroy(params);
    mdn_mesh_destroy(mesh);
    printf("C11 consumer ok: library %s\n", mdn_version_string());
    return 0;
}
