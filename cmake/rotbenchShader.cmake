# How a compute shader is compiled against rotbench's GLSL library: rotbench's own kernels
# (cmake/Shaders.cmake) and, installed beside rotbenchConfig.cmake, another project's
# (rotbench_add_shader). One command line for both, so that a user's shader is built as the
# kernels whose bounds docs/reference.md and docs/trig.md state: glslangValidator for Vulkan 1.2,
# the version whose float controls the library's RoundingModeRTE declaration needs
# (shaders/lib/rounding.glsl), then spirv-val where it is installed. glslang's depfile makes an
# edit to a shader or to anything it includes rebuild it.

find_program(ROTBENCH_GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(ROTBENCH_SPIRV_VAL spirv-val)

# rotbench_compile_spirv(SOURCE src NAME name DIRECTORY dir OUTPUT_VARIABLE var [HEADER]
#                        [INCLUDE_DIRECTORIES dir...] [DEFINES NAME[=VALUE]...]
#                        [VALIDATOR_FLAGS flag...])
# Compiles src into dir/name.spv, and with HEADER also into dir/name.h, the SPIR-V as a uint32_t
# array spirv_<name> to embed (the .spv then a byproduct). var: the file the build depends on.
function(rotbench_compile_spirv)
  cmake_parse_arguments(ARG "HEADER" "SOURCE;NAME;DIRECTORY;OUTPUT_VARIABLE"
                        "INCLUDE_DIRECTORIES;DEFINES;VALIDATOR_FLAGS" ${ARGN})
  set(spv ${ARG_DIRECTORY}/${ARG_NAME}.spv)
  set(glslang ${ROTBENCH_GLSLANG_VALIDATOR} --quiet --target-env vulkan1.2)
  foreach(dir IN LISTS ARG_INCLUDE_DIRECTORIES)
    list(APPEND glslang -I${dir})
  endforeach()
  foreach(d IN LISTS ARG_DEFINES)
    if(d)
      list(APPEND glslang -D${d})
    endif()
  endforeach()
  set(validate "")
  if(ROTBENCH_SPIRV_VAL)
    set(validate COMMAND ${ROTBENCH_SPIRV_VAL} --target-env vulkan1.2 ${ARG_VALIDATOR_FLAGS} ${spv})
  endif()
  if(ARG_HEADER)
    set(out ${ARG_DIRECTORY}/${ARG_NAME}.h)
    add_custom_command(
      OUTPUT ${out}
      BYPRODUCTS ${spv}
      COMMAND ${glslang} -o ${spv} ${ARG_SOURCE}
      ${validate}
      # The depfile comes from the command that writes the output, so that it names ${out}:
      # naming the .spv left every header dirty and every build rebuilt all.
      COMMAND ${glslang} --vn spirv_${ARG_NAME} --depfile ${out}.d -o ${out} ${ARG_SOURCE}
      DEPENDS ${ARG_SOURCE}
      DEPFILE ${out}.d
      COMMENT "GLSL -> SPIR-V ${ARG_NAME}"
      VERBATIM)
  else()
    set(out ${spv})
    add_custom_command(
      OUTPUT ${out}
      COMMAND ${glslang} --depfile ${out}.d -o ${out} ${ARG_SOURCE}
      ${validate}
      DEPENDS ${ARG_SOURCE}
      DEPFILE ${out}.d
      COMMENT "GLSL -> SPIR-V ${ARG_NAME}"
      VERBATIM)
  endif()
  set(${ARG_OUTPUT_VARIABLE} ${out} PARENT_SCOPE)
endfunction()

# rotbench_add_shader(<target> <source.comp>... [OUTPUT_DIRECTORY dir] [DEFINES NAME[=VALUE]...]
#                     [EMBED])
# Compiles each source against rotbench::glsl (its #include "rotation.glsl", "trig.glsl", ...)
# into OUTPUT_DIRECTORY/<source name>.spv (default: rotbench_spirv/ in the current binary
# folder). An existing <target> gets them as sources, so it is built after them; otherwise a
# custom target <target> is made that builds them by default. With EMBED each is also a header
# <source name>.h defining `spirv_<source name>`, a uint32_t array, and the folder is added to
# an existing <target>'s include path. The target's ROTBENCH_SPIRV property lists the files.
function(rotbench_add_shader TARGET)
  cmake_parse_arguments(ARG "EMBED" "OUTPUT_DIRECTORY" "DEFINES" ${ARGN})
  if(NOT ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "rotbench_add_shader(${TARGET}): no shader source given")
  endif()
  if(NOT ARG_OUTPUT_DIRECTORY)
    set(ARG_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/rotbench_spirv)
  endif()
  get_target_property(includes rotbench::glsl INTERFACE_INCLUDE_DIRECTORIES)
  file(MAKE_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  set(header "")
  if(ARG_EMBED)
    set(header HEADER)
  endif()
  set(outputs "")
  foreach(source IN LISTS ARG_UNPARSED_ARGUMENTS)
    get_filename_component(path ${source} ABSOLUTE)
    if(NOT EXISTS ${path})
      message(FATAL_ERROR "rotbench_add_shader(${TARGET}): no shader ${path}")
    endif()
    get_filename_component(name ${source} NAME_WE)
    rotbench_compile_spirv(SOURCE ${path} NAME ${name} DIRECTORY ${ARG_OUTPUT_DIRECTORY}
                           INCLUDE_DIRECTORIES ${includes} DEFINES ${ARG_DEFINES} ${header}
                           OUTPUT_VARIABLE out)
    list(APPEND outputs ${out})
  endforeach()
  if(TARGET ${TARGET})
    target_sources(${TARGET} PRIVATE ${outputs})
    if(ARG_EMBED)
      target_include_directories(${TARGET} PRIVATE ${ARG_OUTPUT_DIRECTORY})
    endif()
  else()
    add_custom_target(${TARGET} ALL DEPENDS ${outputs})
  endif()
  set_property(TARGET ${TARGET} APPEND PROPERTY ROTBENCH_SPIRV ${outputs})
endfunction()
