# SPDX-License-Identifier: GPL-2.0-or-later
# LAMMPS tests (label `lammps`): the project's LAMMPS styles run by
# lammps-collapse, against the law, against the LIGGGHTS styles run by
# liggghts-collapse, and the engine-neutral DEM tests of tests/dem run again
# on LAMMPS (energy budget of a column, np 2 against np 1, checkpoint and
# resume, the rolling sphere between two plates, nve/sphere/lanes against
# nve/sphere, weight/lanes against gravity).
if(NOT TARGET lammps-collapse)
  return()
endif()
set(_env "LAMMPS_COLLAPSE=$<TARGET_FILE:lammps-collapse>;COLLAPSE_SOURCE_DIR=${PROJECT_SOURCE_DIR};COLLAPSE_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}:${PROJECT_SOURCE_DIR}/tests/dem;PYTHONDONTWRITEBYTECODE=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
if(TARGET liggghts-collapse)
  set(_env "${_env};LIGGGHTS_COLLAPSE=$<TARGET_FILE:liggghts-collapse>")
endif()

file(GLOB LAMMPS_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(t ${LAMMPS_PY_TESTS})
  get_filename_component(n ${t} NAME_WE)
  string(REGEX REPLACE "^test_" "" n ${n})
  file(STRINGS ${t} _needs_liggghts REGEX "LIGGGHTS_REFERENCE")
  if(_needs_liggghts AND NOT TARGET liggghts-collapse)
    continue()
  endif()
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${n})
  add_test(NAME lammps.${n} COMMAND ${Python3_EXECUTABLE} ${t}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${n})
  set_tests_properties(lammps.${n} PROPERTIES LABELS lammps TIMEOUT 600 ENVIRONMENT "${_env}")
endforeach()
# the stock examples' test reads the examples of the LAMMPS source tree the
# styles are built against, and exits 77 when they are absent
set_tests_properties(lammps.stock_examples PROPERTIES SKIP_RETURN_CODE 77
  ENVIRONMENT "${_env};LAMMPS_EXAMPLES=${COLLAPSE_LAMMPS_SOURCE}/examples")

# `plugin load` in a LAMMPS built with PLUGIN (scripts/setup.sh
# --plugin-lammps makes it); exits 77 when that lmp is absent
set(COLLAPSE_PLUGIN_LMP "${PROJECT_SOURCE_DIR}/third_party/lammps-plugin-build/lmp" CACHE FILEPATH
    "a LAMMPS 29 Sep 2021 with the PLUGIN package, for lammps.plugin_load")
set_tests_properties(lammps.plugin_load PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
  ENVIRONMENT "${_env};COLLAPSE_LAMMPS_PLUGIN=$<TARGET_FILE:collapse_lammps_plugin>;COLLAPSE_PLUGIN_LMP=${COLLAPSE_PLUGIN_LMP};COLLAPSE_LAMMPS_SOURCE=${COLLAPSE_LAMMPS_SOURCE}")

foreach(n energy_budget mpi resume rolling_between_plates nve_sphere_lanes weight_lanes)
  add_test(NAME lammps.dem_${n} COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/dem/test_${n}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(lammps.dem_${n} PROPERTIES LABELS lammps TIMEOUT 600
    ENVIRONMENT "${_env};DEM_DRIVER=$<TARGET_FILE:lammps-collapse>")
endforeach()

# The plugin, loaded and used as a LAMMPS with PLUGIN would.
find_package(LAMMPS QUIET CONFIG)
add_executable(test_lammps_plugin test_plugin.cpp)
target_link_libraries(test_lammps_plugin PRIVATE GTest::gtest LAMMPS::lammps MPI::MPI_CXX ${CMAKE_DL_LIBS})
get_target_property(_lmp_inc collapse_lammps_styles INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(test_lammps_plugin SYSTEM PRIVATE ${_lmp_inc})
target_compile_definitions(test_lammps_plugin PRIVATE
  COLLAPSE_LAMMPS_PLUGIN="$<TARGET_FILE:collapse_lammps_plugin>")
add_dependencies(test_lammps_plugin collapse_lammps_plugin)
add_test(NAME lammps.plugin COMMAND test_lammps_plugin)
set_tests_properties(lammps.plugin PROPERTIES LABELS lammps TIMEOUT 120 ENVIRONMENT "${_env}")
