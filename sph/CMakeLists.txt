# SPDX-License-Identifier: GPL-2.0-or-later
# The standalone SPH solver: library sph_core (used by the tests) and the
# executable `sph`.
add_library(sph_core STATIC solver.cpp neighbour_search.cpp pair_loop.cpp integrator_predictor_corrector.cpp run.cpp)
target_include_directories(sph_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sph_core PUBLIC collapse_common OpenMP::OpenMP_CXX Eigen3::Eigen)
target_compile_options(sph_core PRIVATE -O3 -march=native)

add_executable(sph main.cpp)
target_link_libraries(sph PRIVATE sph_core)

add_executable(sph_bench bench_main.cpp)
target_link_libraries(sph_bench PRIVATE sph_core)
# The pair loop is written over small arrays (stress sums, forces, velocity
# gradients); packing them into vector registers costs more shuffles than it
# saves (measured: 15-25 % slower on the a = 2.0 column), so pair_loop.cpp,
# which composes the pair functions into that loop, is compiled without SLP
# vectorization. So is solver.cpp, which held the loop before: its boundary
# refresh evaluates the artificial stress of the mirrors, and vectorized code
# contracts multiply-adds into FMAs (-march=native) differently, which
# changed the results of a cohesive case in the last bits; and
# neighbour_search.cpp, whose distance tests came from solver.cpp.
set_source_files_properties(pair_loop.cpp solver.cpp neighbour_search.cpp PROPERTIES COMPILE_OPTIONS -fno-tree-slp-vectorize)
# The material and wall pair loops are vectorised across neighbours instead
# (material_interaction_Bui2008.hpp, `omp simd`): sqrt without errno (a
# correctly rounded sqrt either way; with errno, a call for negative input
# is a branch that stops the vectoriser), and no trapping math (the project
# traps no floating-point exception; the same bits, 2 % fewer seconds a step
# on the paper a = 2.0 column).
set_property(SOURCE pair_loop.cpp APPEND PROPERTY COMPILE_OPTIONS -fno-math-errno -fno-trapping-math)
# The same two for the integrator, whose particle updates run in vector
# lanes (integrator_predictor_corrector.cpp, update_block): GCC if-converts
# the branches of the return mapping and the safety nets into selects only
# when no operation may trap.
set_property(SOURCE integrator_predictor_corrector.cpp APPEND PROPERTY COMPILE_OPTIONS -fno-math-errno -fno-trapping-math)
