# ocp_ipopt_reopt.cpp, the one C++ file: Ipopt's C++ application (ocp_reopt_impl.h).
add_library(gd_ocp STATIC ocp_clock.c ocp_mumps_lock.c ocp_solve.c ocp_problem.c ocp_layout.c ocp_ipopt.c
            ocp_hermite_simpson.c ocp_trapezoidal.c ocp_resolve.c ocp_ipopt_reopt.cpp)
target_include_directories(gd_ocp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(gd_ocp PUBLIC gd_dyn_model PkgConfig::IPOPT Threads::Threads)
