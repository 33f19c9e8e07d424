// Block: an immutable description of
//     dx/dt = f(t, x, xd, u),   y_p = g_p(t, x, xd, u)   for each output port p,
// with optional zero crossings, time events, periodic sample hits and an accepted-step hook.
//
// Everything is declared in the constructor (ports, feedthrough, states, zero crossings, sample
// times). The calc_* methods are const functions of the engine-owned Context: never cache in
// members, CVODE evaluates at trial states and several runs may share one block.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "blocksim/context.hpp"
#include "blocksim/limits.hpp"

namespace blocksim {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Block::linearization_delay() of a block with a history of its own, and of a quantiser.
inline constexpr double kLinearizationHistory = -1.0;
inline constexpr double kLinearizationSteps = -2.0;

// Which inputs an output depends on at the same instant (direct feedthrough). all() means every
// input of the block, also those declared after the output.
class Feedthrough {
 public:
  static Feedthrough all() { return Feedthrough(true, {}); }
  static Feedthrough none() { return Feedthrough(false, {}); }
  static Feedthrough inputs(std::vector<int> ports) { return Feedthrough(false, std::move(ports)); }
  bool is_all() const { return all_; }
  const std::vector<int>& ports() const { return ports_; }

 private:
  Feedthrough(bool all, std::vector<int> ports) : all_(all), ports_(std::move(ports)) {}
  bool all_;
  std::vector<int> ports_;
};

struct InputPort {
  std::string name;
  int width = 1;
  bool optional = false;  // may stay unconnected; then reads zeros and connected() is false
};

struct OutputPort {
  std::string name;
  int width = 1;
  std::vector<int> feedthrough;   // input ports this output reads directly
  bool reads_all_inputs = false;  // Feedthrough::all(): inputs added later are read too
};

enum class Crossing { Rising = 1, Falling = -1, Either = 0 };

struct ZeroCrossing {
  std::string name;
  Crossing direction = Crossing::Either;
};

struct SampleTime {
  double period = 0;
  double offset = 0;
};

// One entry of a block's Jacobian, d(of)/d(wrt), in the block's own numbering: `of` is
// derivative `of_index` (of_port = -1) or element `of_index` of output `of_port`; `wrt` is state
// `wrt_index` (wrt_port = -1) or element `wrt_index` of input `wrt_port`.
struct Partial {
  int of_port, of_index, wrt_port, wrt_index;
};
// Builders that read as d(of)/d(wrt): declare_partial(Of::output(0), Wrt::input(1, k)).
struct Of {
  int port, index;
  static Of derivative(int i) { return {-1, i}; }
  static Of output(int p, int k = 0) { return {p, k}; }
};
struct Wrt {
  int port, index;
  static Wrt state(int j) { return {-1, j}; }
  static Wrt input(int q, int k = 0) { return {q, k}; }
};

// Throws ParamError("width", ...) unless 1 <= width <= kMaxPortWidth; `port` names the port in
// the message. Blocks call it before they allocate by a width given in C++.
void check_port_width(int width, const std::string& port = "");

class Block {
 public:
  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  // --- Description, fixed at construction ---
  const std::vector<InputPort>& inputs() const { return inputs_; }
  const std::vector<OutputPort>& outputs() const { return outputs_; }
  int input_index(std::string_view name) const;   // -1 when there is none
  int output_index(std::string_view name) const;  // -1 when there is none
  int num_states() const { return static_cast<int>(x0_.size()); }
  const std::vector<double>& initial_states() const { return x0_; }
  int num_discrete_states() const { return static_cast<int>(xd0_.size()); }
  const std::vector<double>& initial_discrete_states() const { return xd0_; }
  const std::vector<ZeroCrossing>& zero_crossings() const { return zero_crossings_; }
  const std::vector<SampleTime>& sample_times() const { return sample_times_; }
  bool wants_step_hook() const { return step_hook_; }
  // Whether that hook reads the block's own outputs (Context::output): if not, accepted steps
  // between events need not compute them.
  bool step_hook_reads_outputs() const { return hook_reads_outputs_; }
  // An observer's events change only its own discrete states and Work (it has no continuous
  // states): when its outputs feed no block with continuous states or zero crossings, the
  // solver goes on after them without a restart (Model::quiet_events).
  bool observer() const { return observer_; }
  double max_step() const { return max_step_; }
  // False when the block declared that it never has time events (then the engine does not ask
  // its next_time_event() at every solver return: O(size) per step for large models).
  bool has_time_events() const { return time_events_; }
  // Files the block reads and writes, as declared: what `validate` lists and checks, and what
  // the engine checks before a run (blocksim/files.hpp). A written file is named relative to
  // the run's output folder ("{run}": the run's number); a read one is a path (the loader
  // resolves a diagram's relative paths from the diagram's folder).
  struct FileUse {
    std::string path;
    std::string param;  // the parameter that names it
    bool write = false;
  };
  const std::vector<FileUse>& files() const { return files_; }

