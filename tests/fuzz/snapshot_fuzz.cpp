// libFuzzer target for snapshot files (blocksim/snapshot.hpp): the bytes are parsed strictly,
// read by snapshot_from_json(), checked against the paper's E4 diagram (a PID, a saturation, a
// delay with its history, a sample-free loop) and, when they fit, run from for a short, bounded
// time, and saved again. A blocksim::Error anywhere is a correct answer; a crash, a sanitizer
// report, a hang, a leak or another exception is a bug.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/simulator.hpp"
#include "blocksim/snapshot.hpp"
#include "bounded_options.hpp"

#ifndef BLOCKSIM_SOURCE_DIR
#define BLOCKSIM_SOURCE_DIR "."
#endif

namespace {

std::unique_ptr<blocksim::DiagramFile> g_e4;

[[noreturn]] void bug(const char* what) {
  std::fprintf(stderr, "\n==== snapshot_fuzz: BUG: %s\n", what);
  std::fflush(stderr);
  std::abort();
}

void fuzz_one(const std::string& text) {
  std::shared_ptr<blocksim::Snapshot> snap;
  try {
    const blocksim::Json doc = blocksim::parse_json_text(text, "state.json");
    snap = std::make_shared<blocksim::Snapshot>(blocksim::snapshot_from_json(doc, "state.json"));
    (void)blocksim::snapshot_to_json(*snap).dump();
  } catch (const blocksim::Error&) {
    return;
  }
  blocksim::SimOptions o = g_e4->options;
  o.t_start = snap->t;
  o.t_end = snap->t + 0.05;
  o.output_step = 0.005;
  o.initial_state = snap;
  try {
    blocksim::simulate(*g_e4->model, bounded(o, 1.0));
  } catch (const blocksim::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_e4 = std::make_unique<blocksim::DiagramFile>(
      blocksim::load_diagram_file(BLOCKSIM_SOURCE_DIR "/diagrams/paper/e4_pid.json"));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    fuzz_one(text);
  } catch (const std::exception& e) {
    bug(e.what());
  } catch (...) {
    bug("an exception of unknown type");
  }
  return 0;
}
