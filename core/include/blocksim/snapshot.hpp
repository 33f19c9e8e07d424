// Snapshot: the complete state of a run at one instant, to continue from it later.
//
// It holds, per block, the continuous and discrete states (modes are discrete states), the
// block's work (delay histories, recorded extremes: Work::save) and the position of each sample
// clock; pending time events follow from these. Every successful or interrupted run returns one
// (Result::final_state); SimOptions::initial_state starts a new run from it, at its time, with
// no block initialised again, so that continuing from a snapshot taken at t1 gives what one run
// gives when its solver restarts at t1 (bitwise when both restart there).
//
// A snapshot fits a model of the same structure: the same blocks (paths and types), states,
// port widths, zero crossings and sample times, which its fingerprint sums up. Parameters may
// differ (continuing with retuned gains is the point of a warm start), as with Simulink's
// operating points.
#pragma once

#include <string>
#include <vector>

#include "blocksim/params.hpp"

namespace blocksim {

class Model;

struct BlockSnapshot {
  std::string path, type;
  std::vector<double> x, xd;
  bool has_work = false;  // the block has a work (then `work` is its saved form)
  std::vector<double> work;
  std::vector<long> clocks;  // index of the next hit of each of its sample times
};

struct Snapshot {
  double t = 0.0;
  std::string fingerprint;            // model_fingerprint() of the model it was taken of
  std::vector<BlockSnapshot> blocks;  // in model order
  // Non-empty when a block's work could not be saved (Work::save returned false): the reason,
  // naming the block. Using or saving such a snapshot throws it.
  std::string unsaveable;
};

// A hash of the model's structure (see above), as 16 hex digits.
std::string model_fingerprint(const Model& model);

// Throws DiagramError when `snap` does not fit `model`, naming the first difference (a block
// added, removed, renamed, of another type or with other state counts), or when it is
// unsaveable.
void check_snapshot_fits(const Snapshot& snap, const Model& model);

// {"format": "blocksim-snapshot", "version": 1, "t", "fingerprint", "blocks": [{"path", "type",
// "x", "xd", "work", "clocks"}]}; non-finite numbers as "inf", "-inf", "nan".
Json snapshot_to_json(const Snapshot& snap);
// Throws DiagramError naming `origin` and the JSON pointer of what is wrong.
Snapshot snapshot_from_json(const Json& doc, const std::string& origin);
void save_snapshot(const Snapshot& snap, const std::string& path);  // throws Error
// Reads a file written by save_snapshot (strict JSON, at most max_bytes, 64 MiB by default as
// for diagram files); throws DiagramError.
Snapshot load_snapshot(const std::string& path, std::size_t max_bytes = std::size_t{64} << 20);

}  // namespace blocksim
