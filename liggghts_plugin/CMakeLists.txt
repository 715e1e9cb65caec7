# SPDX-License-Identifier: GPL-2.0-or-later
# The project's DEM styles: framework-free physics in contact/ (the contact
# law and its sub-models and tallies, the wall geometry, rotational
# resistance, the energy budget); the fixes written once in engine/ and
# compiled against each engine (engine/engine_api.h holds the calls in
# which the two differ); the pair loop written once in contact/ and each
# engine's pair style, which sits on its own contact history, with the
# registration in liggghts/ (Debian's libliggghts-dev 3.8.0, driver
# liggghts-collapse) and lammps/ (Debian's liblammps-dev 29 Sep 2021, driver
# lammps-collapse and a plugin); driver/ the engine-neutral driver both
# engines build (the case workflow, packing, checkpoints).

# Header-only physics (no LIGGGHTS/LAMMPS dependency), used by both engines.
add_library(collapse_contact INTERFACE)
target_include_directories(collapse_contact INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})

add_subdirectory(lammps)

find_path(LIGGGHTS_INCLUDE_DIR lammps.h PATHS /usr/include/liggghts NO_DEFAULT_PATH)
find_library(LIGGGHTS_LIBRARY NAMES liggghts)
if(NOT LIGGGHTS_INCLUDE_DIR OR NOT LIGGGHTS_LIBRARY)
  message(WARNING "libliggghts-dev not found: liggghts-collapse is not built")
  return()
endif()

add_library(collapse_liggghts_styles STATIC
  liggghts/pair_gran_lsd.cpp
  liggghts/neighbor_compact_bins.cpp
  liggghts/fix_contact_history_branch_free.cpp
  engine/fix_rotational_resistance.cpp
  engine/fix_wall_expanding_cylinder.cpp
  engine/fix_energy_budget.cpp
  engine/fix_nve_sphere_lanes.cpp
  engine/fix_weight_lanes.cpp
  liggghts/register_styles.cpp)
target_include_directories(collapse_liggghts_styles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/liggghts ${CMAKE_CURRENT_SOURCE_DIR}/engine
  ${CMAKE_CURRENT_SOURCE_DIR}/driver)
# LIGGGHTS' own headers are not -Wall clean: include them as system headers.
target_include_directories(collapse_liggghts_styles SYSTEM PUBLIC ${LIGGGHTS_INCLUDE_DIR})
target_link_libraries(collapse_liggghts_styles PUBLIC collapse_contact ${LIGGGHTS_LIBRARY} MPI::MPI_CXX)
# compiled as every DEM style is (style_flags.cmake: -march=native, no FMA
# contraction, no errno, no trapping math)
include(${CMAKE_CURRENT_SOURCE_DIR}/style_flags.cmake)
collapse_style_flags(collapse_liggghts_styles)

add_executable(liggghts-collapse driver/driver_main.cpp driver/collapse_run.cpp driver/packing.cpp
  driver/checkpoint.cpp driver/engine.cpp)
target_link_libraries(liggghts-collapse PRIVATE collapse_liggghts_styles collapse_common)
target_compile_definitions(liggghts-collapse PRIVATE
  COLLAPSE_DEM_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
