# `cmake --install build --prefix P`: the command, the libraries, the headers, the man page,
# pkg-config's gaitdesign.pc and the CMake package gaitdesign (target gaitdesign::gaitdesign).
include(CMakePackageConfigHelpers)

install(TARGETS gaitdesign RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS gaitdesign_shared EXPORT gaitdesignTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS gaitdesign_static ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${PROJECT_SOURCE_DIR}/include/gaitdesign.h ${PROJECT_SOURCE_DIR}/runtime/gaitctl.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The controller a robot compiles into its own firmware (C99, libm only).
install(FILES ${PROJECT_SOURCE_DIR}/runtime/gaitctl.c
        DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitdesign/runtime)
install(FILES ${PROJECT_SOURCE_DIR}/man/gaitdesign.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# Paths relative to the file itself: the prefix is chosen at install time (and the
# library directory may be lib/<multiarch>).
file(RELATIVE_PATH gd_pc_up "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" gd_pc_up "${gd_pc_up}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/gaitdesign.pc.in ${PROJECT_BINARY_DIR}/gaitdesign.pc
               @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/gaitdesign.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

install(EXPORT gaitdesignTargets NAMESPACE gaitdesign::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gaitdesign)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gaitdesignConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/gaitdesignConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gaitdesign)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gaitdesignConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gaitdesignConfig.cmake
              ${PROJECT_BINARY_DIR}/gaitdesignConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gaitdesign)
