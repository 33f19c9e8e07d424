// The Jacobian df/dx of a compiled model, assembled from its blocks (internal to the simulator).
//
// Structure: each block's local pattern (Block::jacobian_pattern) is composed along the
// evaluation order into the set of states every output element depends on, and from those into
// the pattern of df/dx; linear in the connections (times the rows' lengths, which are the
// Jacobian's own).
//
// Values: forward-mode chain rule with compressed seeds. The columns are coloured (Curtis-
// Powell-Reid); for each colour, the sum of its unit vectors is pushed through the schedule as
// a tangent: a block that provides partials maps its input and state tangents through them, a
// block that does not is differentiated along exactly that direction by one difference quotient
// of its own methods. J times the seed then holds every column of the colour in its own rows.
// Cost per Jacobian: one evaluation of the outputs, each providing block's partials once, and
// per colour one pass over the entries plus one call of each non-providing block: for a chain
// or loops side by side a handful of right-hand sides, not N.
//
// Algebraic loops: a solved loop's tangents satisfy the loop's own linearisation, dv = G_v dv +
// G_in din for its torn signals v (the implicit function theorem). One pass through the loop's
// segments with dv = 0 gives b = G_in din, one per torn element gives G_v's columns, then
// (I - G_v) dv = b is solved by a dense LU and a last pass fills the loop's other tangents.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <utility>
#include <vector>

#include "jacobian_structure.hpp"
#include "model_eval.hpp"

namespace blocksim::sim {

// What the assembler derives from the model alone: which blocks provide partials, the segments
// and terms of the tangent pass, the pattern of df/dx and its colouring. Built by the first
// assembler of a model and shared by the later ones (the model's RunCache): a large model's
// runs would otherwise each rebuild it, at a cost per block.
struct JacobianStructure {
  // One term of the tangent pass: out[dst] += partials[value] * tangent[src]; out is the
  // signal tangents for an output segment, the derivative tangents for a derivative segment.
  struct Term {
    int dst, src, value;
  };
  // One output port or one block's derivatives, in evaluation order.
  struct Segment {
    int block;
    int port;       // -1: derivatives
    bool numeric;   // differentiated by a difference quotient (no partials)
    int dst, size;  // rows: signal offset (outputs) or state offset (derivatives), count
    int term_begin, term_end;
    int loop = -1;   // the algebraic loop (Model::loops()) it belongs to
    int group = -1;  // the first segment of a loop: its index in loops
  };
  // An algebraic loop's run of segments and its torn elements (signal offsets).
  struct Loop {
    int begin, end;
    std::vector<int> tears;
  };
  int n = 0, signal_size = 0;
  CscPattern pattern;
  std::vector<int> colour_start, colour_columns;  // the columns of each colour
  int num_colours = 0, numeric_blocks = 0;
  // Every block the derivatives read is linear (constant partials).
  bool constant = false;
  std::vector<Segment> segments;
  std::vector<Loop> loops;
  std::vector<Term> terms;
  std::vector<int> partial_offset;  // per block: first value in the partials, -1 if none
  std::vector<int> partial_count;   // per block: its number of values
  std::vector<int> providers;       // blocks whose calc_partials the evaluation calls
  std::vector<int> block_inputs;    // per block, connected input element signal offsets
  std::vector<int> block_inputs_start;
  int values = 0;                   // partial values in all
  int widest = 1, most_inputs = 1;  // the widest segment; the most inputs and states of a block

  // all_outputs: also every output nothing integrated reads (linearisation's C and D).
  static std::shared_ptr<const JacobianStructure> of(const ModelEval& ev, bool all_outputs);
};

class JacobianAssembler {
 public:
  // rtol, atol: the run's tolerances, which scale the difference quotients like CVODE's.
  // all_outputs: also every output nothing integrated reads (for linearisation's C and D).
  JacobianAssembler(ModelEval& ev, double rtol, double atol, bool all_outputs = false);
  JacobianAssembler(const JacobianAssembler&) = delete;
  JacobianAssembler& operator=(const JacobianAssembler&) = delete;

