# Benchmarks print times and ratios; they are never timed assertions in tests. Each also runs
# its hand-written program with the engine's SUNDIALS kernels (core/src/sundials_kernels.hpp,
# exported by libblocksim), to show the engine's own overhead apart from theirs.
include_directories(${PROJECT_SOURCE_DIR}/core/src)
add_executable(bench_dc_motor dc_motor_bench.cpp handwritten_dc_motor.cpp)
target_link_libraries(bench_dc_motor PRIVATE blocksim SUNDIALS::cvode SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense blocksim_warnings)
target_include_directories(bench_dc_motor PRIVATE ${PROJECT_SOURCE_DIR}/examples)

if(TARGET test_good_plugin)  # the plugin side of the comparison comes from tests/plugins
  add_executable(bench_custom_block custom_block_bench.cpp)
  target_link_libraries(bench_custom_block PRIVATE blocksim blocksim_warnings)
  add_dependencies(bench_custom_block test_good_plugin)
  target_compile_definitions(bench_custom_block PRIVATE TEST_GOOD_PLUGIN="$<TARGET_FILE:test_good_plugin>")
endif()

# B3: the ensemble against the same runs written directly on CVODE (serial and 2 threads).
add_executable(bench_ensemble ensemble_bench.cpp handwritten_dc_motor.cpp)
target_link_libraries(bench_ensemble PRIVATE blocksim blocksim_ensemble SUNDIALS::cvode
                      SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
                      blocksim_warnings)
target_compile_definitions(bench_ensemble PRIVATE BLOCKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Large diagrams: a chain of N lags against hand-written CVODE with a band solver.
add_executable(bench_lag_chain lag_chain_bench.cpp)
target_link_libraries(bench_lag_chain PRIVATE blocksim SUNDIALS::cvode SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband blocksim_warnings)

# Many loops in one model: 200 DC-motor PI loops against hand-written band and KLU CVODE.
add_executable(bench_loops loops_bench.cpp)
target_link_libraries(bench_loops PRIVATE blocksim SUNDIALS::cvode SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband SUNDIALS::sunmatrixsparse
                      SUNDIALS::sunlinsolklu blocksim_warnings)

# Events at scale: M relay loops (N = 2M zero crossings) against hand-written CVODE root finding.
add_executable(bench_events events_bench.cpp)
target_link_libraries(bench_events PRIVATE blocksim SUNDIALS::cvode SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband blocksim_warnings)
