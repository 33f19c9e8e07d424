#include "blocksim/plugin.hpp"

#include <dlfcn.h>

#include <climits>
#include <cstdlib>
#include <mutex>
#include <set>

#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"

namespace blocksim {
namespace {

std::mutex mutex;
std::set<std::string> loaded;  // canonical paths

}  // namespace

bool plugin_loaded(const std::string& path) {
  char resolved[PATH_MAX];
  if (path.find('\0') != std::string::npos || !realpath(path.c_str(), resolved)) return false;
  const std::lock_guard<std::mutex> lock(mutex);
  return loaded.count(resolved) != 0;
}

void load_plugin(const std::string& path) {
  const std::lock_guard<std::mutex> lock(mutex);
  if (path.find('\0') != std::string::npos)
    throw Error("plugin path contains a NUL byte", "check the path string");
  char resolved[PATH_MAX];
  if (!realpath(path.c_str(), resolved))
    throw Error("plugin \"" + path + "\": no such file",
                "check the path (in a diagram it is relative to the diagram file)");
  const std::string key = resolved;
  if (loaded.count(key)) return;
  if (const std::string why = regular_file_problem(key); !why.empty())
    throw Error("plugin \"" + excerpt(path, 200) + "\": " + why, "a plugin is a shared library");
  // RTLD_GLOBAL is not needed: the plugin links against libblocksim, which is already loaded.
  void* handle = dlopen(key.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw Error("plugin \"" + path + "\": cannot be loaded: " + (why ? why : "unknown error"),
                "is it a shared library built for this machine?");
  }
  using AbiFn = int (*)();
  using RegisterFn = void (*)(Registry*);
  auto abi = reinterpret_cast<AbiFn>(dlsym(handle, "blocksim_plugin_abi_v1"));
  auto reg = reinterpret_cast<RegisterFn>(dlsym(handle, "blocksim_plugin_register_v1"));
  if (!abi || !reg)
    throw Error("plugin \"" + path + "\": no blocksim entry point (blocksim_plugin_register_v1)",
                "define it with BLOCKSIM_PLUGIN(registry) { ... } from blocksim/plugin.hpp");
  if (abi() != BLOCKSIM_PLUGIN_ABI)
    throw Error("plugin \"" + path + "\": built for blocksim plugin ABI " + std::to_string(abi()) +
                    ", this blocksim has ABI " + std::to_string(BLOCKSIM_PLUGIN_ABI),
                "rebuild the plugin against this blocksim");
  // Register into a scratch registry first, so a clash leaves the default registry unchanged.
  Registry scratch;
  reg(&scratch);
  Registry& target = default_registry();
  for (const auto& name : scratch.names())
    if (target.contains(name))
      throw Error("plugin \"" + path + "\": block type \"" + name + "\" is already registered",
                  "rename the plugin's block type");
  for (const auto& name : scratch.names()) target.add(scratch.get(name));
  loaded.insert(key);  // never dlclose: the blocks' code lives in the library
}

}  // namespace blocksim
