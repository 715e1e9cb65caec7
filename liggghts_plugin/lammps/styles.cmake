# SPDX-License-Identifier: GPL-2.0-or-later
# The project's LAMMPS styles, listed once for the two builds that compile
# them: the project's own (CMakeLists.txt here: lammps-collapse and the
# plugin against Debian's LAMMPS 29 Sep 2021) and the plugin against any
# LAMMPS source tree (plugin/CMakeLists.txt).
set(COLLAPSE_LAMMPS_STYLE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/pair_gran_lsd.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../engine/fix_rotational_resistance.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../engine/fix_wall_expanding_cylinder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../engine/fix_energy_budget.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../engine/fix_nve_sphere_lanes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../engine/fix_weight_lanes.cpp)

include(${CMAKE_CURRENT_LIST_DIR}/../style_flags.cmake)

# How the styles are compiled: the fixes of ../engine/ for LAMMPS
# (../engine/engine_api.h), the law's headers of ../contact/ and ../../common/,
# LAMMPS' headers (src/ and src/GRANULAR/ of LAMMPS_SRC) as system headers
# (not -Wall clean), and no fused multiply-add contraction, so that the
# loops with and without the energy tallies compute the same forces to the
# bit (tests/dem/test_switches.py).
function(collapse_lammps_style_options target scope lammps_src)
  target_compile_definitions(${target} PRIVATE COLLAPSE_ENGINE_LAMMPS)
  target_include_directories(${target} ${scope} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}
    ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/../engine ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/..
    ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/../..)
  target_include_directories(${target} SYSTEM ${scope} ${lammps_src} ${lammps_src}/GRANULAR)
  # as the LIGGGHTS styles (../style_flags.cmake)
  collapse_style_flags(${target})
endfunction()
