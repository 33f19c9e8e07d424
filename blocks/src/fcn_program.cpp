// FcnProgram: the compiler (a tokenizer and a shunting-yard pass straight to the stack program,
// iterative, so the nesting depth costs no recursion) and the evaluator, one loop templated on
// what the switches do with their modes.
#include "fcn_program.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "blocksim/blocks/switching.hpp"

namespace blocksim::fcn {
namespace {

// ---- Tokens ----

enum class Tok { Number, Name, Operator, Open, Close, Comma, Question, Colon, End };

struct Token {
  Tok kind;
  int pos;
  std::string text = {};  // a name or an operator
  double value = 0;
};

bool name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool digit(char c) { return c >= '0' && c <= '9'; }

std::vector<Token> tokenize(const std::string& s) {
  std::vector<Token> out;
  const int n = static_cast<int>(s.size());
  int i = 0;
  while (i < n) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    const int start = i;
    if (digit(c) || (c == '.' && i + 1 < n && digit(s[i + 1]))) {
      while (i < n && digit(s[i])) ++i;
      if (i < n && s[i] == '.') ++i;
      while (i < n && digit(s[i])) ++i;
      if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        int j = i + 1;
        if (j < n && (s[j] == '+' || s[j] == '-')) ++j;
        if (j < n && digit(s[j])) {
          i = j;
          while (i < n && digit(s[i])) ++i;
        }
      }
      double v = 0;
      const auto r = std::from_chars(s.data() + start, s.data() + i, v);
      if (r.ec != std::errc() || r.ptr != s.data() + i || !std::isfinite(v))
        throw SyntaxError{"bad number \"" + s.substr(start, i - start) + "\"", start};
      out.push_back({Tok::Number, start, "", v});
      continue;
    }
    if (name_start(c)) {
      while (i < n && name_char(s[i])) ++i;
      out.push_back({Tok::Name, start, s.substr(start, i - start)});
      continue;
    }
    const std::string two = s.substr(i, 2);
    if (two == "<=" || two == ">=" || two == "==" || two == "!=" || two == "&&" || two == "||") {
      out.push_back({Tok::Operator, start, two});
      i += 2;
      continue;
    }
    ++i;
    switch (c) {
      case '+':
      case '-':
      case '*':
      case '/':
      case '^':
      case '<':
      case '>':
      case '!':
        out.push_back({Tok::Operator, start, std::string(1, c)});
        break;
      case '(':
        out.push_back({Tok::Open, start});
        break;
      case ')':
        out.push_back({Tok::Close, start});
        break;
      case ',':
        out.push_back({Tok::Comma, start});
        break;
      case '?':
        out.push_back({Tok::Question, start});
        break;
      case ':':
        out.push_back({Tok::Colon, start});
        break;
      default:
        throw SyntaxError{"unexpected character '" + std::string(1, c) + "'", start};
    }
  }
  out.push_back({Tok::End, n});
  return out;
}

// ---- Operators and functions ----

struct BinaryOperator {
  const char* text;
  Op op;
  int precedence;
  bool right;
};

// muParser's levels: || 1, && 2, comparisons 4, + - 5, * / and the prefix signs 6, ^ 7.
constexpr BinaryOperator kBinary[] = {
    {"||", Op::Or, 1, false},      {"&&", Op::And, 2, false},
    {"<", Op::Less, 4, false},     {"<=", Op::LessEqual, 4, false},
    {">", Op::Greater, 4, false},  {">=", Op::GreaterEqual, 4, false},
    {"==", Op::Equal, 4, false},   {"!=", Op::NotEqual, 4, false},
    {"+", Op::Add, 5, false},      {"-", Op::Subtract, 5, false},
    {"*", Op::Multiply, 6, false}, {"/", Op::Divide, 6, false},
    {"^", Op::Power, 7, true}};
constexpr int kPrefixPrecedence = 6;

double ln(double x) { return std::log(x); }

struct Function {
  const char* name;
  Op op;
  int arity;  // -1: one or more
  double (*f1)(double) = nullptr;
  double (*f2)(double, double) = nullptr;
};

