# shearperm_dem: in-house DEM (Hertz-Mindlin / Thornton-Randall contacts, leap-frog, periodic cell).
# Depends on core only (docs/architecture.md).
add_library(shearperm_dem
  material.cpp
  equilibrium.cpp
  packing.cpp
  restitution.cpp
  scene.cpp
  simple_shear.cpp
  shear_scene.cpp
  particles.cpp
  spatial_sort.cpp
  neighbour_list.cpp
  thread_split.cpp
  force_loop.cpp
  contact_lanes.cpp
  leap_frog.cpp
  deforming_cell.cpp
  world.cpp
  world_io.cpp)
target_include_directories(shearperm_dem PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(shearperm_dem PUBLIC shearperm_core Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE tomlplusplus::tomlplusplus)
target_compile_options(shearperm_dem PRIVATE -fno-math-errno)  # sqrt inline, no errno branch (results unchanged)
# GCC vectors wider than the baseline's registers in the lane kernels' inlined helpers: no ABI
# crosses a library boundary with them, so the note that their passing convention changed is noise.
# No contracted multiply-adds: the AVX2 and AVX-512 kernels then do the SSE2 kernel's arithmetic,
# so a run gives the same bits on any x86-64 CPU (with FMA they moved forces by up to 3e-11 of the
# largest, near the Coulomb limit where θ = ∛(1 - T/μN) amplifies round-off).
set_source_files_properties(contact_lanes.cpp PROPERTIES COMPILE_OPTIONS "-Wno-psabi;-ffp-contract=off")
