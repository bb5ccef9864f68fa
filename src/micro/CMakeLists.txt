# shearperm_micro: homogenization of DEM states (stress Eq. 3, porosity profiles, ...); depends on
# core only, so it reads any snapshot, not just a live World (docs/architecture.md).
add_library(shearperm_micro slab_porosity.cpp fabric.cpp profiles.cpp shear_band.cpp sample_stress.cpp band_analysis.cpp)
target_include_directories(shearperm_micro PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(shearperm_micro PUBLIC shearperm_core Eigen3::Eigen)
