// FcnProgram: an Fcn expression compiled to a stack program whose discontinuous operators are
// switches with modes (internal to the Fcn block).
//
// The syntax is muParser's (the Fcn block's before it had modes): + - * / ^ (right-assoc,
// above unary minus: -2^2 = -4), comparisons < <= > >= == != (one level, left-assoc), && ||,
// c ? a : b (lazy, right-assoc), unary + - and !, constants pi e _pi _e, the functions sin cos
// tan asin acos atan sinh cosh tanh asinh acosh atanh exp log (= ln) ln log2 log10 sqrt atan2,
// variadic min max sum avg, and the discontinuous abs sign rint (= floor(x + 0.5)) floor ceil
// round (half away from 0) fix (towards 0) mod(a, b) = a - b floor(a/b), rem(a, b) =
// a - b fix(a/b) (mod and rem by 0 give a). Differences on purpose: sign(NaN) is NaN (muParser's
// is 0, which hides the NaN); && || take any non-zero value as true, as C and ?: do (muParser's
// truncate to integers first: 0.5 && 1 was 0); "--x" is accepted (muParser refuses it).
//
// Every discontinuous operator is a switch s with a mode m_s, a function of a switching
// variable d_s:
//   sign switches   comparisons (d = a - b), abs, sign (d = x), min/max (d = a - b, one per
//                   extra argument), truth tests of a non-boolean operand of && || ! ?: (d = x):
//                   m = -1, 0 or +1, the sign of d (switching::Points with Ties::Middle);
//   integer switches floor ceil round fix rint (d = x), mod and rem (d = a / b): m = the
//                   integer q(d), valid on [lo(m), hi(m)] (floor: [m, m + 1], ...).
// Evaluated with held modes, the expression is smooth between events: a comparison reads its
// mode, abs(x) = x or -x, floor(x) = m. Each switch has two zero-crossing functions, d - hi
// and d - lo (for sign switches: hi = lo = 0, watched on the side the mode is not on), located
// by the solver; there the modes are set again from the values, in evaluation order, so a
// switch inside another's operand sees the new outer modes. The branch of ?: not taken is not
// evaluated: its switches' functions stay constant, on the side of their modes (no events, no
// NaN from sqrt of a negative in the branch not taken).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace blocksim::fcn {

enum class Op : std::uint8_t {
  Number,        // push value
  Variable,      // push vars[arg]
  Negate,        // x -> -x
  Add,           // a b -> a + b
  Subtract,      // a b -> a - b
  Multiply,      // a b -> a * b
  Divide,        // a b -> a / b
  Power,         // a b -> pow(a, b)
  Call1,         // x -> f1(x)
  Call2,         // a b -> f2(a, b)
  Sum,           // arg values -> their sum
  Average,       // arg values -> their mean
  Less,          // a b -> a < b; sign switch
  LessEqual,     //
  Greater,       //
  GreaterEqual,  //
  Equal,         //
  NotEqual,      //
  Truth,         // x -> x != 0; sign switch
  Not,           // boolean b -> 1 - b
  And,           // booleans a b -> a && b
  Or,            // booleans a b -> a || b
  Abs,           // sign switch
  Sign,          // sign switch
  Min,           // arg values -> their minimum; arg - 1 sign switches from `sw`
  Max,           //
  Floor,         // integer switches
  Ceil,          //
  Round,         //
  Fix,           //
  Rint,          //
  Mod,           // a b -> a - b floor(a/b); integer switch on a/b
  Rem,           // a b -> a - b fix(a/b)
  JumpIfFalse,   // boolean c -> (nothing); jumps to arg when c == 0
  Jump,          // jumps to arg
};

// How an integer switch rounds (the others are sign switches).
enum class Rounding : std::uint8_t { None, Floor, Ceil, Round, Fix, Rint };

struct Instruction {
  Op op;
  int arg = 0;  // variable index, jump target, argument count
  int sw = -1;  // the first switch the instruction owns
  double value = 0;
  double (*f1)(double) = nullptr;
  double (*f2)(double, double) = nullptr;
};

struct SwitchInfo {
  Rounding rounding = Rounding::None;  // None: a sign switch
  std::string name;                    // "'>' at 3", "floor at 0": names its zero crossings
};

struct Variable {
  std::string name;
  int index;
};

// A syntax error or an unknown name, at `position` (0-based) of the expression.
struct SyntaxError {
  std::string what;
  int position;
};

class Program {
 public:
  // Compiles `expr` over `variables` (names of entries of the evaluations' `vars`; two names
  // may share an entry). Throws SyntaxError.
  Program(const std::string& expr, const std::vector<Variable>& variables);

  int switches() const { return static_cast<int>(switches_.size()); }
  const std::vector<SwitchInfo>& switch_info() const { return switches_; }
  // The stack a caller lends to every evaluation: at least stack_size() doubles.
  int stack_size() const { return stack_size_; }

  // The value with the modes held (every switch reads its mode).
  double value(const double* vars, const double* modes, double* stack) const;
  // The value with every switch exact (its mode from its switching variable, nothing held).
  double exact(const double* vars, double* stack) const;
  // 2 * switches() zero-crossing values: (up, down) per switch.
  void zero_crossings(const double* vars, const double* modes, double* stack, double* g) const;
  // Sets the modes of the switches the evaluation reaches from their switching variables.
  void update(const double* vars, double* modes, double* stack) const;
  // True when a switch the evaluation reaches has a mode its switching variable disagrees with.
  bool stale(const double* vars, const double* modes, double* stack) const;

 private:
  template <class Modes>
  double run(const double* vars, double* stack, Modes& modes) const;

  std::vector<Instruction> code_;
  std::vector<SwitchInfo> switches_;
  int stack_size_ = 1;
};

}  // namespace blocksim::fcn