  const CscPattern& pattern() const { return st_->pattern; }
  int colours() const { return st_->num_colours; }
  // Blocks differentiated by difference quotients (they provide no partials).
  int numeric_blocks() const { return st_->numeric_blocks; }

  // df/dx at (t, x) into values, in pattern() order. fx = f(t, x) when the caller has it (CVODE
  // does), else nullptr. Returns 0, or 1 when a value is not finite (noted in the evaluator).
  // Leaves the evaluator's frame pointing at its own copy of x. When every block the derivatives
  // read is linear, the first result is kept and later calls copy it.
  int evaluate(double t, const double* x, const double* fx, double* values);

  // Directional derivatives one at a time (linearisation): prepare() at (t, x), then each
  // direction() pushes state seeds (n values, of difference-quotient size where blocks are
  // differentiated numerically) plus `amount` added to the signal at offset `inject` (-1: none)
  // through the model. Both return false when a value is not finite (noted).
  bool prepare(double t, const double* x);
  bool direction(const double* state_seed, int inject, double amount);
  const double* derivative_tangent() const { return dtangent_.data(); }
  double signal_tangent(int offset) const {
    for (std::size_t i = 0; i < opened_.size(); ++i)
      if (opened_[i] == offset) return driver_[i];
    return tangent_[offset];
  }
  // Blocks without partials by central differences along each direction (twice the calls,
  // second-order accurate: linearisation, where accuracy matters more than the cost).
  void use_central_differences() { central_ = true; }
  // Loop openings (linearisation): the tangents of these signal elements are cut, so that their
  // readers see only what direction() injects there; signal_tangent() of one gives its
  // driver's tangent, before the cut.
  void open(std::vector<int> offsets) {
    opened_ = std::move(offsets);
    driver_.assign(opened_.size(), 0.0);
  }

 private:
  using Term = JacobianStructure::Term;
  using Segment = JacobianStructure::Segment;
  // An algebraic loop's segments (the structure's Loop) and the buffers of its tangent solve.
  struct LoopTangents {
    int begin, end;          // its segments
    std::vector<int> tears;  // signal offsets of its torn elements
    Eigen::MatrixXd a;       // I - G_v
    Eigen::VectorXd b, dv;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  };
  int evaluate_now(double t, const double* x, const double* fx, double* values);
  bool run_segments();  // false: a value is not finite (noted)
  bool run_segment(const Segment& s);
  bool loop_pass(const LoopTangents& g);
  bool loop_tangents(LoopTangents& g);
  bool numeric_segment(const Segment& s, double* out);

  ModelEval& ev_;
  double rtol_, atol_;
  std::shared_ptr<const JacobianStructure> st_;
  int n_ = 0, signal_size_ = 0;  // st_'s, at hand
  std::vector<LoopTangents> groups_;

  // Buffers of one evaluation, allocated once.
  std::vector<double> x_, fx_, partials_;
  std::vector<double> tangent_;   // signals, then states (the seed)
  std::vector<double> dtangent_;  // derivative tangents: J times the seed
  std::vector<double> scratch_, scratch_minus_, saved_;
  bool central_ = false;
  // Every block the derivatives read is linear (st_->constant): evaluate() computes the
  // Jacobian once and then copies it.
  std::vector<double> constant_values_;
  const double* base_f_ = nullptr;  // f(t, x) of the current evaluation
  bool all_outputs_ = false;
  std::vector<int> opened_;     // signal offsets cut by open()
  std::vector<double> driver_;  // their drivers' tangents in the last direction
  int inject_ = -1;             // a signal offset a direction perturbs, -1: none
  double inject_amount_ = 0.0;
  bool prepare_values(double t, const double* fx);  // outputs evaluated: base f, partials
};

}  // namespace blocksim::sim
