# rotbench_add_kernel_test(<name> <declaration.toml> [KERNEL kernel] [POINTS n] [ARGS flag...])
# A ctest test that holds a point kernel declared in a file (docs/kernel-files.md) to the bound
# its declaration states, on the default device with the Khronos validation layer on: the
# installed rotbench runs it in every layout (`run --kernel-file <declaration> --kernels
# <kernel> --validation`), and the test fails on a broken bound, a validation message, an
# unwritten or over-written output, or a declaration or shader rotbench refuses. KERNEL is the
# declaration's `name` (default: <name>); POINTS the points per case (default 65536); ARGS more
# `rotbench run` flags (--device, --layouts, --storage float16, ...).
function(rotbench_add_kernel_test NAME DECLARATION)
  cmake_parse_arguments(ARG "" "KERNEL;POINTS" "ARGS" ${ARGN})
  if(NOT ARG_KERNEL)
    set(ARG_KERNEL ${NAME})
  endif()
  if(NOT ARG_POINTS)
    set(ARG_POINTS 65536)
  endif()
  get_filename_component(declaration ${DECLARATION} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  if(NOT EXISTS ${declaration})
    message(FATAL_ERROR "rotbench_add_kernel_test(${NAME}): no declaration ${declaration}")
  endif()
  add_test(NAME ${NAME}
           COMMAND ${rotbench_EXECUTABLE} run --kernel-file ${declaration} --kernels ${ARG_KERNEL}
                   --points ${ARG_POINTS} --repetitions 1 --no-cpu --validation ${ARG_ARGS})
endfunction()
