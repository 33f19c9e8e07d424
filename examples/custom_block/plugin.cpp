// The plugin: one entry point that registers the block types.
// [tutorial-plugin]
#include "blocksim/plugin.hpp"

#include "rate_limited_lag.hpp"
#include "stick_slip_mass.hpp"

BLOCKSIM_PLUGIN(registry) {
  registry.add<RateLimitedLag>();
  registry.add<StickSlipMass>();
}
// [tutorial-plugin]