const std::vector<Function>& functions() {
  static const std::vector<Function> f = {
      {"sin", Op::Call1, 1, [](double x) { return std::sin(x); }},
      {"cos", Op::Call1, 1, [](double x) { return std::cos(x); }},
      {"tan", Op::Call1, 1, [](double x) { return std::tan(x); }},
      {"asin", Op::Call1, 1, [](double x) { return std::asin(x); }},
      {"acos", Op::Call1, 1, [](double x) { return std::acos(x); }},
      {"atan", Op::Call1, 1, [](double x) { return std::atan(x); }},
      {"sinh", Op::Call1, 1, [](double x) { return std::sinh(x); }},
      {"cosh", Op::Call1, 1, [](double x) { return std::cosh(x); }},
      {"tanh", Op::Call1, 1, [](double x) { return std::tanh(x); }},
      {"asinh", Op::Call1, 1, [](double x) { return std::asinh(x); }},
      {"acosh", Op::Call1, 1, [](double x) { return std::acosh(x); }},
      {"atanh", Op::Call1, 1, [](double x) { return std::atanh(x); }},
      {"exp", Op::Call1, 1, [](double x) { return std::exp(x); }},
      {"log", Op::Call1, 1, ln},
      {"ln", Op::Call1, 1, ln},
      {"log2", Op::Call1, 1, [](double x) { return std::log2(x); }},
      {"log10", Op::Call1, 1, [](double x) { return std::log10(x); }},
      {"sqrt", Op::Call1, 1, [](double x) { return std::sqrt(x); }},
      {"atan2", Op::Call2, 2, nullptr, [](double y, double x) { return std::atan2(y, x); }},
      {"sum", Op::Sum, -1},
      {"avg", Op::Average, -1},
      {"min", Op::Min, -1},
      {"max", Op::Max, -1},
      {"abs", Op::Abs, 1},
      {"sign", Op::Sign, 1},
      {"floor", Op::Floor, 1},
      {"ceil", Op::Ceil, 1},
      {"round", Op::Round, 1},
      {"fix", Op::Fix, 1},
      {"rint", Op::Rint, 1},
      {"mod", Op::Mod, 2},
      {"rem", Op::Rem, 2},
  };
  return f;
}

const Function* find_function(const std::string& name) {
  for (const auto& f : functions())
    if (name == f.name) return &f;
  return nullptr;
}

bool find_constant(const std::string& name, double& value) {
  if (name == "pi" || name == "_pi")
    value = M_PI;
  else if (name == "e" || name == "_e")
    value = M_E;
  else
    return false;
  return true;
}

Rounding rounding_of(Op op) {
  switch (op) {
    case Op::Floor:
    case Op::Mod:
      return Rounding::Floor;
    case Op::Ceil:
      return Rounding::Ceil;
    case Op::Round:
      return Rounding::Round;
    case Op::Fix:
    case Op::Rem:
      return Rounding::Fix;
    case Op::Rint:
      return Rounding::Rint;
    default:
      return Rounding::None;
  }
}

bool is_comparison(Op op) { return op >= Op::Less && op <= Op::NotEqual; }

// ---- The compiler ----

// An entry of the operator stack.
struct Pending {
  enum Kind { Binary, Prefix, Paren, Call, Question, Colon } kind;
  int pos;
  const char* text = "";
  Op op = Op::Number;
  int precedence = 0;
  bool right = false;
  const Function* function = nullptr;  // Call
  int argc = 1;                        // Call
  int jump = -1;                       // Question: its JumpIfFalse; Colon: its Jump
  bool then_boolean = false;           // Colon
};

class Compiler {
 public:
  Compiler(const std::string& expr, const std::vector<Variable>& vars,
           std::vector<Instruction>& code, std::vector<SwitchInfo>& switches)
      : expr_(expr), vars_(vars), code_(code), switches_(switches) {}

