# Benchmarks (not tests): run with `make bench` or bench/run_voxel_bench.sh.
add_executable(bench_voxel bench_voxel.cpp)
find_package(TBB REQUIRED)
target_link_libraries(bench_voxel PRIVATE shearperm_voxel benchmark::benchmark TBB::tbb OpenMP::OpenMP_CXX)
add_executable(bench_lbm bench_lbm.cpp)
target_link_libraries(bench_lbm PRIVATE shearperm_lbm shearperm_voxel benchmark::benchmark OpenMP::OpenMP_CXX)
