// libFuzzer target for the diagram loader (docs/diagram-format.md): the bytes are parsed by
// parse_json_text(), loaded by load_diagram_json() (which builds the Diagram and compiles a Model
// to check it), saved and reloaded, and simulated on a small budget.
//
// A blocksim::Error anywhere is a correct answer. Everything else is a bug the fuzzer stops on:
// a crash, a sanitizer report, a hang (-timeout), a leak, std::bad_alloc or any other exception
// (reported here, then abort()), and a saved diagram that does not load again.
//
// Relative "file" subsystems resolve from $BLOCKSIM_FUZZ_BASE_DIR (.ci/fuzz.sh points it at a
// scratch copy of diagrams/), else from the source tree's diagrams/. The loader only reads; it
// must survive any path ("/dev/zero", a FIFO, a directory, "../../.."), which is part of what
// is tested. Plugins are never loaded (default LoadOptions: PluginPolicy::LoadedOnly).
//
// Environment: BLOCKSIM_FUZZ_SIMULATE=0 skips the simulation, BLOCKSIM_FUZZ_ROUNDTRIP=0 the
// save/reload check.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/simulator.hpp"
#include "bounded_options.hpp"

#ifndef BLOCKSIM_SOURCE_DIR
#define BLOCKSIM_SOURCE_DIR "."
#endif

namespace {

std::string g_base_dir = BLOCKSIM_SOURCE_DIR "/diagrams";
bool g_simulate = true;
bool g_roundtrip = true;

bool env_flag(const char* name, bool fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  return std::string(v) != "0";
}

[[noreturn]] void bug(const char* stage, const char* what) {
  std::fprintf(stderr, "\n==== loader_fuzz: BUG during %s: %s\n", stage, what);
  std::fflush(stderr);
  std::abort();
}

void fuzz_one(const std::string& text) {
  blocksim::Json doc;
  try {
    doc = blocksim::parse_json_text(text, "fuzz.json");
  } catch (const blocksim::Error&) {
    return;
  }
  blocksim::DiagramFile df;
  try {
    df = blocksim::load_diagram_json(doc, "fuzz.json", g_base_dir, blocksim::LoadOptions{});
  } catch (const blocksim::Error&) {
    return;
  }
  if (g_roundtrip) {
    // docs/diagram-format.md: a saved diagram loads again (parameters evaluated, subsystems
    // inline). Through text, as save_diagram_file() writes it.
    std::string saved;
    try {
      saved = blocksim::diagram_to_json(df.diagram, &df.options, df.description).dump(2);
    } catch (const blocksim::Error&) {
      // A diagram the saver cannot express is reported, not a crash.
    }
    if (!saved.empty()) {
      try {
        const blocksim::Json again = blocksim::parse_json_text(saved, "saved.json");
        blocksim::load_diagram_json(again, "saved.json", g_base_dir, blocksim::LoadOptions{});
      } catch (const blocksim::Error& e) {
        std::fprintf(stderr, "saved diagram:\n%s\n", saved.c_str());
        bug("reloading the saved diagram (diagram_to_json -> load_diagram_json)", e.what());
      }
    }
  }
  if (g_simulate) {
    try {
      blocksim::simulate(df.diagram, bounded(df.options, 1.0));
    } catch (const blocksim::Error&) {
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* d = std::getenv("BLOCKSIM_FUZZ_BASE_DIR"); d && *d) g_base_dir = d;
  g_simulate = env_flag("BLOCKSIM_FUZZ_SIMULATE", true);
  g_roundtrip = env_flag("BLOCKSIM_FUZZ_ROUNDTRIP", true);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    fuzz_one(text);
  } catch (const std::bad_alloc& e) {
    bug("load/simulate (std::bad_alloc, not a blocksim::Error)", e.what());
  } catch (const std::exception& e) {
    bug("load/simulate (an exception not derived from blocksim::Error)", e.what());
  } catch (...) {
    bug("load/simulate", "an exception of unknown type");
  }
  return 0;
}
