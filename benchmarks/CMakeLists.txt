# Benchmarks print times and ratios; they are never timed assertions in tests.
add_executable(bench_dc_motor dc_motor_bench.cpp handwritten_dc_motor.cpp)
target_link_libraries(bench_dc_motor PRIVATE blocksim SUNDIALS::cvode SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense blocksim_warnings)
target_include_directories(bench_dc_motor PRIVATE ${PROJECT_SOURCE_DIR}/examples)