  int compile() {
    const std::vector<Token> tokens = tokenize(expr_);
    bool operand = true;  // an operand is expected next
    for (std::size_t i = 0; i < tokens.size(); ++i) {
      const Token& t = tokens[i];
      if (operand) {
        operand = read_operand(t, i + 1 < tokens.size() ? &tokens[i + 1] : nullptr, i);
      } else {
        operand = read_operator(t, tokens);
      }
    }
    if (types_.size() != 1) throw SyntaxError{"incomplete expression", 0};
    return max_depth_;
  }

 private:
  // Returns whether an operand is still expected; `i` may skip a function's '('.
  bool read_operand(const Token& t, const Token* next, std::size_t& i) {
    switch (t.kind) {
      case Tok::Number:
        push_value({Op::Number, 0, -1, t.value});
        return false;
      case Tok::Name:
        return read_name(t, next, i);
      case Tok::Open:
        stack_.push_back({Pending::Paren, t.pos});
        return true;
      case Tok::Operator:
        if (t.text == "-" || t.text == "+" || t.text == "!") {
          Pending p{Pending::Prefix, t.pos};
          p.text = t.text == "-" ? "-" : t.text == "+" ? "+" : "!";
          p.op = t.text == "-" ? Op::Negate : t.text == "!" ? Op::Not : Op::Number;
          p.precedence = kPrefixPrecedence;
          p.right = true;
          stack_.push_back(p);
          return true;
        }
        break;
      case Tok::End:
        throw SyntaxError{"unexpected end of the expression", t.pos};
      default:
        break;
    }
    throw SyntaxError{"unexpected " + describe(t), t.pos};
  }

  bool read_name(const Token& t, const Token* next, std::size_t& i) {
    for (const Variable& v : vars_)
      if (v.name == t.text) {
        push_value({Op::Variable, v.index});
        return false;
      }
    double c = 0;
    if (find_constant(t.text, c)) {
      push_value({Op::Number, 0, -1, c});
      return false;
    }
    if (const Function* f = find_function(t.text)) {
      if (!next || next->kind != Tok::Open)
        throw SyntaxError{"function \"" + t.text + "\" needs its arguments in parentheses", t.pos};
      Pending p{Pending::Call, t.pos};
      p.function = f;
      stack_.push_back(p);
      ++i;  // the '('
      return true;
    }
    throw SyntaxError{"unknown name \"" + t.text + "\"", t.pos};
  }

  // Returns whether an operand is expected next.
  bool read_operator(const Token& t, const std::vector<Token>& tokens) {
    switch (t.kind) {
      case Tok::Operator:
        for (const auto& b : kBinary)
          if (t.text == b.text) {
            pop_while(b.precedence, b.right);
            if (b.op == Op::And || b.op == Op::Or) make_boolean(t.pos);
            Pending p{Pending::Binary, t.pos};
            p.text = b.text;
            p.op = b.op;
            p.precedence = b.precedence;
            p.right = b.right;
            stack_.push_back(p);
            return true;
          }
        break;
      case Tok::Question: {
        pop_while(0, true);  // every operator: the condition is complete
        make_boolean(t.pos);
        Pending p{Pending::Question, t.pos};
        p.jump = emit({Op::JumpIfFalse}, 1);
        stack_.push_back(p);
        return true;
      }
      case Tok::Colon: {
        close_colons();
        if (stack_.empty() || stack_.back().kind != Pending::Question)
          throw SyntaxError{"':' without a '?' before it", t.pos};
        Pending p = stack_.back();
        stack_.pop_back();
        p.kind = Pending::Colon;
        p.then_boolean = types_.back();
        pop_types(1);  // the else branch starts where the then branch did
        const int jump_if_false = p.jump;
        p.jump = emit({Op::Jump}, 0);
        code_[jump_if_false].arg = static_cast<int>(code_.size());
        stack_.push_back(p);
        return true;
      }
      case Tok::Comma: {
        close_colons();
        if (!stack_.empty() && stack_.back().kind == Pending::Question)
          throw SyntaxError{"'?' without its ':'", stack_.back().pos};
        if (stack_.empty() || stack_.back().kind != Pending::Call) {
          if (!inside_parentheses()) {
            int values = 1, depth = 0;
            for (const Token& k : tokens) {
              depth += k.kind == Tok::Open ? 1 : k.kind == Tok::Close ? -1 : 0;
              if (k.kind == Tok::Comma && depth == 0) ++values;
            }
            throw SyntaxError{"gives " + std::to_string(values) + " values, not one", t.pos};
          }
          throw SyntaxError{"unexpected ','", t.pos};
        }
        ++stack_.back().argc;
        return true;
      }
      case Tok::Close: {
        close_colons();
        if (stack_.empty()) throw SyntaxError{"')' without a '(' before it", t.pos};
        if (stack_.back().kind == Pending::Question)
          throw SyntaxError{"'?' without its ':'", stack_.back().pos};
        const Pending p = stack_.back();
        stack_.pop_back();
        if (p.kind == Pending::Call) call(p);
        return false;
      }
      case Tok::End: {
        close_colons();
        if (!stack_.empty()) {
          const Pending& p = stack_.back();
          throw SyntaxError{
              p.kind == Pending::Question ? "'?' without its ':'" : "missing ')' for the '(' here",
              p.pos};
        }
        return false;
      }
      default:
        break;
    }
    throw SyntaxError{"unexpected " + describe(t) + " after a value", t.pos};
  }

