// Inputs that once crashed or hung the loader or the simulator (tests/fuzz/regressions/, found
// by tests/fuzz/loader_fuzz.cpp and tests/python/test_fuzz_mutations.py). Each must now load and
// run, or be refused with a blocksim::Error: no crash, no other exception type.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/simulator.hpp"
#include "fuzz/bounded_options.hpp"

using namespace blocksim;
namespace fs = std::filesystem;

namespace {

const std::string kSource = BLOCKSIM_SOURCE_DIR;

// Some inputs were hangs (work growing much faster than the input): each must now be quick.
// Wall seconds per input, generous for loaded CI machines and sanitizer builds.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kBudget = 10.0;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr double kBudget = 10.0;
#else
constexpr double kBudget = 1.0;
#endif
#else
constexpr double kBudget = 1.0;
#endif

std::vector<fs::path> regression_inputs() {
  std::vector<fs::path> out;
  const fs::path dir = kSource + "/tests/fuzz/regressions";
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string()[0] != '.' &&
        e.path().extension() != ".md")
      out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Loads (and if that works, saves, reloads and simulates) one input; returns what happened.
std::string exercise(const std::function<DiagramFile()>& load) {
  DiagramFile f;
  try {
    f = load();
  } catch (const Error& e) {
    return std::string("refused: ") + e.what();
  }
  try {
    const Json saved = diagram_to_json(f.diagram, &f.options, f.description);
    load_diagram_json(parse_json_text(saved.dump(), "saved.json"), "saved.json", ".",
                      LoadOptions{});
  } catch (const Error& e) {
    ADD_FAILURE() << "the saved diagram does not load again: " << e.what();
  }
  try {
    simulate(f.diagram, bounded(f.options, 5.0));
    return "ran";
  } catch (const Error& e) {
    return std::string("run failed: ") + e.what();
  }
}

TEST(FuzzRegressions, EverySavedInputLoadsOrIsRefusedWithAnError) {
  const auto inputs = regression_inputs();
  for (const auto& path : inputs) {
    SCOPED_TRACE(path.string());
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const auto start = std::chrono::steady_clock::now();
    // As the fuzz target feeds it: text, with "file" subsystems resolved from diagrams/.
    EXPECT_NO_THROW(exercise([&] {
      return load_diagram_json(parse_json_text(text.str(), path.filename().string()),
                               path.filename().string(), kSource + "/diagrams", LoadOptions{});
    }));
    // As the CLI reads it: a file, "file" subsystems resolved from its own folder.
    EXPECT_NO_THROW(exercise([&] { return load_diagram_file(path.string(), LoadOptions{}); }));
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    EXPECT_LT(took.count(), kBudget) << "loading and running it twice took too long";
  }
  RecordProperty("inputs", static_cast<int>(inputs.size()));
}

}  // namespace
