add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/builtin_paper.c
  COMMAND ${CMAKE_COMMAND} -DINPUT=${PROJECT_SOURCE_DIR}/configs/paper.yaml
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/builtin_paper.c -DNAME=dsg_builtin_paper_yaml
          -P ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/configs/paper.yaml ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding configs/paper.yaml")

add_library(gd_designer STATIC dsg_config.c dsg_config_schema.c dsg_config_lines.c
            dsg_config_check.c dsg_config_expand.c dsg_io.c dsg_summary.c dsg_freq.c dsg_optimise.c
            dsg_track.c dsg_outputs.c dsg_out_cycle.c dsg_out_track.c dsg_gait.c dsg_run.c
            dsg_gnuplot.c dsg_plot.c dsg_finish.c dsg_resonance.c dsg_out_resonance.c
            ${CMAKE_CURRENT_BINARY_DIR}/builtin_paper.c)
target_include_directories(gd_designer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gd_designer PUBLIC gd_ocp PkgConfig::CYAML PkgConfig::LIBYAML)

add_executable(gaitdesign main.c)
target_link_libraries(gaitdesign PRIVATE gd_designer)
