// The plugin: one entry point that registers the block type.
// [tutorial-plugin]
#include "blocksim/plugin.hpp"

#include "rate_limited_lag.hpp"

BLOCKSIM_PLUGIN(registry) { registry.add<RateLimitedLag>(); }
// [tutorial-plugin]
