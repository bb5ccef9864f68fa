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
  leap_frog.cpp
  deforming_cell.cpp
  world.cpp
  world_io.cpp)
target_include_directories(shearperm_dem PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(shearperm_dem PUBLIC shearperm_core Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE tomlplusplus::tomlplusplus)
target_compile_options(shearperm_dem PRIVATE -fno-math-errno)  # sqrt inline, no errno branch (results unchanged)
