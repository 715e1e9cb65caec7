# SPDX-License-Identifier: GPL-2.0-or-later
# LAMMPS adapters of the project's DEM styles (the pair here, the fixes in
# ../engine/ compiled for LAMMPS), the driver lammps-collapse and
# the plugin libcollapse_lammps_plugin.so. Debian's liblammps-dev installs
# headers that include LAMMPS' bundled fmt v7 (not packaged by Debian) and
# lacks the GRANULAR package's headers: both come from the Debian source
# package of the same version, unpacked by scripts/setup.sh into
# third_party/lammps-src (COLLAPSE_LAMMPS_SOURCE to use another copy).

set(COLLAPSE_LAMMPS_SOURCE "${PROJECT_SOURCE_DIR}/third_party/lammps-src" CACHE PATH
    "LAMMPS source tree matching liblammps-dev (for fmt/ and GRANULAR/ headers)")
find_package(LAMMPS QUIET CONFIG)
set(_src "${COLLAPSE_LAMMPS_SOURCE}/src")
if(NOT LAMMPS_FOUND)
  message(STATUS "LAMMPS target skipped: liblammps-dev (CMake package LAMMPS) not found")
  return()
endif()
if(NOT EXISTS "${_src}/fmt/format.h" OR NOT EXISTS "${_src}/GRANULAR/pair_gran_hooke_history.h")
  message(STATUS "LAMMPS target skipped: no LAMMPS source headers in ${COLLAPSE_LAMMPS_SOURCE} (scripts/setup.sh obtains them)")
  return()
endif()
file(STRINGS "${_src}/version.h" _ver REGEX "LAMMPS_VERSION")
if(NOT _ver MATCHES "\"29 Sep 2021\"")
  message(STATUS "LAMMPS target skipped: ${_src} is not LAMMPS 29 Sep 2021 (${_ver})")
  return()
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/styles.cmake)
add_library(collapse_lammps_styles STATIC ${COLLAPSE_LAMMPS_STYLE_SOURCES} register_styles.cpp)
set_target_properties(collapse_lammps_styles PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The source tree's headers are byte-identical to Debian's, plus fmt/ and GRANULAR/.
collapse_lammps_style_options(collapse_lammps_styles PUBLIC ${_src})
target_link_libraries(collapse_lammps_styles PUBLIC collapse_contact LAMMPS::lammps MPI::MPI_CXX)

add_executable(lammps-collapse ../driver/driver_main.cpp ../driver/collapse_run.cpp ../driver/packing.cpp
  ../driver/checkpoint.cpp ../driver/engine.cpp)
target_link_libraries(lammps-collapse PRIVATE collapse_lammps_styles collapse_common)
target_compile_definitions(lammps-collapse PRIVATE COLLAPSE_ENGINE="lammps" COLLAPSE_ENGINE_NAME="LAMMPS" COLLAPSE_INSERT_FRACTION=0.15
  COLLAPSE_DEM_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")

# For a LAMMPS 29 Sep 2021 built with the PLUGIN package: `plugin load
# libcollapse_lammps_plugin.so` (plugin/CMakeLists.txt builds it against
# another LAMMPS tree).
add_library(collapse_lammps_plugin MODULE plugin.cpp)
target_link_libraries(collapse_lammps_plugin PRIVATE collapse_lammps_styles)
set_target_properties(collapse_lammps_plugin PROPERTIES PREFIX "lib")
