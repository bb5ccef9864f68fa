# shearperm_pipeline: `shearperm reproduce`, the paper's campaign as cached stages over a shear run
# (voxel, morph, LBM, upscaling, Kozeny-Carman, headline numbers); depends on every module below it
# (docs/architecture.md). toml++ stays in campaign_settings.cpp.
add_library(shearperm_pipeline campaign_settings.cpp stage_graph.cpp stage_ledger.cpp job_queue.cpp job_farm.cpp campaign_progress.cpp campaign.cpp calibrate.cpp ensemble.cpp
  headline.cpp rev.cpp
  # one file per stage (stages/registry.cpp lists them in run order)
  stages/common.cpp stages/parameters.cpp stages/plan.cpp stages/registry.cpp stages/shear.cpp stages/band.cpp stages/voxelize.cpp
  stages/morph.cpp stages/spheres.cpp stages/perm.cpp stages/cells.cpp stages/upscale.cpp stages/kc.cpp stages/rev.cpp stages/block.cpp stages/crosschecks.cpp
  stages/specimen_grid.cpp stages/specimen_cells.cpp stages/specimen.cpp stages/calibrate.cpp stages/results.cpp stages/report.cpp)
target_include_directories(shearperm_pipeline PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
target_link_libraries(shearperm_pipeline PUBLIC shearperm_shear shearperm_upscale shearperm_foam shearperm_micro shearperm_dem shearperm_voxel shearperm_lbm shearperm_core
  OpenMP::OpenMP_CXX PRIVATE tomlplusplus::tomlplusplus)
