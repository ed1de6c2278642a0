add_executable(gd_bench EXCLUDE_FROM_ALL bench.c)
target_link_libraries(gd_bench PRIVATE gd_designer)
add_custom_target(bench COMMAND gd_bench DEPENDS gd_bench USES_TERMINAL
                  COMMENT "Benchmark: optimiser (nominal walking and jogging)")

function(gd_test name)
  add_executable(${name} ${name}.c)
  target_include_directories(${name} PRIVATE ${CMOCKA_INCLUDE_DIR})
  target_link_libraries(${name} PRIVATE gd_designer ${CMOCKA_LIBRARY})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

gd_test(test_dynamics)
gd_test(test_config)
add_test(NAME cli_contract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:gaitdesign>)
gd_test(test_ocp)
gd_test(test_sim)
gd_test(test_track)
gd_test(test_pipeline)
