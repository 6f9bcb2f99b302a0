# Build-time SPIR-V, read from the kernel tables: each kernel is compiled by glslangValidator,
# checked by spirv-val and embedded as a uint32_t array in a generated header, so the binaries
# read no file at run time (cmake/rotbenchShader.cmake: the command line, which an installed
# rotbench_add_shader shares).
#
# The tables (src/kernels/point_kernels.cpp, src/catalogue/*.cpp, src/means/reductions.cpp) declare every kernel once, with
# designated initializers; this file reads three of their fields, in table order:
#   .name = "quat_fast"            a kernel, and the name of its SPIR-V
#   .shader = "quat_fast.comp"     its source in shaders/kernels/
#   .defines = "ROTBENCH_PRECISE"  preprocessor definitions of its build (optional, space-separated)
#   .plain_shader = "plain/quat_fast.comp"  a point kernel's plain shader (optional), built as
#                                  <name>_plain: the suite's gpu_plain reference
# A variant that needs different code is another entry with other defines, as uVkCompute's
# shader permutations, never a copied shader file. A point kernel is also built with each of
# its other buffer accesses (shaders/lib/points.glsl: ROTBENCH_DESCRIPTORS, ..._SUBGROUP_UNIFORM,
# ..._VECTOR_DESCRIPTORS, ..._FLOAT16), as <name>_descriptors, <name>_subgroup_uniform,
# <name>_vector_descriptors and <name>_float16, and a record
# kernel with ROTBENCH_COMPUTE_ONLY (shaders/lib/records.glsl) as <name>_compute_only.
# rotbench_spirv_registry() then writes rotbench/spirv/registry.h: every SPIR-V by name, which
# src/kernels/spirv.cpp serves to the tables.

# A user's build validates where spirv-val is installed; this one always does.
find_program(ROTBENCH_SPIRV_VAL spirv-val REQUIRED)
include(${CMAKE_CURRENT_LIST_DIR}/rotbenchShader.cmake)

set(ROTBENCH_SPIRV_DIR ${CMAKE_BINARY_DIR}/generated/rotbench/spirv)
set(ROTBENCH_SPIRV_HEADERS "")
set(ROTBENCH_SPIRV_NAMES "")
set(ROTBENCH_POINT_BUILDS descriptors subgroup_uniform vector_descriptors float16)

function(rotbench_shader NAME SOURCE DEFINES)
  set(src ${CMAKE_SOURCE_DIR}/shaders/kernels/${SOURCE})
  if(NOT EXISTS ${src})
    message(FATAL_ERROR "kernel ${NAME}: no shader shaders/kernels/${SOURCE}")
  endif()
  # The vector-descriptors build reads packed points as vec3 arrays of a 12-byte stride, which
  # scalar block layout allows (the device enables scalarBlockLayout: src/vk/context.cpp).
  set(val_flags "")
  if("ROTBENCH_VECTOR_DESCRIPTORS" IN_LIST DEFINES)
    list(APPEND val_flags --scalar-block-layout)
  endif()
  rotbench_compile_spirv(SOURCE ${src} NAME ${NAME} DIRECTORY ${ROTBENCH_SPIRV_DIR} HEADER
                         INCLUDE_DIRECTORIES ${CMAKE_SOURCE_DIR}/shaders/lib DEFINES ${DEFINES}
                         VALIDATOR_FLAGS ${val_flags} OUTPUT_VARIABLE hdr)
  set(ROTBENCH_SPIRV_HEADERS ${ROTBENCH_SPIRV_HEADERS} ${hdr} PARENT_SCOPE)
  set(ROTBENCH_SPIRV_NAMES ${ROTBENCH_SPIRV_NAMES} ${NAME} PARENT_SCOPE)
endfunction()

# rotbench_kernel_table(KIND point|record|reduction FILES table.cpp...): every kernel the tables
# declare. A reduction kernel (src/means/reductions.cpp) has its one build.
macro(rotbench_kernel_table)
  cmake_parse_arguments(TABLE "" "KIND" "FILES" ${ARGN})
  foreach(table IN LISTS TABLE_FILES)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${table})
    file(STRINGS ${table} lines REGEX "\\.(name|shader|defines|plain_shader) = \"")
    set(entries "")
    set(name "")
    foreach(line IN LISTS lines)
      if(line MATCHES "\\.name = \"([^\"]+)\"")
        if(name)
          list(APPEND entries "${name}|${shader}|${defines}|${plain}")
        endif()
        set(name ${CMAKE_MATCH_1})
        set(shader "")
        set(defines "")
        set(plain "")
      endif()
      if(line MATCHES "\\.shader = \"([^\"]+)\"")
        set(shader ${CMAKE_MATCH_1})
      endif()
      if(line MATCHES "\\.defines = \"([^\"]*)\"")
        set(defines "${CMAKE_MATCH_1}")
      endif()
      if(line MATCHES "\\.plain_shader = \"([^\"]+)\"")
        set(plain ${CMAKE_MATCH_1})
      endif()
    endforeach()
    if(name)
      list(APPEND entries "${name}|${shader}|${defines}|${plain}")
    endif()
    foreach(entry IN LISTS entries)
      string(REPLACE "|" ";" fields "${entry}")
      list(GET fields 0 name)
      list(GET fields 1 shader)
      list(GET fields 2 defines)
      list(GET fields 3 plain)
      string(REPLACE " " ";" defines "${defines}")
      if(NOT shader)
        message(FATAL_ERROR "kernel ${name} in ${table} has no .shader")
      endif()
      rotbench_shader(${name} ${shader} "${defines}")
      if(TABLE_KIND STREQUAL "point")
        foreach(build IN LISTS ROTBENCH_POINT_BUILDS)
          string(TOUPPER ${build} define)
          rotbench_shader(${name}_${build} ${shader} "${defines};ROTBENCH_${define}")
        endforeach()
        if(plain)
          rotbench_shader(${name}_plain ${plain} "")
        endif()
      elseif(TABLE_KIND STREQUAL "record")
        rotbench_shader(${name}_compute_only ${shader} "${defines};ROTBENCH_COMPUTE_ONLY")
      endif()
    endforeach()
  endforeach()
endmacro()

function(rotbench_spirv_registry)
  set(includes "")
  set(entries "")
  foreach(name IN LISTS ROTBENCH_SPIRV_NAMES)
    string(APPEND includes "#include \"rotbench/spirv/${name}.h\"\n")
    string(APPEND entries "    SpirvEntry{\"${name}\", spirv_${name}},\n")
  endforeach()
  file(CONFIGURE OUTPUT ${ROTBENCH_SPIRV_DIR}/registry.h CONTENT
"// Generated by cmake/Shaders.cmake from the kernel tables: every SPIR-V by name.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

${includes}
namespace rotbench::generated {

struct SpirvEntry {
  std::string_view name;
  std::span<const std::uint32_t> words;
};

inline constexpr std::array kSpirv{
${entries}};

}  // namespace rotbench::generated
")
endfunction()
