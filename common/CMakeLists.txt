# SPDX-License-Identifier: GPL-2.0-or-later
# collapse_common: the C++ shared by both solvers (case reading and
# validation, derived quantities, the output writer).

# The case schema is embedded in the library (one source of truth with the
# Python reader, which reads the same file).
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
  case.cpp output.cpp progress.cpp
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