  bool inside_parentheses() const {
    for (const auto& p : stack_)
      if (p.kind == Pending::Paren || p.kind == Pending::Call) return true;
    return false;
  }

  static std::string describe(const Token& t) {
    switch (t.kind) {
      case Tok::Number:
        return "number";
      case Tok::Name:
        return "name \"" + t.text + "\"";
      case Tok::Operator:
        return "'" + t.text + "'";
      case Tok::Open:
        return "'('";
      case Tok::Close:
        return "')'";
      case Tok::Comma:
        return "','";
      case Tok::Question:
        return "'?'";
      case Tok::Colon:
        return "':'";
      case Tok::End:
        return "end";
    }
    return "token";
  }

  // Emits the operators above the nearest bracket or ternary marker that bind at least as
  // tightly as one of `precedence` (strictly more tightly when it is right-associative).
  void pop_while(int precedence, bool right) {
    while (!stack_.empty()) {
      const Pending& p = stack_.back();
      if (p.kind != Pending::Binary && p.kind != Pending::Prefix) break;
      if (p.precedence < precedence || (p.precedence == precedence && right)) break;
      const Pending q = p;
      stack_.pop_back();
      apply(q);
    }
  }

  // Ends every ternary whose else branch is complete (at ')', ',', ':' and the end).
  void close_colons() {
    for (;;) {
      pop_while(0, true);
      if (stack_.empty() || stack_.back().kind != Pending::Colon) return;
      const Pending p = stack_.back();
      stack_.pop_back();
      const bool else_boolean = types_.back();
      pop_types(1);
      push_type(p.then_boolean && else_boolean);
      code_[p.jump].arg = static_cast<int>(code_.size());
      // The matching JumpIfFalse was patched at ':'.
    }
  }

  void apply(const Pending& p) {
    if (p.kind == Pending::Prefix) {
      if (p.op == Op::Negate) {
        emit({Op::Negate}, 1);
        push_type(false);
      } else if (p.op == Op::Not) {
        make_boolean(p.pos);
        emit({Op::Not}, 1);
        push_type(true);
      }
      return;  // '+' changes nothing
    }
    const bool logical = p.op == Op::And || p.op == Op::Or;
    if (logical) make_boolean(p.pos);
    Instruction in{p.op};
    if (is_comparison(p.op))
      in.sw = add_switch(Rounding::None, std::string("'") + p.text + "'", p.pos);
    emit(in, 2);
    push_type(logical || is_comparison(p.op));
  }

