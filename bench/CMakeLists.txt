# Benchmarks (not tests): run with `make bench` or bench/run_voxel_bench.sh.
add_executable(bench_voxel bench_voxel.cpp)
find_package(TBB REQUIRED)
target_link_libraries(bench_voxel PRIVATE shearperm_voxel benchmark::benchmark TBB::tbb OpenMP::OpenMP_CXX)
add_executable(bench_lbm bench_lbm.cpp)
target_link_libraries(bench_lbm PRIVATE shearperm_lbm shearperm_voxel benchmark::benchmark OpenMP::OpenMP_CXX)

# Palabos peer of bench_lbm (bench/peers/): built only by `make bench` (not in CI's default build:
# the implementation headers take minutes to compile). Debian's libplb is built with MPI.
find_path(PALABOS_INCLUDE_DIR NAMES palabos3D.h PATH_SUFFIXES palabos)
find_library(PALABOS_LIBRARY NAMES plb)
find_library(TINYXML_LIBRARY NAMES tinyxml)
find_package(MPI COMPONENTS CXX)
if(PALABOS_INCLUDE_DIR AND PALABOS_LIBRARY AND TINYXML_LIBRARY AND MPI_CXX_FOUND)
  add_executable(palabos_perm EXCLUDE_FROM_ALL peers/palabos_perm.cpp)
  target_include_directories(palabos_perm SYSTEM PRIVATE ${PALABOS_INCLUDE_DIR})
  target_compile_definitions(palabos_perm PRIVATE PLB_MPI_PARALLEL PLB_USE_POSIX)
  target_compile_options(palabos_perm PRIVATE -w)  # third-party headers
  target_link_libraries(palabos_perm PRIVATE shearperm_lbm shearperm_voxel ${PALABOS_LIBRARY} ${TINYXML_LIBRARY} MPI::MPI_CXX)
endif()

# per-step cost of the shear phase at any size (bench/run_shear_bench.sh: default scene, paper projection)
add_executable(bench_shear bench_shear.cpp)
target_link_libraries(bench_shear PRIVATE shearperm_dem OpenMP::OpenMP_CXX)

# the contact laws' operations counted and the machine's arithmetic peak (bench/run_flops_bench.sh);
# without contraction, as the vector kernel is compiled (src/dem/CMakeLists.txt)
add_executable(bench_flops bench_flops.cpp)
target_link_libraries(bench_flops PRIVATE shearperm_dem)
set_source_files_properties(bench_flops.cpp PROPERTIES COMPILE_OPTIONS "-Wno-psabi;-ffp-contract=off;-fno-math-errno")
