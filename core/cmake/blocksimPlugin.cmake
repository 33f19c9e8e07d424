# blocksim_add_plugin(name source...): a plugin library of block types, loadable by blocksim
# (diagram "plugins", `blocksim run --plugin`, `blocksim.load_plugin()`). The sources define the
# entry point with BLOCKSIM_PLUGIN(registry) { ... } from blocksim/plugin.hpp.
function(blocksim_add_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE blocksim::blocksim)
  set_target_properties(${name} PROPERTIES
    PREFIX "lib"
    CXX_STANDARD 17
    CXX_STANDARD_REQUIRED ON
    CXX_VISIBILITY_PRESET hidden      # only the entry points are exported
    VISIBILITY_INLINES_HIDDEN ON
    POSITION_INDEPENDENT_CODE ON)
endfunction()
