# What `cmake --install` puts under a prefix, the CMake package another project finds it by, and
# the Debian package CPack makes of the same files (docs/install.md). Included from the top-level
# CMakeLists.txt after every target is defined: it names them, wherever they are declared.
#
#   bin/                      rotbench, rotbench_trig_search, rotbench_worst_case
#   share/rotbench/glsl/      the GLSL library, shaders/lib/*.glsl
#   share/rotbench/cmake/     rotbenchConfig.cmake and its version file, rotbench::glsl,
#                             rotbench_add_shader (cmake/rotbenchShader.cmake)
#   share/doc/rotbench/       reference.md and trig.md: the bounds the library keeps
#
# The package is architecture-independent (GLSL and CMake only), so it lives in share/, which
# find_package searches on every platform, not in a multiarch lib/ folder.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ROTBENCH_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/rotbench)
set(ROTBENCH_INSTALL_GLSLDIR ${ROTBENCH_INSTALL_DATADIR}/glsl)
set(ROTBENCH_INSTALL_CMAKEDIR ${ROTBENCH_INSTALL_DATADIR}/cmake)
set(ROTBENCH_INSTALL_BINDIR ${CMAKE_INSTALL_BINDIR})

# An installed rotbench knows it is one by this folder beside its bin/ (src/vk/drivers.cpp): it
# then reads the prefix's driver list, never the checkout's it was built from.
file(RELATIVE_PATH ROTBENCH_BIN_TO_DATA /prefix/${CMAKE_INSTALL_BINDIR}
     /prefix/${ROTBENCH_INSTALL_DATADIR})
target_compile_definitions(rotbench_core PRIVATE
                           ROTBENCH_INSTALLED_DATA="${ROTBENCH_BIN_TO_DATA}")

# rotbench::glsl: the library's include folder, for shaders that #include "rotation.glsl" and
# the rest (the build tree's own, the prefix's once installed).
add_library(rotbench_glsl INTERFACE)
add_library(rotbench::glsl ALIAS rotbench_glsl)
set_target_properties(rotbench_glsl PROPERTIES EXPORT_NAME glsl)
target_include_directories(rotbench_glsl INTERFACE
                           $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/shaders/lib>
                           $<INSTALL_INTERFACE:${ROTBENCH_INSTALL_GLSLDIR}>)

install(TARGETS rotbench rotbench_trig_search rotbench_worst_case
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shaders/lib/ DESTINATION ${ROTBENCH_INSTALL_GLSLDIR}
        FILES_MATCHING PATTERN "*.glsl")
install(FILES ${PROJECT_SOURCE_DIR}/docs/reference.md ${PROJECT_SOURCE_DIR}/docs/trig.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

install(TARGETS rotbench_glsl EXPORT rotbenchTargets)
install(EXPORT rotbenchTargets NAMESPACE rotbench:: DESTINATION ${ROTBENCH_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rotbenchConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/rotbenchConfig.cmake
                              INSTALL_DESTINATION ${ROTBENCH_INSTALL_CMAKEDIR}
                              PATH_VARS ROTBENCH_INSTALL_GLSLDIR ROTBENCH_INSTALL_BINDIR)
# 0.x: a minor version may change the library's functions, so only the same 0.minor matches.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rotbenchConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/rotbenchConfig.cmake
              ${PROJECT_BINARY_DIR}/rotbenchConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/rotbenchShader.cmake
              ${PROJECT_SOURCE_DIR}/cmake/rotbenchKernelTest.cmake
        DESTINATION ${ROTBENCH_INSTALL_CMAKEDIR})

# The Debian package (scripts/package.sh): the same files under /usr. Depends: what the
# binaries link (dpkg-shlibdeps: libbenchmark, the C and C++ runtimes); the Vulkan loader, which
# Vulkan-Hpp's raii::Context opens with dlopen, so no link names it; the system's lavapipe they
# run on by default; and glslangValidator, which rotbench_add_shader runs.
# Recommends: the validation layer (--validation), spirv-val (rotbench_add_shader validates with
# it when present), valgrind (--count-instructions).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rotbench)
set(CPACK_PACKAGE_VENDOR rotbench)
set(CPACK_PACKAGE_CONTACT "rotbench maintainers <maintainers@rotbench.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Vulkan compute benchmark of rotations and a GLSL library of bounded rotation and trig")
set(CPACK_PACKAGE_DESCRIPTION
    "rotbench rotates points on Vulkan compute (lavapipe by default) beside native CPU
references, each checked against a float64 oracle. The package also installs its GLSL
library (portable sin, cos, atan2 and every rotation formula, each with a derived error bound)
with a CMake package: find_package(rotbench) gives rotbench::glsl and rotbench_add_shader().")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libvulkan1, mesa-vulkan-drivers, glslang-tools")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "vulkan-validationlayers, spirv-tools, valgrind")
include(CPack)
