// A test plugin whose block type name clashes with the built-in Gain.
#include "blocksim/blocks/gain.hpp"
#include "blocksim/plugin.hpp"

BLOCKSIM_PLUGIN(registry) { registry.add<blocksim::Gain>(); }
