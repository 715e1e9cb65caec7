# SPDX-License-Identifier: GPL-2.0-or-later
# How the DEM styles' loops are compiled, written once for the LIGGGHTS
# styles (CMakeLists.txt here), the LAMMPS styles and plugin
# (lammps/styles.cmake) and the tests that run those loops themselves
# (tests/dem: the pair traversals, the wall's near list):
# - -march=native (COLLAPSE_NATIVE): the pair loop is most of a run's time;
#   built for this machine's CPU it runs faster (paper a = 2 column:
#   123-126 -> 139-155 steps/s with FMA contraction);
# - -ffp-contract=off: no fused multiply-add placed by the compiler, so
#   that the loop with the energy tallies and the loop without them compute
#   the same forces to the bit (dem.switches asserts that the tallies change
#   no trajectory; with contraction they differed by 7e-5 m);
# - -fno-math-errno: a square root needs no errno check (every one the
#   styles take is of a sum of squares, >= 0; the values are the same), so
#   that the pair loop's batch of contacts is computed in vector lanes
#   (contact/pair_loop.hpp, contact_lanes; with the check GCC keeps the
#   loop scalar);
# - -fno-trapping-math: the project traps no floating-point exception, so
#   the law's branches may be computed on both sides and selected; without
#   AVX-512's masks (AVX2, SSE2) GCC vectorises the batch only so (the same
#   values).
function(collapse_style_flags target)
  if(COLLAPSE_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
  target_compile_options(${target} PRIVATE -ffp-contract=off -fno-math-errno -fno-trapping-math)
endfunction()
