# Benchmark programs: they print figures and are never run as timed tests.
add_executable(bench_case_loader case_loader.cpp)
target_link_libraries(bench_case_loader PRIVATE freeflight::config yaml-cpp benchmark::benchmark)
target_compile_definitions(bench_case_loader PRIVATE FREEFLIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_case_loader PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(bench_flow_throughput flow_throughput.cpp)
target_link_libraries(bench_flow_throughput PRIVATE freeflight::flow freeflight::parallel)
set_target_properties(bench_flow_throughput PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The shipped fly's flow step (issue: converged sub-iterations, seconds per step, memory per point).
add_executable(bench_fly_step fly_step.cpp)
target_link_libraries(bench_fly_step PRIVATE freeflight::app)
target_compile_definitions(bench_fly_step PRIVATE FREEFLIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_fly_step PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
