// What a block sees while the engine evaluates it: time, its states, its inputs, its work.
//
// The engine owns all of it. A Context is a pair of pointers (the run's frame and the block's
// slots in the flat model), so reading an input is an offset into one contiguous signal buffer.
#pragma once

#include <cstddef>
#include <vector>

namespace blocksim {

struct SimOptions;

// Per-run mutable storage of a block (e.g. a delay's history). Created by Block::make_work(),
// owned by the simulator, changed only in event handlers and the accepted-step hook.
class Work {
 public:
  virtual ~Work() = default;
  // Snapshots (blocksim/snapshot.hpp) keep a work as a flat list of numbers. save() appends
  // them to `out` and returns true; the default returns false: the work cannot be saved, and a
  // snapshot of a run with the block says so when used. restore() reads back what save() wrote
  // (it may come from a file: check the count and the values) and returns false when it is not
  // such data.
  virtual bool save(std::vector<double>& out) const;
  virtual bool restore(const double* data, std::size_t n);
  // Called once when the run ends, also when it failed (with what it computed) or was stopped:
  // complete what the work writes (a ToFile's file appears now). Throws Error on failure.
  virtual void finish() {}
};

// The state of one run at one instant. Laid out by the simulator.
struct Frame {
  double t = 0;
  double* x = nullptr;        // continuous states (during a RHS call: CVODE's vector, read only)
  double* xd = nullptr;       // discrete states
  double* signals = nullptr;  // every output port of the model, contiguous
  Work* const* work = nullptr;
  const SimOptions* options = nullptr;  // the run's settings (blocksim/sim_options.hpp)
};

// Where one block's pieces sit in the model's buffers; fixed at compile time.
struct BlockSlots {
  int index = 0;  // position in the flat model
  int x_offset = 0;
  int xd_offset = 0;
  std::vector<int> input_offsets;  // into Frame::signals (a zero slot when unconnected)
  std::vector<int> input_widths;
  std::vector<char> input_connected;
  std::vector<int> output_offsets;
};

class Context {
 public:
  Context(const Frame* frame, const BlockSlots* slots) : frame_(frame), slots_(slots) {}

  double time() const { return frame_->t; }
  const double* x() const { return frame_->x + slots_->x_offset; }
  const double* xd() const { return frame_->xd + slots_->xd_offset; }
  const double* input(int port) const { return frame_->signals + slots_->input_offsets[port]; }
  double in(int port) const { return frame_->signals[slots_->input_offsets[port]]; }
  int input_width(int port) const { return slots_->input_widths[port]; }
  bool connected(int port) const { return slots_->input_connected[port] != 0; }
  // The block's own output as last computed (valid in event handlers and the step hook).
  const double* output(int port) const { return frame_->signals + slots_->output_offsets[port]; }
  // The run's settings (include blocksim/sim_options.hpp to read them): e.g. out_dir.
  const SimOptions& options() const { return *frame_->options; }
  template <class W>
  const W& work() const {
    return static_cast<const W&>(*frame_->work[slots_->index]);
  }

 protected:
  const Frame* frame_;
  const BlockSlots* slots_;
};

// Handed to event handlers: the states may change; the engine then re-initialises the solver.
class EventContext : public Context {
 public:
  EventContext(const Frame* frame, const BlockSlots* slots, bool* changed)
      : Context(frame, slots), changed_(changed) {}
  double* x_mut() {
    *changed_ = true;
    return frame_->x + slots_->x_offset;
  }
  double* xd_mut() {
    *changed_ = true;
    return frame_->xd + slots_->xd_offset;
  }
  template <class W>
  W& work_mut() const {
    return static_cast<W&>(*frame_->work[slots_->index]);
  }

 private:
  bool* changed_;
};

}  // namespace blocksim
