set(SHEARPERM_CODE_HASHES_CPP ${CMAKE_CURRENT_BINARY_DIR}/code_hashes.cpp)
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
  paper.cpp
  statistics.cpp
  ${SHEARPERM_CODE_HASHES_CPP})
target_include_directories(shearperm_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(shearperm_core PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json PRIVATE OpenMP::OpenMP_CXX)

# The build-time hashes of every code unit's sources (code_version.hpp): regenerated whenever a
# source file changes (the glob is redone when files are added or removed).
file(GLOB_RECURSE SHEARPERM_HASHED_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/*.cpp ${PROJECT_SOURCE_DIR}/src/*.hpp
  ${PROJECT_SOURCE_DIR}/voxel/*.cpp ${PROJECT_SOURCE_DIR}/voxel/*.hpp
  ${PROJECT_SOURCE_DIR}/lbm/*.cpp ${PROJECT_SOURCE_DIR}/lbm/*.hpp
  ${PROJECT_SOURCE_DIR}/openfoam_case/*
  ${PROJECT_SOURCE_DIR}/report/*.py)
list(FILTER SHEARPERM_HASHED_SOURCES EXCLUDE REGEX "/(CMakeLists\\.txt|__pycache__/.*)$")
list(SORT SHEARPERM_HASHED_SOURCES)
string(REPLACE ";" "\n" SHEARPERM_HASHED_LIST "${SHEARPERM_HASHED_SOURCES}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/hashed_sources.txt.in "${SHEARPERM_HASHED_LIST}\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/hashed_sources.txt.in ${CMAKE_CURRENT_BINARY_DIR}/hashed_sources.txt COPYONLY)
add_custom_command(OUTPUT ${SHEARPERM_CODE_HASHES_CPP}
  COMMAND ${CMAKE_COMMAND} -DLIST=${CMAKE_CURRENT_BINARY_DIR}/hashed_sources.txt -DROOT=${PROJECT_SOURCE_DIR}
          -DOUT=${SHEARPERM_CODE_HASHES_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/code_hashes.cmake
  DEPENDS ${SHEARPERM_HASHED_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/code_hashes.cmake ${CMAKE_CURRENT_BINARY_DIR}/hashed_sources.txt
  COMMENT "hashing the sources of each code unit" VERBATIM)