  void call(const Pending& p) {
    const Function& f = *p.function;
    if (f.arity > 0 && p.argc != f.arity)
      throw SyntaxError{std::string(f.name) + "() takes " + std::to_string(f.arity) +
                            (f.arity == 1 ? " argument" : " arguments") + ", got " +
                            std::to_string(p.argc),
                        p.pos};
    Instruction in{f.op, p.argc};
    in.f1 = f.f1;
    in.f2 = f.f2;
    switch (f.op) {
      case Op::Min:
      case Op::Max:
        for (int k = 1; k < p.argc; ++k) {
          const int s = add_switch(Rounding::None, f.name, p.pos);
          if (in.sw < 0) in.sw = s;
        }
        break;
      case Op::Abs:
      case Op::Sign:
        in.sw = add_switch(Rounding::None, f.name, p.pos);
        break;
      default:
        if (rounding_of(f.op) != Rounding::None)
          in.sw = add_switch(rounding_of(f.op), f.name, p.pos);
    }
    emit(in, p.argc);
    push_type(false);
  }

  // A truth test of the top value, unless it is a boolean already.
  void make_boolean(int pos) {
    if (types_.back()) return;
    Instruction in{Op::Truth};
    in.sw = add_switch(Rounding::None, "truth", pos);
    emit(in, 1);
    push_type(true);
  }

  int add_switch(Rounding r, const std::string& what, int pos) {
    switches_.push_back({r, what + " at " + std::to_string(pos)});
    return static_cast<int>(switches_.size()) - 1;
  }

  void push_value(Instruction in) {
    emit(in, 0);
    push_type(false);
  }
  // Appends `in`, which pops `pops` values (and types); returns its index.
  int emit(Instruction in, int pops) {
    pop_types(pops);
    code_.push_back(in);
    return static_cast<int>(code_.size()) - 1;
  }
  void pop_types(int n) { types_.resize(types_.size() - static_cast<std::size_t>(n)); }
  void push_type(bool boolean) {
    types_.push_back(boolean);
    max_depth_ = std::max(max_depth_, static_cast<int>(types_.size()));
  }

  const std::string& expr_;
  const std::vector<Variable>& vars_;
  std::vector<Instruction>& code_;
  std::vector<SwitchInfo>& switches_;
  std::vector<Pending> stack_;
  std::vector<bool> types_;  // per value on the run-time stack: is it a boolean (0 or 1)
  int max_depth_ = 1;
};

// ---- Modes ----

// Sign switches: the three-way mode of d, d = 0 a mode of its own.
constexpr switching::Points kSign{0.0, 0.0, switching::Ties::Middle};

double integer_of(Rounding r, double d) {
  switch (r) {
    case Rounding::Floor:
      return std::floor(d);
    case Rounding::Ceil:
      return std::ceil(d);
    case Rounding::Round:
      return std::round(d);
    case Rounding::Fix:
      return std::trunc(d);
    case Rounding::Rint:
      return std::floor(d + 0.5);
    case Rounding::None:
      break;
  }
  return 0.0;
}

double mode_of(Rounding r, double d) {
  return r == Rounding::None ? kSign.mode_for(d, 0) : integer_of(r, d);
}

// False when mode m must be set again for d (a NaN d is evaluated exactly: any mode agrees).
bool agrees(Rounding r, double m, double d) {
  if (std::isnan(d)) return true;
  if (r == Rounding::None) return m == kSign.mode_for(d, 0);  // no cast: m may come from a file
  return !std::isfinite(d) || integer_of(r, d) == m;
}

// An integer mode's interval: q(d) = m for d in [lo, hi] (up to its ends).
void interval(Rounding r, double m, double& lo, double& hi) {
  switch (r) {
    case Rounding::Floor:
      lo = m, hi = m + 1;
      return;
    case Rounding::Ceil:
      lo = m - 1, hi = m;
      return;
    case Rounding::Fix:
      lo = m > 0 ? m : m - 1, hi = m < 0 ? m : m + 1;
      return;
    default:
      lo = m - 0.5, hi = m + 0.5;
      return;  // Round, Rint
  }
}

