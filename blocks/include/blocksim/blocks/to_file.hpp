// ToFile: writes its input to a CSV file at the accepted points of a run.
//
// The file has a header row "t,u" ("t,u[0],...,u[w-1]" for width w) and one row per point the
// engine reports to step hooks: the start, every accepted solver step, and every event twice
// (its left and right values, so a jump is two rows at one time). Values are written with 17
// significant digits (they read back exactly).
//
// Runs and files: the file is opened (created or truncated) at the first point of a run, not
// when the block is built or a model compiled (linearize and trim write nothing), and closed,
// so flushed, when the run ends. Each run writes through its own Work. "{run}" in the path is
// replaced by a process-wide run number (0, 1, ... in the order the runs start), so that
// concurrent runs of one model (an ensemble) write separate files; a path without it that
// another run still has open is refused (an Error naming the path) rather than interleaved. A run
// continued from a snapshot writes its file anew. A relative path is relative to the current
// working directory.
//
// An observer: no outputs, no states; its hook changes only its Work. Partials: none (nothing
// depends on it).
//
// | ports   | inputs: u (width); no outputs                                                |
// | params  | file (path, required; "{run}" = run number); width = 1                       |
// | states  | none (the open file in per-run work)                                         |
#pragma once

#include <string>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class ToFile : public Block {
 public:
  static constexpr const char* kType = "ToFile";
  static constexpr const char* kDoc =
      "Writes its input to a CSV file (t,u...) at every accepted point of a run; \"{run}\" in "
      "the path numbers concurrent runs.";
  struct Params {
    std::string file;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit ToFile(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void on_step_accepted(const Context& ctx, Work& work) const override;
  std::unique_ptr<Work> make_work() const override;

 private:
  std::string file_;
  int width_;
};

}  // namespace blocksim
