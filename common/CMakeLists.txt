# SPDX-License-Identifier: GPL-2.0-or-later
# collapse_common: the C++ shared by both solvers (case reading and
# validation, derived quantities, the output writer).

# The case schema is embedded in the library (the key table of
# docs/case_format.md is generated from the same file).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/case_schema.toml)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/case_schema.toml COLLAPSE_SCHEMA_TEXT)
configure_file(case_schema_embed.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/case_schema_embed.cpp @ONLY)

# The git revision, refreshed at every build (the file only changes when the
# revision does, so nothing rebuilds needlessly).
add_custom_target(collapse_git_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/git_version.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/git_version.cpp
  COMMENT "" VERBATIM)

add_library(collapse_common STATIC
  case.cpp case_schema.cpp case_resolve.cpp case_limits.cpp case_serialise.cpp disk_space.cpp output.cpp output_lock.cpp progress.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/case_schema_embed.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/git_version.cpp)
add_dependencies(collapse_common collapse_git_version)
set_target_properties(collapse_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(collapse_common PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(collapse_common PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(collapse_common PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(collapse_common PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES})

add_executable(collapse-case collapse_case_main.cpp)
target_link_libraries(collapse-case PRIVATE collapse_common)

# The same library for the Python post-processing (scripts/collapse/case.py
# loads it from build/python/): Debian's pybind11-dev.
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_collapse_common python_module.cpp)
target_link_libraries(_collapse_common PRIVATE collapse_common)
set_target_properties(_collapse_common PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
