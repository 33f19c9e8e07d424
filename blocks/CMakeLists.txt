# The built-in block library, compiled into libblocksim (see core/CMakeLists.txt):
# one header (blocks/include/blocksim/blocks/) and one source (blocks/src/) per block.
file(GLOB BLOCKSIM_BLOCK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
target_sources(blocksim PRIVATE ${BLOCKSIM_BLOCK_SOURCES})
