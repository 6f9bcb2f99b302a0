# The GPU tests per Vulkan implementation, from the driver list scripts/setup.sh wrote
# (ROTBENCH_DRIVERS, src/vk/drivers.hpp):
# - the discovered gtest cases run in this process on every lavapipe it can load: the system's
#   and the unpacked ones built for this C library;
# - every unpacked driver runs the Smoke cases and the worst cases found alone (VK_DRIVER_FILES
#   names only it), started under its own dynamic loader where it needs a newer C library;
# - the newest Mesa, the default device, runs the whole per-kernel suite the same way.

if(EXISTS "${ROTBENCH_DRIVERS}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${ROTBENCH_DRIVERS}")
  file(READ "${ROTBENCH_DRIVERS}" ROTBENCH_DRIVERS_JSON)
else()
  set(ROTBENCH_DRIVERS_JSON "[]")
endif()
string(JSON ROTBENCH_DRIVER_COUNT LENGTH "${ROTBENCH_DRIVERS_JSON}")

# Reads driver I of the list into NAME, ICD, LOADER and LIBRARY_PATH in the caller's scope.
macro(rotbench_read_driver I)
  foreach(field name icd loader library_path)
    string(TOUPPER ${field} upper)
    string(JSON ${upper} GET "${ROTBENCH_DRIVERS_JSON}" ${I} ${field})
  endforeach()
endmacro()

# OUT: the ICD manifests of the system's lavapipes and of the unpacked Mesa drivers this process
# loads, ':'-separated (SwiftShader runs its Smoke cases apart).
function(rotbench_in_process_lavapipes OUT)
  file(GLOB icds /usr/share/vulkan/icd.d/lvp_icd*.json)
  if(ROTBENCH_DRIVER_COUNT GREATER 0)
    math(EXPR last "${ROTBENCH_DRIVER_COUNT} - 1")
    foreach(i RANGE ${last})
      rotbench_read_driver(${i})
      if(LOADER STREQUAL "" AND NAME MATCHES "^Mesa ")
        list(APPEND icds "${ICD}")
      endif()
    endforeach()
  endif()
  list(JOIN icds ":" joined)
  set(${OUT} "${joined}" PARENT_SCOPE)
endfunction()

function(rotbench_driver_tests TARGET)
  if(ROTBENCH_DRIVER_COUNT EQUAL 0)
    return()
  endif()
  math(EXPR last "${ROTBENCH_DRIVER_COUNT} - 1")
  set(newest_mesa "")
  foreach(i RANGE ${last})
    rotbench_read_driver(${i})
    if(NAME MATCHES "^Mesa (.*)$" AND (newest_mesa STREQUAL "" OR CMAKE_MATCH_1 VERSION_GREATER newest_mesa))
      set(newest_mesa "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  foreach(i RANGE ${last})
    rotbench_read_driver(${i})
    set(command $<TARGET_FILE:${TARGET}>)
    if(NOT LOADER STREQUAL "")
      set(command "${LOADER}" --library-path "${LIBRARY_PATH}" ${command})
    endif()
    string(REGEX REPLACE "[^A-Za-z0-9.]+" "_" slug "${NAME}")
    set(filters "Smoke.*:WorstCases.*")
    if(NAME STREQUAL "Mesa ${newest_mesa}")
      list(APPEND filters "AllKernels/*:Catalogue/*")
    endif()
    foreach(filter IN LISTS filters)
      string(REGEX REPLACE "[^A-Za-z]+.*" "" suite "${filter}")
      add_test(NAME gpu_${slug}_${suite} COMMAND ${command} --gtest_filter=${filter})
      # The whole per-kernel suite is the longest test of all (COST: tests/CMakeLists.txt).
      if(suite STREQUAL "AllKernels")
        set_tests_properties(gpu_${slug}_${suite} PROPERTIES COST 120)
      endif()
      set_tests_properties(gpu_${slug}_${suite} PROPERTIES TIMEOUT 900 ENVIRONMENT
        "ROTBENCH_VALIDATION=1;XDG_RUNTIME_DIR=/tmp;VK_DRIVER_FILES=${ICD};ROTBENCH_DRIVER=${NAME}")
    endforeach()
  endforeach()
endfunction()
