# The Python module gaitdesign: the package (gaitdesign/) and its native part _gaitdesign
# over libgaitdesign. Built when Debian's python3-dev and python3-numpy are present.
add_library(gd_python MODULE _gaitdesign.c)
set_target_properties(gd_python PROPERTIES OUTPUT_NAME _gaitdesign PREFIX ""
                      SUFFIX ".${Python3_SOABI}.so"
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/gaitdesign
                      INSTALL_RPATH "$ORIGIN/../../..")
target_link_libraries(gd_python PRIVATE gaitdesign_shared Python3::Module Python3::NumPy
                      Threads::Threads)
# The package beside the native part, in the build tree too (PYTHONPATH=build/python).
configure_file(gaitdesign/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/gaitdesign/__init__.py
               COPYONLY)
set(GD_PYTHON_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE STRING
    "Where the gaitdesign package is installed, under the prefix")
install(TARGETS gd_python LIBRARY DESTINATION ${GD_PYTHON_DIR}/gaitdesign)
install(FILES gaitdesign/__init__.py DESTINATION ${GD_PYTHON_DIR}/gaitdesign)