// (up, down) of a switch that is not reached, or whose d is not finite: constants on the side
// of its mode, which never cross.
void quiet_crossings(Rounding r, double m, double* g) {
  g[0] = r == Rounding::None && m > 0 ? 1.0 : -1.0;
  g[1] = r == Rounding::None && m < 0 ? -1.0 : 1.0;
}

// (up, down): d against the boundaries of mode m. Integers beyond 2^52 are every double: there
// floor(x) = x, and nothing is watched.
void crossings(Rounding r, double m, double d, double* g) {
  if (!std::isfinite(d) || (r != Rounding::None && !(std::fabs(m) < 0x1p52))) {
    quiet_crossings(r, m, g);
  } else if (r == Rounding::None) {
    kSign.zero_crossings(d, m, g);
  } else {
    double lo = 0, hi = 0;
    interval(r, m, lo, hi);
    g[0] = switching::tie(d - hi, -1.0);
    g[1] = switching::tie(d - lo, 1.0);
  }
}

// What a switch does with its mode, for each kind of evaluation; returns the mode to use.
struct Held {
  const double* m;
  double operator()(int s, Rounding, double) const { return m[s]; }
};
struct Exact {
  double operator()(int, Rounding r, double d) const { return mode_of(r, d); }
};
struct Crossings {
  const double* m;
  double* g;
  double operator()(int s, Rounding r, double d) const {
    crossings(r, m[s], d, g + 2 * s);
    return m[s];
  }
};
struct Update {
  double* m;
  double operator()(int s, Rounding r, double d) const { return m[s] = mode_of(r, d); }
};
struct Check {
  const double* m;
  bool stale = false;
  double operator()(int s, Rounding r, double d) {
    if (!agrees(r, m[s], d)) stale = true;
    return m[s];
  }
};

double truth(bool b) { return b ? 1.0 : 0.0; }

// A comparison from the sign mode of a - b.
double compare(Op op, double m) {
  switch (op) {
    case Op::Less:
      return truth(m < 0);
    case Op::LessEqual:
      return truth(m <= 0);
    case Op::Greater:
      return truth(m > 0);
    case Op::GreaterEqual:
      return truth(m >= 0);
    case Op::Equal:
      return truth(m == 0);
    default:
      return truth(m != 0);
  }
}

// The same comparison of the values themselves (when a - b is NaN: a NaN, or inf - inf).
double compare_exactly(Op op, double a, double b) {
  switch (op) {
    case Op::Less:
      return truth(a < b);
    case Op::LessEqual:
      return truth(a <= b);
    case Op::Greater:
      return truth(a > b);
    case Op::GreaterEqual:
      return truth(a >= b);
    case Op::Equal:
      return truth(a == b);
    default:
      return truth(a != b);
  }
}

}  // namespace

Program::Program(const std::string& expr, const std::vector<Variable>& variables) {
  stack_size_ = Compiler(expr, variables, code_, switches_).compile();
}

