// A test plugin built "for another blocksim": it reports ABI 999.
#include "blocksim/plugin.hpp"

BLOCKSIM_PLUGIN_EXPORT int blocksim_plugin_abi_v1() { return 999; }
BLOCKSIM_PLUGIN_EXPORT void blocksim_plugin_register_v1(blocksim::Registry*) {}
