# SPDX-License-Identifier: GPL-2.0-or-later
# C++ tests (GoogleTest) and Python tests (pytest on Debian's /usr/bin/python3),
# all registered with CTest. Each half keeps its tests in its own folder.
include(GoogleTest)

add_subdirectory(cpp)

# Python tests: one CTest entry per test file, run with Debian's interpreter.
file(GLOB PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
set(PY_ENV "COLLAPSE_BUILD_DIR=${CMAKE_BINARY_DIR};COLLAPSE_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONPATH=${PROJECT_SOURCE_DIR}/scripts;PYTHONDONTWRITEBYTECODE=1")
foreach(t ${PY_TESTS})
  get_filename_component(n ${t} NAME_WE)
  if(n MATCHES "^test_stability")
    # One entry per solver, so that ctest -j runs them side by side.
    foreach(solver dem sph)
      add_test(NAME py.${n}.${solver}
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -k ${solver} ${t})
      set_tests_properties(py.${n}.${solver} PROPERTIES ENVIRONMENT "${PY_ENV}"
                           LABELS "python;stability" TIMEOUT 1200)
    endforeach()
    continue()
  endif()
  add_test(NAME py.${n}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
  set_tests_properties(py.${n} PROPERTIES ENVIRONMENT "${PY_ENV}" LABELS python)
endforeach()
# scripts/render in real ParaView: exits 77 (skipped, with the reason) when
# pvbatch or xvfb-run is not installed
if(TEST py.test_render)
  set_tests_properties(py.test_render PROPERTIES SKIP_RETURN_CODE 77 LABELS "python;render" TIMEOUT 600)
endif()

foreach(half dem sph lammps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${half}/CMakeLists.txt)
    add_subdirectory(${half})
  endif()
endforeach()
