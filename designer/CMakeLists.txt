# One static library per room; a room links only the rooms below it (README, Layout):
# config <- store <- plots <- gait <- outputs <- report <- library <- cli.
function(gd_room name dir)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
endfunction()

add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/builtin_paper.c
  COMMAND ${CMAKE_COMMAND} -DINPUT=${PROJECT_SOURCE_DIR}/configs/paper.yaml
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/builtin_paper.c -DNAME=dsg_builtin_paper_yaml
          -P ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/configs/paper.yaml ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding configs/paper.yaml")

# The tool's version and git commit, for run.yaml: regenerated at every build, replaced only
# when the commit (or the tree's cleanliness) changes.
add_custom_target(
  gd_version_file
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/gd_version.c -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/gd_version.c
  COMMENT "Recording the git commit")

gd_room(gd_dsg_config config config/dsg_config.c config/dsg_config_schema.c
        config/dsg_config_lines.c config/dsg_config_words.c config/dsg_config_keys.c config/dsg_config_check.c config/dsg_config_expand.c
        config/dsg_config_design.c ${CMAKE_CURRENT_BINARY_DIR}/builtin_paper.c)
target_link_libraries(gd_dsg_config PUBLIC gd_ocp gd_dynamics PkgConfig::CYAML PkgConfig::LIBYAML)

gd_room(gd_dsg_store store store/dsg_io.c store/dsg_sink.c store/dsg_generation.c store/dsg_provenance.c
        ${CMAKE_CURRENT_BINARY_DIR}/gd_version.c)
add_dependencies(gd_dsg_store gd_version_file)
target_link_libraries(gd_dsg_store PUBLIC gd_dsg_config)

gd_room(gd_dsg_plots plots plots/dsg_gnuplot.c plots/dsg_gp_live.c)
target_link_libraries(gd_dsg_plots PUBLIC gd_dsg_config)

gd_room(gd_dsg_gait gait gait/dsg_summary.c gait/dsg_freq.c gait/dsg_optimise.c
        gait/dsg_design.c gait/dsg_track.c gait/dsg_reference.c gait/dsg_resonance.c
        gait/dsg_floquet.c gait/dsg_hint.c gait/dsg_answer.c gait/dsg_energy.c
        gait/dsg_status.c gait/dsg_job.c)
target_link_libraries(gd_dsg_gait PUBLIC gd_dsg_store gd_runtime)

gd_room(gd_dsg_outputs outputs outputs/dsg_outputs.c outputs/dsg_out_cycle.c
        outputs/dsg_out_track.c outputs/dsg_out_anim.c outputs/dsg_anim_gd.c outputs/dsg_out_resonance.c
        outputs/dsg_out_floquet.c outputs/dsg_out_ctl.c outputs/dsg_out_margins.c outputs/dsg_file_names.c
        outputs/dsg_library_outputs.c outputs/dsg_lib_common.c outputs/dsg_lib_figure1.c
        outputs/dsg_lib_sweep.c outputs/dsg_lib_resonance.c)
target_link_libraries(gd_dsg_outputs PUBLIC gd_dsg_gait gd_dsg_plots PkgConfig::GD)

gd_room(gd_dsg_report report report/dsg_plot.c report/dsg_report.c)
target_link_libraries(gd_dsg_report PUBLIC gd_dsg_outputs)

gd_room(gd_dsg_library library library/dsg_library_load.c library/dsg_gait.c library/dsg_run.c
        library/dsg_finish.c library/dsg_analyze.c library/dsg_shard.c library/dsg_merge.c
        library/dsg_publish.c)
target_link_libraries(gd_dsg_library PUBLIC gd_dsg_report)

add_library(gd_designer INTERFACE)
target_link_libraries(gd_designer INTERFACE gd_dsg_library)

# The public API (include/gaitdesign.h): its functions are the only symbols the shared
# library exports (every object is built with hidden visibility).
gd_room(gd_dsg_api api api/gd_config_api.c api/gd_run.c api/gd_results.c api/gd_tables.c)
target_include_directories(gd_dsg_api PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(gd_dsg_api PRIVATE GD_BUILDING_LIBRARY)
target_link_libraries(gd_dsg_api PUBLIC gd_dsg_library)

# libgaitdesign.so.0 and libgaitdesign.a: every room in one library.
set(gd_rooms gd_runtime gd_dyn_model gd_dyn_sim gd_dyn_control gd_dyn_stability gd_ocp
    gd_dsg_config gd_dsg_store gd_dsg_plots gd_dsg_gait gd_dsg_outputs gd_dsg_report
    gd_dsg_library gd_dsg_api)
set(gd_objects "")
foreach(room IN LISTS gd_rooms)
  list(APPEND gd_objects $<TARGET_OBJECTS:${room}>)
endforeach()
add_library(gaitdesign_shared SHARED ${gd_objects})
add_library(gaitdesign_static STATIC ${gd_objects})
foreach(lib gaitdesign_shared gaitdesign_static)
  set_target_properties(${lib} PROPERTIES OUTPUT_NAME gaitdesign LINKER_LANGUAGE CXX)
  target_include_directories(${lib} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:include>)
endforeach()
set_target_properties(gaitdesign_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
                                                   EXPORT_NAME gaitdesign)
set_target_properties(gaitdesign_static PROPERTIES EXPORT_NAME gaitdesign_static)
target_link_libraries(gaitdesign_shared PRIVATE PkgConfig::IPOPT PkgConfig::CYAML PkgConfig::LIBYAML
                      PkgConfig::GD SUNDIALS::cvodes SUNDIALS::arkode SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense ${LAPACK_LIBRARIES}
                      ${MATH_LIBRARY})
target_link_options(gaitdesign_shared PRIVATE -Wl,--no-undefined
                    -Wl,--version-script=${PROJECT_SOURCE_DIR}/cmake/gaitdesign.map)
set_target_properties(gaitdesign_shared PROPERTIES LINK_DEPENDS
                                                   ${PROJECT_SOURCE_DIR}/cmake/gaitdesign.map)

# The binary stays at build/designer/gaitdesign, where the README and the scripts call it;
# it is the API's first user and links the shared library.
add_executable(gaitdesign cli/main.c cli/dsg_cli.c)
target_link_libraries(gaitdesign PRIVATE gaitdesign_shared)
set_target_properties(gaitdesign PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
