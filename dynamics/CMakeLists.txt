# One static library per room; a room links only the rooms below it (README, Layout):
# model <- sim <- control <- stability.
function(gd_room name dir)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
endfunction()

gd_room(gd_dyn_model model model/dyn_model.c model/dyn_contact.c model/dyn_freq.c
        model/dyn_actuation.c)
target_link_libraries(gd_dyn_model PUBLIC ${LAPACK_LIBRARIES} ${MATH_LIBRARY})

gd_room(gd_dyn_sim sim sim/dyn_sim.c sim/dyn_sim_modes.c sim/dyn_sim_sampler.c sim/dyn_sim_bdf.c sim/dyn_sim_erk.c
        sim/dyn_sim_sundials.c)
target_link_libraries(gd_dyn_sim PUBLIC gd_dyn_model SUNDIALS::cvodes SUNDIALS::arkode
                      SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)

gd_room(gd_dyn_control control control/dyn_natural.c control/dyn_track.c
        control/dyn_track_sampled.c)
target_link_libraries(gd_dyn_control PUBLIC gd_dyn_sim gd_runtime)

gd_room(gd_dyn_stability stability stability/dyn_monodromy.c stability/dyn_floquet.c)
target_link_libraries(gd_dyn_stability PUBLIC gd_dyn_control)

add_library(gd_dynamics INTERFACE)
target_link_libraries(gd_dynamics INTERFACE gd_dyn_stability)
