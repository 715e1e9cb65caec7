# SPDX-License-Identifier: GPL-2.0-or-later
# The project's LAMMPS styles as a plugin for a LAMMPS of your own, built
# with the PLUGIN package (LAMMPS' convention for plugins, as in its
# examples/plugins: compiled against that tree's headers, not linked to
# liblammps; the styles' symbols are resolved by the lmp that loads them):
#
#   cmake -S liggghts_plugin/lammps/plugin -B build-plugin -DLAMMPS_SOURCE_DIR=/path/to/lammps/src
#   cmake --build build-plugin
#   lmp -in in.script        # with `plugin load build-plugin/libcollapse_lammps_plugin.so`
#
# LAMMPS_SOURCE_DIR is the src/ directory of the tree the lmp was built from
# (its version.h names the version the plugin announces, and LAMMPS warns
# when it differs from the running one). Tried: 29 Sep 2021 (Debian 12) and
# 4 Feb 2025 (liggghts_plugin/README.md). The integer sizes must be the
# lmp's (LAMMPS_SIZES, LAMMPS' default smallbig), and so must the MPI (an lmp
# built without MPI: -DCOLLAPSE_PLUGIN_MPI=off uses the tree's STUBS).
cmake_minimum_required(VERSION 3.18)
project(collapse_lammps_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
option(COLLAPSE_NATIVE "build the styles with -march=native" ON)
option(COLLAPSE_PLUGIN_MPI "the lmp that loads the plugin uses MPI (off: LAMMPS' STUBS)" ON)
set(LAMMPS_SOURCE_DIR "" CACHE PATH "src/ of the LAMMPS source tree the lmp was built from")
set(LAMMPS_SIZES "smallbig" CACHE STRING "LAMMPS integer sizes of that lmp: smallbig, bigbig or smallsmall")
set_property(CACHE LAMMPS_SIZES PROPERTY STRINGS smallbig bigbig smallsmall)

foreach(f lammpsplugin.h version.h GRANULAR/pair_gran_hooke_history.h)
  if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/${f}")
    message(FATAL_ERROR "LAMMPS_SOURCE_DIR = '${LAMMPS_SOURCE_DIR}': no ${f} there; it must be the src/ "
                        "directory of a LAMMPS source tree with the PLUGIN and GRANULAR packages' sources")
  endif()
endforeach()
if(NOT LAMMPS_SIZES MATCHES "^(smallbig|bigbig|smallsmall)$")
  message(FATAL_ERROR "LAMMPS_SIZES = '${LAMMPS_SIZES}': allowed are smallbig, bigbig, smallsmall")
endif()
file(STRINGS "${LAMMPS_SOURCE_DIR}/version.h" _ver REGEX "LAMMPS_VERSION ")
message(STATUS "collapse plugin for ${_ver}")

include(${CMAKE_CURRENT_SOURCE_DIR}/../styles.cmake)
add_library(collapse_lammps_plugin MODULE ${CMAKE_CURRENT_SOURCE_DIR}/../plugin.cpp ${COLLAPSE_LAMMPS_STYLE_SOURCES})
set_target_properties(collapse_lammps_plugin PROPERTIES PREFIX "lib")
collapse_lammps_style_options(collapse_lammps_plugin PRIVATE ${LAMMPS_SOURCE_DIR})
string(TOUPPER "${LAMMPS_SIZES}" _sizes)
target_compile_definitions(collapse_lammps_plugin PRIVATE LAMMPS_${_sizes})
if(COLLAPSE_PLUGIN_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(collapse_lammps_plugin PRIVATE MPI::MPI_CXX)
else()
  target_include_directories(collapse_lammps_plugin SYSTEM PRIVATE ${LAMMPS_SOURCE_DIR}/STUBS)
endif()
