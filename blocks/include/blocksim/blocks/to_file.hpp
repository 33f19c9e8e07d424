// ToFile: writes its input to a CSV file at the accepted points of a run.
//
// The file has a header row "t,u" ("t,u[0],...,u[w-1]" for width w) and one row per point the
// engine reports to step hooks: the start, every accepted solver step, and every event twice
// (its left and right values, so a jump is two rows at one time). Values are written with 17
// significant digits (they read back exactly).
//
// Where: the file name is relative to the run's output folder (SimOptions::out_dir, chosen by
// the user: CLI --out-dir, Python out_dir=; the current folder by default), without "..", and
// no symbolic link on the way may lead out of it. An existing file is replaced only when the
// user allows it (SimOptions::overwrite: --overwrite, overwrite=True). "{run}" in the name is
// the run's number (SimOptions::run_index: the case's index in an ensemble, 0 for one run); an
// ensemble of several runs needs it. Two blocks of one model writing one name are refused when
// the model is compiled; two runs writing one file at the same time, when the second starts.
// All of this is checked before the run starts (docs/diagram-format.md, "Security").
//
// Writing: rows go to a temporary file beside the target, which becomes the file when the run
// ends (also a failed or interrupted run, with the rows up to the stop); a failed write (a full
// disk) fails the run naming the block and the path, and leaves no file. Nothing is written
// when the block is built or a model compiled, nor by trim and linearize at the start; a run
// continued from a snapshot writes its file anew.
//
// An observer: no outputs, no states; its hook changes only its Work. Partials: none (nothing
// depends on it).
//
// | ports   | inputs: u (width); no outputs                                                |
// | params  | file (name in the output folder, required; "{run}" = run number); width = 1  |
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
      "Writes its input to a CSV file (t,u...) in the output folder at every accepted point of "
      "a run; \"{run}\" in the name is the run's number.";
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
