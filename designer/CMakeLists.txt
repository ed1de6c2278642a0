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

gd_room(gd_dsg_store store store/dsg_io.c store/dsg_generation.c store/dsg_provenance.c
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
        outputs/dsg_out_floquet.c outputs/dsg_out_ctl.c outputs/dsg_out_margins.c outputs/dsg_file_names.c)
target_link_libraries(gd_dsg_outputs PUBLIC gd_dsg_gait gd_dsg_plots PkgConfig::GD)

gd_room(gd_dsg_report report report/dsg_plot.c report/dsg_report.c)
target_link_libraries(gd_dsg_report PUBLIC gd_dsg_outputs)

gd_room(gd_dsg_library library library/dsg_library_load.c library/dsg_gait.c library/dsg_run.c
        library/dsg_finish.c library/dsg_analyze.c library/dsg_shard.c library/dsg_merge.c)
target_link_libraries(gd_dsg_library PUBLIC gd_dsg_report)

add_library(gd_designer INTERFACE)
target_link_libraries(gd_designer INTERFACE gd_dsg_library)

# The binary stays at build/designer/gaitdesign, where the README and the scripts call it.
add_executable(gaitdesign cli/main.c cli/dsg_cli.c)
target_link_libraries(gaitdesign PRIVATE gd_designer)
install(TARGETS gaitdesign RUNTIME DESTINATION bin)
install(FILES ${PROJECT_SOURCE_DIR}/man/gaitdesign.1 DESTINATION share/man/man1)
