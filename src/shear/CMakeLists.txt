# shearperm_shear: the simple shear experiment as library phases (compact -> settle -> shear ->
# analyse) and the `dem` scene run, one time loop with observers, the run directory's layout and
# the checkpoints. Depends on dem, micro, voxel (particle files) and core; never on pipeline or
# app (docs/architecture.md).
add_library(shearperm_shear
  run_dir.cpp
  checkpoint.cpp
  time_loop.cpp
  grains_io.cpp
  scene_record.cpp
  history.cpp
  snapshot.cpp
  compact.cpp
  profile_recorder.cpp
  shear_phase.cpp
  analyse.cpp
  experiment.cpp
  dem_run.cpp)
target_include_directories(shearperm_shear PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
target_link_libraries(shearperm_shear PUBLIC shearperm_dem shearperm_micro shearperm_voxel shearperm_core OpenMP::OpenMP_CXX)
