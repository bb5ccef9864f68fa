# shearperm_python: `import shearperm` (pybind11) from Debian's python3 and from YADE, the same code as
# the command line (docs/python.md). The module is BUILD/python/shearperm.*.so; `make install` puts it
# in python3's dist-packages beside the CLI.
pybind11_add_module(shearperm_python MODULE shearperm_module.cpp)
set_target_properties(shearperm_python PROPERTIES OUTPUT_NAME shearperm LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(shearperm_python PRIVATE shearperm_voxel shearperm_lbm shearperm_upscale shearperm_core OpenMP::OpenMP_CXX)
execute_process(COMMAND ${SHEARPERM_PYTHON} -c "import sysconfig; print(sysconfig.get_path('platlib', vars={'platbase': '${CMAKE_INSTALL_PREFIX}', 'base': '${CMAKE_INSTALL_PREFIX}'}))"
                OUTPUT_VARIABLE SHEARPERM_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
install(TARGETS shearperm_python LIBRARY DESTINATION ${SHEARPERM_PYTHON_SITE})
