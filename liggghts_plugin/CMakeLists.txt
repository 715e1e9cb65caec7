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
  engine/fix_rotational_resistance.cpp
  engine/fix_wall_expanding_cylinder.cpp
  engine/fix_energy_budget.cpp
  engine/fix_nve_sphere_lanes.cpp
  liggghts/register_styles.cpp)
target_include_directories(collapse_liggghts_styles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/liggghts ${CMAKE_CURRENT_SOURCE_DIR}/engine
  ${CMAKE_CURRENT_SOURCE_DIR}/driver)
# LIGGGHTS' own headers are not -Wall clean: include them as system headers.
target_include_directories(collapse_liggghts_styles SYSTEM PUBLIC ${LIGGGHTS_INCLUDE_DIR})
target_link_libraries(collapse_liggghts_styles PUBLIC collapse_contact ${LIGGGHTS_LIBRARY} MPI::MPI_CXX)
# The pair loop is most of a run's time; built for this machine's CPU it
# runs faster (paper a = 2 column: 123-126 -> 139-155 steps/s with FMA
# contraction). -ffp-contract=off: no fused multiply-add placed by the
# compiler, so that the loop with the energy tallies and the loop without
# them compute the same forces to the bit (dem.switches asserts that the
# tallies change no trajectory; with contraction they differed by 7e-5 m).
# -fno-math-errno: a square root needs no errno check (every one the styles
# take is of a sum of squares, >= 0; the values are the same), so that the
# pair loop's batch of contacts is computed in vector lanes
# (contact/pair_loop.hpp, contact_lanes; with the check GCC keeps the loop
# scalar). -fno-trapping-math: the project traps no floating-point
# exception, so the law's branches may be computed on both sides and
# selected; without AVX-512's masks (AVX2, SSE2) GCC vectorises the batch
# only so (the same values).
if(COLLAPSE_NATIVE)
  target_compile_options(collapse_liggghts_styles PRIVATE -march=native)
endif()
target_compile_options(collapse_liggghts_styles PRIVATE -ffp-contract=off -fno-math-errno -fno-trapping-math)

add_executable(liggghts-collapse driver/driver_main.cpp driver/collapse_run.cpp driver/packing.cpp
  driver/checkpoint.cpp driver/engine.cpp)
target_link_libraries(liggghts-collapse PRIVATE collapse_liggghts_styles collapse_common)
target_compile_definitions(liggghts-collapse PRIVATE
  COLLAPSE_DEM_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