  // --- Jacobian structure and partial derivatives (optional) ---
  // Which of the block's states and input elements each derivative and each output element
  // depends on: the declared entries when declares_pattern(), otherwise everything (every
  // derivative on every state and input element, every output element on every state and every
  // element of its feedthrough inputs). The engine composes these into the model's sparsity.
  std::vector<Partial> jacobian_pattern() const;
  // Its number of entries, counted without building it (a block that declares no pattern has
  // as many as its states times states and inputs, plus its outputs times their feedthrough).
  long long jacobian_pattern_size() const;
  bool declares_pattern() const { return declares_pattern_; }
  // Port widths (inputs and outputs), states, discrete states, zero crossings and declared
  // partials together: what the block's declarations cost, at most kMaxBlockElements.
  long declared_elements() const { return elements_; }
  // True when calc_partials() gives the values of the declared entries; otherwise the engine
  // differentiates the block numerically, along the few directions the model's colouring needs.
  bool provides_partials() const { return provides_partials_; }
  // True when the outputs and derivatives are exactly the declared partials, constants, times
  // the states and inputs (Gain, Sum, Mux, TransferFunction, ...): the engine then evaluates the
  // block from them, as flat multiply-adds, instead of calling calc_output/calc_derivatives.
  bool linear() const { return linear_; }
  // values[i] = the value of the i-th declared entry at ctx (entries for the same pair add up).
  // Called with the inputs evaluated, like calc_output; a mode (e.g. a Saturation's) selects
  // the branch, as it does for the outputs.
  virtual void calc_partials(const Context& ctx, double* values) const;
  // Linearisation of blocks whose partials do not tell the whole story: T > 0 for a pure
  // delay, every output element k being input element k at t - T (blocksim::linearize replaces
  // it by a Pade approximation of a chosen order); kLinearizationHistory (-1) for another kind
  // of history, which has no such approximation (refused); kLinearizationSteps (-2) for an
  // output that follows its input in steps (a quantiser: its zero slope between steps is no
  // useful linearisation; refused by linearize, not by trim); 0, the default, for blocks whose
  // partials tell everything.
  virtual double linearization_delay() const { return 0.0; }

