# libFuzzer targets (BLOCKSIM_FUZZ=ON, clang). The library is already instrumented by the root
# CMakeLists.txt (fuzzer-no-link, ASan, UBSan); the targets also link libFuzzer's main.
# Run them with .ci/fuzz.sh.
add_executable(loader_fuzz loader_fuzz.cpp)
target_link_libraries(loader_fuzz PRIVATE blocksim blocksim_warnings)
target_compile_definitions(loader_fuzz PRIVATE BLOCKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_options(loader_fuzz PRIVATE -fsanitize=fuzzer)


add_executable(snapshot_fuzz snapshot_fuzz.cpp)
target_link_libraries(snapshot_fuzz PRIVATE blocksim blocksim_warnings)
target_compile_definitions(snapshot_fuzz PRIVATE BLOCKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_options(snapshot_fuzz PRIVATE -fsanitize=fuzzer)
