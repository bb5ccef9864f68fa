# shearperm_lbm: D3Q19 lattice Boltzmann on binary images (knows images, not spheres; core only).
add_library(shearperm_lbm
  checkpoint.cpp
  fluid_domain.cpp
  flow_solver.cpp
  percolation.cpp
  permeability.cpp
  vti_writer.cpp)
target_include_directories(shearperm_lbm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shearperm_lbm PUBLIC shearperm_core OpenMP::OpenMP_CXX)
# no fused multiply-add contraction in the update: its AVX-512, AVX2 and baseline clones then round
# alike, so k has the same bits on every x86-64 machine, whichever clone runs
set_source_files_properties(flow_solver.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
