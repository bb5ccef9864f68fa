# shearperm_lbm: D3Q19 lattice Boltzmann on binary images (knows images, not spheres; core only).
add_library(shearperm_lbm
  checkpoint.cpp
  fluid_domain.cpp
  flow_solver.cpp
  percolation.cpp
  permeability.cpp
  slab_domain.cpp
  slab_percolation.cpp
  vti_writer.cpp)
target_include_directories(shearperm_lbm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shearperm_lbm PUBLIC shearperm_core OpenMP::OpenMP_CXX)
# no fused multiply-add contraction in the update: its AVX-512, AVX2 and baseline clones then round
# alike, so k has the same bits on every x86-64 machine, whichever clone runs
set_source_files_properties(flow_solver.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")

# the MPI communicator (domain-decomposed runs under mpirun), or its one-rank stand-in without MPI
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_library(shearperm_lbm_mpi mpi_communicator.cpp)
  target_link_libraries(shearperm_lbm_mpi PUBLIC shearperm_lbm PRIVATE MPI::MPI_CXX)
  set(SHEARPERM_HAVE_MPI ON CACHE INTERNAL "shearperm_lbm_mpi talks MPI")
else()
  add_library(shearperm_lbm_mpi mpi_communicator_none.cpp)
  target_link_libraries(shearperm_lbm_mpi PUBLIC shearperm_lbm)
  set(SHEARPERM_HAVE_MPI OFF CACHE INTERNAL "shearperm_lbm_mpi talks MPI")
  message(STATUS "MPI not found: shearperm runs on one rank only (install libopenmpi-dev for mpirun)")
endif()
