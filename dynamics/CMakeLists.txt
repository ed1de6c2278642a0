add_library(gd_dynamics STATIC dyn_model.c dyn_contact.c dyn_freq.c dyn_sim.c dyn_sim_modes.c
            dyn_sim_bdf.c dyn_sim_erk.c dyn_sim_sundials.c dyn_natural.c dyn_track.c dyn_monodromy.c
            dyn_floquet.c dyn_actuation.c)
target_include_directories(gd_dynamics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gd_dynamics PUBLIC SUNDIALS::cvodes SUNDIALS::arkode SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense ${LAPACK_LIBRARIES}
                      ${MATH_LIBRARY})
