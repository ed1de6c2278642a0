add_executable(gd_bench EXCLUDE_FROM_ALL bench.c bench_runtime.c bench_run.c)
target_link_libraries(gd_bench PRIVATE gd_designer)
target_compile_definitions(gd_bench PRIVATE GD_GAITDESIGN="$<TARGET_FILE:gaitdesign>")
add_dependencies(gd_bench gaitdesign)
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
gd_test(test_energy)
add_test(NAME cli_contract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:gaitdesign>)
add_test(NAME cli_help COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/help_test.sh $<TARGET_FILE:gaitdesign>
                          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
gd_test(test_ocp)
gd_test(test_optimise)
gd_test(test_status)
gd_test(test_sim)
gd_test(test_track)
gd_test(test_pipeline)
gd_test(test_sweep)
gd_test(test_provenance)
gd_test(test_resonance)
gd_test(test_design)
add_test(NAME design_config COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/design_config_test.sh
                               $<TARGET_FILE:gaitdesign>)
gd_test(test_floquet)
gd_test(test_reference)
gd_test(test_runtime)
gd_test(test_sampled)
target_sources(test_runtime PRIVATE solved_walk.c)
target_sources(test_sampled PRIVATE solved_walk.c)
find_package(Threads REQUIRED)
target_link_libraries(test_runtime PRIVATE Threads::Threads)
# The runtime as a robot's build takes it: C99 alone, the exported headers, software in the
# loop on its own integrator.
add_test(NAME runtime_sil COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runtime_test.sh
                                  $<TARGET_FILE:gaitdesign> ${PROJECT_SOURCE_DIR})
gd_test(test_readme)
add_test(NAME readme_example COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.sh $<TARGET_FILE:gaitdesign>
                                ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_readme PRIVATE GD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Every seed and every input the fuzzer ever crashed on loads or fails cleanly.
gd_test(test_corpus)
target_compile_definitions(test_corpus PRIVATE GD_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz")

if(GD_FUZZ)
  add_executable(fuzz_config fuzz/fuzz_config.c)
  target_link_libraries(fuzz_config PRIVATE gd_designer)
  target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)
  add_executable(fuzz_shard_part fuzz/fuzz_shard_part.c)
  target_link_libraries(fuzz_shard_part PRIVATE gd_designer)
  target_link_options(fuzz_shard_part PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_shard_part PRIVATE GD_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz")
endif()

# valgrind memcheck of a whole run (label valgrind; not in the sanitizer build, and only
# where valgrind is installed: `ctest -LE valgrind` skips it).
find_program(VALGRIND_PROGRAM valgrind)
if(VALGRIND_PROGRAM AND NOT GD_SANITIZE AND NOT GD_FUZZ)
  add_test(NAME valgrind_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/valgrind_test.sh
                                     $<TARGET_FILE:gaitdesign> ${CMAKE_CURRENT_SOURCE_DIR}/valgrind.supp)
  set_tests_properties(valgrind_run PROPERTIES LABELS valgrind TIMEOUT 600)
  # The API's stop mid-run frees everything it held.
  add_test(NAME valgrind_api_stop
           COMMAND ${VALGRIND_PROGRAM} --quiet --error-exitcode=99 --leak-check=full
                   --errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect
                   --suppressions=${CMAKE_CURRENT_SOURCE_DIR}/valgrind.supp $<TARGET_FILE:test_api>)
  set_tests_properties(valgrind_api_stop PROPERTIES LABELS valgrind TIMEOUT 600
                       ENVIRONMENT GD_TEST_FILTER=test_stop_mid_run_returns_stopped)
endif()
add_test(NAME reliability COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability_test.sh $<TARGET_FILE:gaitdesign>)
# Faults of the file system and of signals (kill -9, full disks, locks): label faults, run
# in the Release pass; the sanitizer pass (`ctest -LE "valgrind|faults"`) has the rest.
set_tests_properties(reliability PROPERTIES LABELS faults)
# Trust boundaries (issue 21): planted links, forged shard parts, foreign names in DIR.
add_test(NAME security COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh $<TARGET_FILE:gaitdesign>)
set_tests_properties(security PROPERTIES LABELS faults)
add_test(NAME failure_paths COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/failure_test.sh $<TARGET_FILE:gaitdesign>)
add_test(NAME failure_hints COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hint_test.sh $<TARGET_FILE:gaitdesign>)
add_test(NAME plots_honest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plots_test.sh $<TARGET_FILE:gaitdesign>)

# Shards and their merge (SPEC 9.6) against one run of the same library.
add_test(NAME shards_merge COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shard_test.sh $<TARGET_FILE:gaitdesign>
                                   ${CMAKE_CURRENT_SOURCE_DIR}/scale/shards.yaml)
set_tests_properties(shards_merge PROPERTIES TIMEOUT 300)

# The 40-gait library once with --jobs 2: the reference of the scheduler tests (not in the
# sanitizer build: the shard test covers the same code there).
if(NOT GD_SANITIZE AND NOT GD_FUZZ)
add_test(NAME scale_reference
         COMMAND gaitdesign run ${CMAKE_CURRENT_SOURCE_DIR}/scale/sweep40.yaml
                 --out ${CMAKE_CURRENT_BINARY_DIR}/scale_reference --jobs 2 --quiet)
set_tests_properties(scale_reference PROPERTIES FIXTURES_SETUP scale_ref TIMEOUT 300)
foreach(sched slurm parallel)
  add_test(NAME scheduler_${sched}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${sched}_test.sh $<TARGET_FILE:gaitdesign>
                   ${CMAKE_CURRENT_SOURCE_DIR}/scale/sweep40.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/scale_reference ${PROJECT_SOURCE_DIR}/cluster)
  set_tests_properties(scheduler_${sched} PROPERTIES FIXTURES_REQUIRED scale_ref
                       SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()
endif()

# The report page in a real headless chromium and the animations (needs gnuplot; the
# browser parts skip, saying so, when chromium is not installed).
add_executable(test_report test_report.c)
target_include_directories(test_report PRIVATE ${CMOCKA_INCLUDE_DIR})
target_link_libraries(test_report PRIVATE gd_designer ${CMOCKA_LIBRARY})
target_compile_definitions(test_report PRIVATE GD_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/report_test"
                                               GD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME test_report COMMAND test_report $<TARGET_FILE:gaitdesign>)
# Label presentation: what it checks is the page and the GIF files (libgd) it shows; the C code
# behind them runs in the sanitizer pass in cli_contract, test_pipeline and the unit tests.
set_tests_properties(test_report PROPERTIES TIMEOUT 600 LABELS presentation)

# ctest -j starts the tests in decreasing COST where it has no timings of its own yet (a
# fresh clone): the long ones first, so that the short ones fill the other cores at the
# end instead of a long one running alone. Rough seconds on a 2-core machine.
foreach(t_cost reliability:220 valgrind_run:170 test_report:70 security:40 test_floquet:20 shards_merge:25
        failure_paths:25 test_ocp:16 test_pipeline:12 cli_contract:8)
  string(REPLACE ":" ";" t_cost ${t_cost})
  list(GET t_cost 0 t)
  list(GET t_cost 1 cost)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES COST ${cost})
  endif()
endforeach()

# The layout's dependency rules (README, Layout) against every #include and object file.
add_test(NAME layout_rules COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout_test.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(layout_rules PROPERTIES LABELS layout)

# The public API through the shared library alone (include/gaitdesign.h).
add_executable(test_api test_api.c)
target_include_directories(test_api PRIVATE ${CMOCKA_INCLUDE_DIR})
target_link_libraries(test_api PRIVATE gaitdesign_shared ${CMOCKA_LIBRARY} Threads::Threads)
target_compile_definitions(test_api PRIVATE GD_GAITDESIGN="$<TARGET_FILE:gaitdesign>")
add_test(NAME test_api COMMAND test_api)
# The installed tree and two programs built against it alone (pkg-config, find_package).
add_test(NAME install_consumers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
                                        ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(install_consumers PROPERTIES LABELS install)
