# SPDX-License-Identifier: GPL-2.0-or-later
# Tests of the SPH solver (CTest label `sph`).
foreach(t kernels drucker_prager methods elastic_wave column_rest wall_friction collapse resume divergence signal artificial_stress threads)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.cpp)
    continue()
  endif()
  add_executable(test_sph_${t} test_${t}.cpp)
  target_link_libraries(test_sph_${t} PRIVATE sph_core GTest::gtest_main)
  target_compile_definitions(test_sph_${t} PRIVATE COLLAPSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(test_sph_${t} PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(test_sph_${t} PRIVATE ${HDF5_C_LIBRARIES})
  target_compile_definitions(test_sph_${t} PRIVATE SPH_EXE="$<TARGET_FILE:sph>")
  add_dependencies(test_sph_${t} sph)
  add_test(NAME sph.${t} COMMAND test_sph_${t})
  set_tests_properties(sph.${t} PROPERTIES LABELS sph TIMEOUT 300
    ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endforeach()
# The records' transpose (sph/pair_record.hpp) tested on the path the solver
# takes: compiled as sph_core is.
target_compile_options(test_sph_methods PRIVATE -march=native)
