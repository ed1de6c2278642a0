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

add_library(gd_designer STATIC dsg_config.c dsg_config_schema.c dsg_config_lines.c
            dsg_config_check.c dsg_config_expand.c dsg_config_design.c dsg_design.c dsg_energy.c dsg_io.c dsg_summary.c dsg_freq.c dsg_analyze.c dsg_optimise.c
            dsg_track.c dsg_reference.c dsg_outputs.c dsg_out_cycle.c dsg_out_track.c dsg_out_anim.c dsg_gait.c
            dsg_run.c dsg_gnuplot.c dsg_gp_live.c dsg_plot.c dsg_report.c dsg_finish.c dsg_resonance.c
            dsg_out_resonance.c dsg_floquet.c dsg_out_floquet.c dsg_provenance.c dsg_shard.c dsg_merge.c dsg_file_names.c dsg_generation.c
            ${CMAKE_CURRENT_BINARY_DIR}/builtin_paper.c ${CMAKE_CURRENT_BINARY_DIR}/gd_version.c)
add_dependencies(gd_designer gd_version_file)
target_include_directories(gd_designer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gd_designer PUBLIC gd_ocp PkgConfig::CYAML PkgConfig::LIBYAML)

add_executable(gaitdesign main.c)
target_link_libraries(gaitdesign PRIVATE gd_designer)
