add_library(shearperm_core
  error.cpp
  parse.cpp
  atomic_file.cpp
  neighbor_pairs.cpp
  grain_size.cpp
  csv_table.cpp
  contact_stress.cpp
  memory.cpp
  binary_io.cpp
  progress.cpp
  paper.cpp)
target_include_directories(shearperm_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(shearperm_core PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json PRIVATE OpenMP::OpenMP_CXX)
