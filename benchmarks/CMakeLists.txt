# Benchmarks print times and ratios; they are never timed assertions in tests. Each measures the
# engine by a hand-written program (handwritten.hpp) linked to the same SUNDIALS as the engine,
# and prints that program's time on Debian's libsundials too (handwritten_debian).
find_package(Threads REQUIRED)
set(HANDWRITTEN_SOURCES handwritten_common.cpp handwritten_dc_motor.cpp handwritten_lag_chain.cpp
    handwritten_loops.cpp handwritten_relays.cpp)
add_library(bench_handwritten STATIC ${HANDWRITTEN_SOURCES})
target_link_libraries(bench_handwritten
  PUBLIC SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
         SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband SUNDIALS::sunmatrixsparse
         SUNDIALS::sunlinsolklu Threads::Threads
  PRIVATE blocksim_warnings)

# The same programs on Debian's libsundials (libsundials-dev: shared libraries under /usr).
set(DEBIAN_SUNDIALS_LIBRARIES)
foreach(c cvode nvecserial sunmatrixdense sunlinsoldense sunmatrixband sunlinsolband
        sunmatrixsparse sunlinsolklu)
  find_library(DEBIAN_SUNDIALS_${c} sundials_${c} PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
               NO_DEFAULT_PATH)
  list(APPEND DEBIAN_SUNDIALS_LIBRARIES ${DEBIAN_SUNDIALS_${c}})
endforeach()
find_path(DEBIAN_SUNDIALS_INCLUDE cvode/cvode.h PATHS /usr/include NO_DEFAULT_PATH)
set(BENCH_DEBIAN_DEFINITION)
if(DEBIAN_SUNDIALS_INCLUDE AND NOT DEBIAN_SUNDIALS_LIBRARIES MATCHES "NOTFOUND")
  add_executable(handwritten_debian handwritten_main.cpp ${HANDWRITTEN_SOURCES})
  target_include_directories(handwritten_debian PRIVATE /usr/include/suitesparse)
  target_link_libraries(handwritten_debian PRIVATE ${DEBIAN_SUNDIALS_LIBRARIES} Threads::Threads
                        blocksim_warnings)
  set(BENCH_DEBIAN_DEFINITION HANDWRITTEN_DEBIAN="$<TARGET_FILE:handwritten_debian>")
else()
  message(STATUS "benchmarks: no Debian libsundials-dev, so no times on Debian's SUNDIALS")
endif()

function(blocksim_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE blocksim bench_handwritten blocksim_warnings)
  target_compile_definitions(${name} PRIVATE ${BENCH_DEBIAN_DEFINITION}
                             BLOCKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET handwritten_debian)
    add_dependencies(${name} handwritten_debian)
  endif()
endfunction()

# B1: the paper's DC-motor PI loop, one run.
blocksim_benchmark(bench_dc_motor dc_motor_bench.cpp)
target_include_directories(bench_dc_motor PRIVATE ${PROJECT_SOURCE_DIR}/examples)
# B3: the ensemble of 1000 runs of the same loop (serial and 2 threads).
blocksim_benchmark(bench_ensemble ensemble_bench.cpp)
target_link_libraries(bench_ensemble PRIVATE blocksim_ensemble)
# Large diagrams: a chain of N lags (band solver).
blocksim_benchmark(bench_lag_chain lag_chain_bench.cpp)
# Many loops in one model: 200 DC-motor PI loops (band and KLU).
blocksim_benchmark(bench_loops loops_bench.cpp)
# Events at scale: M relay loops, N = 2M zero crossings.
blocksim_benchmark(bench_events events_bench.cpp)

if(TARGET test_good_plugin)  # the plugin side of the comparison comes from tests/plugins
  add_executable(bench_custom_block custom_block_bench.cpp)
  target_link_libraries(bench_custom_block PRIVATE blocksim blocksim_warnings)
  add_dependencies(bench_custom_block test_good_plugin)
  target_compile_definitions(bench_custom_block PRIVATE TEST_GOOD_PLUGIN="$<TARGET_FILE:test_good_plugin>")
endif()
