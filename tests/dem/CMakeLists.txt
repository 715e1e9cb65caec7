# SPDX-License-Identifier: GPL-2.0-or-later
# DEM tests (label `dem`): GoogleTest on the header-only contact law, and
# LIGGGHTS input scripts run by liggghts-collapse with Python checkers
# (Debian's /usr/bin/python3 with numpy/h5py).

add_executable(test_dem_contact_law test_contact_law.cpp)
target_link_libraries(test_dem_contact_law PRIVATE GTest::gtest_main)
target_include_directories(test_dem_contact_law PRIVATE ${PROJECT_SOURCE_DIR}/liggghts_plugin ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_dem_contact_law TEST_PREFIX dem.law. PROPERTIES LABELS dem)

# the pair loop's two traversals (contact/pair_loop.hpp), compiled as the
# styles are (no contraction into FMAs, which could differ between them)
add_executable(test_dem_pair_traversals test_pair_traversals.cpp)
target_link_libraries(test_dem_pair_traversals PRIVATE GTest::gtest_main)
target_include_directories(test_dem_pair_traversals PRIVATE ${PROJECT_SOURCE_DIR}/liggghts_plugin ${PROJECT_SOURCE_DIR})
# the styles' flags, so that the batch of contacts runs in vector lanes here too
include(${PROJECT_SOURCE_DIR}/liggghts_plugin/style_flags.cmake)
collapse_style_flags(test_dem_pair_traversals)
gtest_discover_tests(test_dem_pair_traversals TEST_PREFIX dem.pair. PROPERTIES LABELS dem)

# the expanding wall's list of the grains near it (NearWallGrains), compiled
# as the styles are
add_executable(test_dem_wall_near_grains test_wall_near_grains.cpp)
target_link_libraries(test_dem_wall_near_grains PRIVATE GTest::gtest_main)
target_include_directories(test_dem_wall_near_grains PRIVATE ${PROJECT_SOURCE_DIR}/liggghts_plugin ${PROJECT_SOURCE_DIR})
collapse_style_flags(test_dem_wall_near_grains)
gtest_discover_tests(test_dem_wall_near_grains TEST_PREFIX dem.wall. PROPERTIES LABELS dem)

if(TARGET liggghts-collapse)
  file(GLOB DEM_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
  foreach(t ${DEM_PY_TESTS})
    get_filename_component(n ${t} NAME_WE)
    string(REGEX REPLACE "^test_" "" n ${n})
    add_test(NAME dem.${n} COMMAND ${Python3_EXECUTABLE} ${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(dem.${n} PROPERTIES LABELS dem TIMEOUT 300
      ENVIRONMENT "LIGGGHTS_COLLAPSE=$<TARGET_FILE:liggghts-collapse>;COLLAPSE_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
  # the stock tutorials' test exits 77 when liggghts-doc is not installed
  set_tests_properties(dem.stock_tutorials PROPERTIES SKIP_RETURN_CODE 77)
endif()

add_executable(test_dem_rotational_resistance_rate test_rotational_resistance_rate.cpp)
target_link_libraries(test_dem_rotational_resistance_rate PRIVATE GTest::gtest_main)
target_include_directories(test_dem_rotational_resistance_rate PRIVATE ${PROJECT_SOURCE_DIR}/liggghts_plugin ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_dem_rotational_resistance_rate TEST_PREFIX dem.rotres. PROPERTIES LABELS dem)

add_executable(test_dem_rolling_resistance_epsd test_rolling_resistance_epsd.cpp)
target_link_libraries(test_dem_rolling_resistance_epsd PRIVATE GTest::gtest_main)
target_include_directories(test_dem_rolling_resistance_epsd PRIVATE ${PROJECT_SOURCE_DIR}/liggghts_plugin ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_dem_rolling_resistance_epsd TEST_PREFIX dem.epsd. PROPERTIES LABELS dem)
