// Plugins: shared libraries that add block types, loaded at run time from a diagram's
// "plugins" list, `blocksim run --plugin`, or `blocksim.load_plugin()` in Python. Loading one
// runs its code: a diagram's list is loaded only with the user's consent (PluginPolicy in
// diagram_file.hpp); see "Security" in docs/diagram-format.md.
//
// A plugin defines one versioned entry point (use the macro, or blocksim_add_plugin() in CMake):
//
//   BLOCKSIM_PLUGIN(registry) {
//     registry.add<RateLimitedLag>();
//   }
//
// The loader checks the plugin's ABI version against its own and refuses a mismatch. Plugins
// are never unloaded: their blocks' code and vtables live in the library.
#pragma once

#include <string>

#include "blocksim/registry.hpp"

// Bumped whenever Block, Context, Registry or the parameter tables change layout or virtuals.
// 2: Block gained the partials' declarations, linear(), the time-event flag and the element
// count after 1 (which nothing bumped then: a plugin built against 1 would have been accepted).
// 3: ParamCheck::automatic, Block's declared files, Work::finish(), Frame::options.
// 4: Block's step-hook flag for its own outputs (request_step_hook(reads_outputs)).
#define BLOCKSIM_PLUGIN_ABI 4

#define BLOCKSIM_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

// Defines the entry points: `blocksim_plugin_abi_v1()` reports the ABI the plugin was built
// against and `blocksim_plugin_register_v1(Registry&)` adds its block types.
#define BLOCKSIM_PLUGIN(registry_name)                                                    \
  BLOCKSIM_PLUGIN_EXPORT int blocksim_plugin_abi_v1() { return BLOCKSIM_PLUGIN_ABI; }     \
  static void blocksim_plugin_body(blocksim::Registry& registry_name);                    \
  BLOCKSIM_PLUGIN_EXPORT void blocksim_plugin_register_v1(blocksim::Registry* registry) { \
    blocksim_plugin_body(*registry);                                                      \
  }                                                                                       \
  static void blocksim_plugin_body(blocksim::Registry& registry_name)

namespace blocksim {

// Loads `path` into the default registry (once per library; later calls return at once).
// Throws Error for a missing file, a library without the entry points, an ABI mismatch, or a
// block type that clashes with one already registered.
void load_plugin(const std::string& path);
// True when `path` names a library load_plugin() has loaded (compared as canonical paths).
bool plugin_loaded(const std::string& path);

}  // namespace blocksim
