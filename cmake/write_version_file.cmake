# cmake -DVERSION=x.y.z -DOUT=file -P write_version_file.cmake: a package version file
# (same major version compatible, 64-bit), for packages assembled outside a CMake install.
include(CMakePackageConfigHelpers)
set(CMAKE_SIZEOF_VOID_P 8)
write_basic_package_version_file("${OUT}" VERSION "${VERSION}" COMPATIBILITY SameMajorVersion)
