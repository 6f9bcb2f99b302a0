# Build-time SPIR-V: each kernel is compiled by glslangValidator, checked by spirv-val and
# embedded as a uint32_t array in a generated header, so the binaries read no file at run time.
# glslang's depfile makes an edit to a shader or to anything it includes rebuild what uses it.

find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_VAL spirv-val REQUIRED)

set(ROTBENCH_SPIRV_DIR ${CMAKE_BINARY_DIR}/generated/rotbench/spirv)
set(ROTBENCH_SPIRV_HEADERS "")

# rotbench_shader(NAME name SOURCE file.comp [DEFINES D=V ...])
# A variant of a kernel that needs different code (not just other constants) is a second call
# with other DEFINES, as uVkCompute's shader permutations, never a copied shader file.
function(rotbench_shader)
  cmake_parse_arguments(ARG "" "NAME;SOURCE" "DEFINES" ${ARGN})
  set(src ${CMAKE_SOURCE_DIR}/shaders/kernels/${ARG_SOURCE})
  set(spv ${ROTBENCH_SPIRV_DIR}/${ARG_NAME}.spv)
  set(hdr ${ROTBENCH_SPIRV_DIR}/${ARG_NAME}.h)
  set(defines "")
  foreach(d IN LISTS ARG_DEFINES)
    list(APPEND defines -D${d})
  endforeach()
  set(glslang ${GLSLANG_VALIDATOR} --quiet --target-env vulkan1.2 -I${CMAKE_SOURCE_DIR}/shaders/lib ${defines})
  add_custom_command(
    OUTPUT ${hdr}
    BYPRODUCTS ${spv}
    COMMAND ${glslang} --depfile ${hdr}.d -o ${spv} ${src}
    COMMAND ${SPIRV_VAL} --target-env vulkan1.2 ${spv}
    COMMAND ${glslang} --vn spirv_${ARG_NAME} -o ${hdr} ${src}
    DEPENDS ${src}
    DEPFILE ${hdr}.d
    COMMENT "GLSL -> SPIR-V ${ARG_NAME}"
    VERBATIM)
  set(ROTBENCH_SPIRV_HEADERS ${ROTBENCH_SPIRV_HEADERS} ${hdr} PARENT_SCOPE)
endfunction()
