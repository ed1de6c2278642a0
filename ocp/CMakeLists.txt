add_library(gd_ocp STATIC ocp_solve.c)
target_include_directories(gd_ocp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gd_ocp PUBLIC gd_dynamics PkgConfig::IPOPT)