  // --- Behaviour, called by the engine ---
  // y = output `port`, of width outputs()[port].width.
  virtual void calc_output(const Context& ctx, int port, double* y) const = 0;
  // dx/dt, num_states() values.
  virtual void calc_derivatives(const Context& ctx, double* dx) const;
  // g, one value per zero crossing; the engine locates sign changes to solver tolerance.
  virtual void calc_zero_crossings(const Context& ctx, double* g) const;
  // Called when zero crossing `index` fires; `rising` tells the direction of the crossing.
  virtual void on_zero_crossing(int index, bool rising, EventContext& ctx) const;
  // The time of this block's next pending time event (<= now: due now), or kInfinity.
  virtual double next_time_event(const Context& ctx) const;
  virtual void on_time_event(EventContext& ctx) const;
  // Called at each hit of sample_times()[sample]: update discrete states from the inputs. The
  // engine orders the hits of one instant: if the inputs change after the hit (a block sampled
  // later at this instant feeds this one), it restores this block's states and calls it again,
  // so it must depend only on its states and inputs (change no Work).
  virtual void on_sample_hit(int sample, EventContext& ctx) const;
  // Called once at the start time, in evaluation order, with the inputs computed from the
  // initial states: set modes and discrete states that depend on them (through x_mut/xd_mut;
  // the outputs are evaluated again after a block that does, for the blocks that follow).
  virtual void initialize(EventContext& ctx) const;
  // Called at the start, after every accepted solver step and again after every event (so a
  // jump appears as two calls at the same time), only when the block asked for it. It may change
  // its Work only. next_time_event() is asked at accepted points, where inputs are current.
  virtual void on_step_accepted(const Context& ctx, Work& work) const;
  // Per-run storage; nullptr when the block needs none.
  virtual std::unique_ptr<Work> make_work() const;

 protected:
  Block() = default;
  int add_input(std::string name, int width = 1, bool optional = false);
  int add_output(std::string name, int width = 1, Feedthrough ft = Feedthrough::all());
  // Appends continuous states; returns the offset of the first one in x().
  int add_states(const std::vector<double>& initial);
  int add_discrete_states(const std::vector<double>& initial);
  int add_zero_crossing(std::string name, Crossing direction = Crossing::Either);
  int add_sample_time(double period, double offset = 0.0);
  // on_step_accepted() runs after every accepted step; reads_outputs = false promises that it
  // reads only the block's inputs (and its states and Work), not its own outputs.
  void request_step_hook(bool reads_outputs = true) {
    step_hook_ = true;
    hook_reads_outputs_ = reads_outputs;
  }
  void limit_step(double h) { max_step_ = h; }
  void declare_observer() { observer_ = true; }
  // This block's next_time_event() is always kInfinity (it does not override it).
  void declare_no_time_events() { time_events_ = false; }
  // Declares a file the block reads or writes (see files()); a written name must be relative
  // and stay in the output folder (throws ParamError naming `param` otherwise).
  void declare_file_read(std::string path, std::string param);
  void declare_file_written(std::string name, std::string param);
  // Declares that `of` depends on `wrt` (after the ports and states they name); returns the
  // entry's index in calc_partials' values. Once a block declares one entry, its pattern is
  // exactly the declared entries. An output may depend only on its feedthrough inputs.
  int declare_partial(Of of, Wrt wrt);
  // d(of + k)/d(wrt + k) for k < count (elementwise maps: Gain, Sum, Integrator); returns the
  // index of the first entry.
  int declare_diagonal(Of of, Wrt wrt, int count);
  // calc_partials() gives the declared entries' values (a block that declares none and calls
  // this states that nothing it computes depends on its states or inputs).
  void provide_partials() {
    declares_pattern_ = true;
    provides_partials_ = true;
  }
  // The block is linear with constant partials (see linear()); after provide_partials(). Its
  // calc_output/calc_derivatives must still compute the same values (plain evaluation, checks).
  void declare_linear() { linear_ = true; }

 private:
  std::vector<InputPort> inputs_;
  std::vector<OutputPort> outputs_;
  std::vector<double> x0_, xd0_;
  std::vector<ZeroCrossing> zero_crossings_;
  std::vector<SampleTime> sample_times_;
  bool step_hook_ = false;
  bool hook_reads_outputs_ = true;
  bool observer_ = false;
  bool time_events_ = true;
  double max_step_ = kInfinity;
  std::vector<FileUse> files_;
  std::vector<Partial> partials_;
  bool declares_pattern_ = false, provides_partials_ = false, linear_ = false;
  long elements_ = 0;  // declared so far, at most kMaxBlockElements
  // Adds `count` elements, or throws (before they are allocated) past kMaxBlockElements.
  void count_elements(long count, const std::string& what);
};

}  // namespace blocksim
