# shearperm_pipeline: `shearperm reproduce`, the paper's campaign as cached stages over a shear run
# (voxel, morph, LBM, upscaling, Kozeny-Carman, headline numbers); depends on every module below it
# (docs/architecture.md). toml++ stays in campaign_settings.cpp.
add_library(shearperm_pipeline campaign_settings.cpp stage_ledger.cpp job_queue.cpp campaign_progress.cpp campaign.cpp calibrate.cpp headline.cpp rev.cpp)
target_include_directories(shearperm_pipeline PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
target_link_libraries(shearperm_pipeline PUBLIC shearperm_shear shearperm_upscale shearperm_foam shearperm_micro shearperm_dem shearperm_voxel shearperm_lbm shearperm_core
  OpenMP::OpenMP_CXX PRIVATE tomlplusplus::tomlplusplus)