template <class Modes>
double Program::run(const double* vars, double* stack, Modes& mode) const {
  double* sp = stack;  // one past the top
  const int n = static_cast<int>(code_.size());
  for (int pc = 0; pc < n; ++pc) {
    const Instruction& in = code_[pc];
    switch (in.op) {
      case Op::Number:
        *sp++ = in.value;
        break;
      case Op::Variable:
        *sp++ = vars[in.arg];
        break;
      case Op::Negate:
        sp[-1] = -sp[-1];
        break;
      case Op::Add:
        --sp, sp[-1] += sp[0];
        break;
      case Op::Subtract:
        --sp, sp[-1] -= sp[0];
        break;
      case Op::Multiply:
        --sp, sp[-1] *= sp[0];
        break;
      case Op::Divide:
        --sp, sp[-1] /= sp[0];
        break;
      case Op::Power:
        --sp, sp[-1] = std::pow(sp[-1], sp[0]);
        break;
      case Op::Call1:
        sp[-1] = in.f1(sp[-1]);
        break;
      case Op::Call2:
        --sp, sp[-1] = in.f2(sp[-1], sp[0]);
        break;
      case Op::Sum:
      case Op::Average: {
        sp -= in.arg;
        double sum = 0;
        for (int k = 0; k < in.arg; ++k) sum += sp[k];
        *sp++ = in.op == Op::Sum ? sum : sum / in.arg;
        break;
      }
      case Op::Less:
      case Op::LessEqual:
      case Op::Greater:
      case Op::GreaterEqual:
      case Op::Equal:
      case Op::NotEqual: {
        --sp;
        const double d = sp[-1] - sp[0];
        sp[-1] = std::isnan(d) ? compare_exactly(in.op, sp[-1], sp[0])
                               : compare(in.op, mode(in.sw, Rounding::None, d));
        break;
      }
      case Op::Truth: {
        const double x = sp[-1];
        sp[-1] = truth(std::isnan(x) || mode(in.sw, Rounding::None, x) != 0);
        break;
      }
      case Op::Not:
        sp[-1] = truth(sp[-1] == 0);
        break;
      case Op::And:
        --sp, sp[-1] = truth(sp[-1] != 0 && sp[0] != 0);
        break;
      case Op::Or:
        --sp, sp[-1] = truth(sp[-1] != 0 || sp[0] != 0);
        break;
      case Op::Abs: {
        const double x = sp[-1];
        if (!std::isnan(x) && mode(in.sw, Rounding::None, x) < 0) sp[-1] = -x;
        break;
      }
      case Op::Sign: {
        const double x = sp[-1];
        if (!std::isnan(x)) sp[-1] = mode(in.sw, Rounding::None, x);
        break;
      }
      case Op::Min:
      case Op::Max: {
        sp -= in.arg;
        const bool min = in.op == Op::Min;
        double acc = sp[0];
        for (int k = 1; k < in.arg; ++k) {
          const double d = acc - sp[k];
          if (std::isnan(d)) {
            acc = min ? std::min(acc, sp[k]) : std::max(acc, sp[k]);  // muParser's
          } else {
            const double m = mode(in.sw + k - 1, Rounding::None, d);
            if (min ? m > 0 : m < 0) acc = sp[k];
          }
        }
        *sp++ = acc;
        break;
      }
      case Op::Floor:
      case Op::Ceil:
      case Op::Round:
      case Op::Fix:
      case Op::Rint: {
        const Rounding r = rounding_of(in.op);
        const double x = sp[-1];
        sp[-1] = std::isfinite(x) ? mode(in.sw, r, x) : integer_of(r, x);
        break;
      }
      case Op::Mod:
      case Op::Rem: {
        --sp;
        const double a = sp[-1], b = sp[0];
        if (b != 0) {
          const Rounding r = rounding_of(in.op);
          const double d = a / b;
          sp[-1] = a - b * (std::isfinite(d) ? mode(in.sw, r, d) : integer_of(r, d));
        }
        break;  // mod(a, 0) = a
      }
      case Op::JumpIfFalse:
        if (*--sp == 0) pc = in.arg - 1;
        break;
      case Op::Jump:
        pc = in.arg - 1;
        break;
    }
  }
  return sp[-1];
}

double Program::value(const double* vars, const double* modes, double* stack) const {
  Held held{modes};
  return run(vars, stack, held);
}

double Program::exact(const double* vars, double* stack) const {
  Exact exact;
  return run(vars, stack, exact);
}

void Program::zero_crossings(const double* vars, const double* modes, double* stack,
                             double* g) const {
  for (std::size_t s = 0; s < switches_.size(); ++s)
    quiet_crossings(switches_[s].rounding, modes[s], g + 2 * s);  // for those not reached
  Crossings crossings{modes, g};
  run(vars, stack, crossings);
}

void Program::update(const double* vars, double* modes, double* stack) const {
  Update update{modes};
  run(vars, stack, update);
}

bool Program::stale(const double* vars, const double* modes, double* stack) const {
  Check check{modes};
  run(vars, stack, check);
  return check.stale;
}

}  // namespace blocksim::fcn
