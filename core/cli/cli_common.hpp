// What the blocksim CLI's commands share (core/cli/main.cpp, ensemble/cli): exit codes, Ctrl-C
// handling and the --sim settings.
#pragma once

#include <CLI/CLI.hpp>
#include <csignal>
#include <memory>
#include <string>
#include <vector>

#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/snapshot.hpp"

namespace blocksim::cli {

constexpr int kOk = 0, kSimulationFailed = 1, kInvalidInput = 2, kInterrupted = 130;

// Set by the SIGINT handler, read by the commands' interrupt callbacks.
inline volatile std::sig_atomic_t g_interrupted = 0;

}  // namespace blocksim::cli

extern "C" inline void blocksim_cli_on_sigint(int) { blocksim::cli::g_interrupted = 1; }

namespace blocksim::cli {

// Ctrl-C stops the work cleanly (partial results written). The handler is one-shot
// (SA_RESETHAND): a second Ctrl-C kills the process the default way.
inline void catch_sigint() {
  struct sigaction sa {};
  sa.sa_handler = blocksim_cli_on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
}

// A path option's check: "--out ''" is an error, not "no output".
inline const CLI::Validator& non_empty_path() {
  static const CLI::Validator v(
      [](std::string& s) { return s.empty() ? std::string("the path is empty") : std::string(); },
      "PATH");
  return v;
}

// --out-dir DIR and --overwrite, on every command that runs a diagram: where files the diagram
// writes (ToFile) go, and whether they may replace existing files. Only the user sets them.
struct OutputFolder {
  std::string dir;
  bool overwrite = false;
  void add_flags(CLI::App* cmd) {
    cmd->add_option("--out-dir", dir,
                    "folder for the files the diagram writes (ToFile); default: the current one")
        ->check(non_empty_path());
    cmd->add_flag("--overwrite", overwrite,
                  "let the diagram replace existing files in the output folder");
  }
  void apply(SimOptions& o) const {
    o.out_dir = dir;
    o.overwrite = overwrite;
  }
};

// "--sim rtol=1e-9": the value is JSON when it parses as JSON, else a string ("--sim
// solver=adams").
inline Json parse_settings(const std::vector<std::string>& sims) {
  Json out = Json::object();
  for (const auto& s : sims) {
    if (s.find('=') == std::string::npos || s[0] == '=')
      throw ParamError("--sim", "expected SETTING=VALUE, got \"" + s.substr(0, 60) + "\"",
                       "blocksim describe --simulation");
    const Override o = parse_override(s);
    if (o.target.find('.') != std::string::npos)
      throw ParamError(o.target, "not a simulation setting", "blocksim describe --simulation");
    out[o.target] = o.value;
  }
  return out;
}

// The --sim settings compiling the model needs, passed to the loader (which compiles it).
inline void settings_for_compiling(const Json& settings, LoadOptions& load) {
  if (settings.contains("algebraic_loops"))
    load.algebraic_loops =
        sim_options_from_json({{"algebraic_loops", settings["algebraic_loops"]}}).algebraic_loops;
}

// A diagram file with the command line's settings over the file's, started from the snapshot
// --initial-state (when given) at its time: the snapshot is checked against the model before the
// times it implies are (check_sim_options, by the caller, after its own changes).
inline DiagramFile load_for_run(const std::string& file, LoadOptions load, const Json& settings,
                                const std::string& initial_state) {
  settings_for_compiling(settings, load);
  DiagramFile df = load_diagram_file(file, load);
  df.options = sim_options_from_json(settings, df.options);
  if (!initial_state.empty()) {
    auto snap = std::make_shared<const Snapshot>(load_snapshot(initial_state));
    if (df.model) check_snapshot_fits(*snap, *df.model);
    df.options.t_start = snap->t;
    df.options.initial_state = std::move(snap);
  }
  return df;
}

}  // namespace blocksim::cli
