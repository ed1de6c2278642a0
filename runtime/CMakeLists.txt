# The controller a robot runs: C99 and libm, nothing else of ours (SPEC 10.4). The tool
# compiles the same file, so the pipeline's sampled simulations and a robot run one code.
add_library(gd_runtime STATIC gaitctl.c)
set_target_properties(gd_runtime PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_compile_options(gd_runtime PRIVATE -pedantic)
target_include_directories(gd_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gd_runtime PUBLIC ${MATH_LIBRARY})
