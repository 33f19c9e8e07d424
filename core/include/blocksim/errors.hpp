// The one error hierarchy of blocksim.
//
// Every message reads "where: what. Hint: hint". `where` grows outward as an error travels up
// (port -> block -> diagram -> file), so the final text names the innermost place first only once.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace blocksim {

class Result;

class Error : public std::exception {
 public:
  explicit Error(std::string what, std::string hint = "");
  const char* what() const noexcept override { return message_.c_str(); }

  const std::string& where() const { return where_; }
  const std::string& detail() const { return what_; }
  const std::string& hint() const { return hint_; }

  // Prefixes a location, e.g. add_context("block \"pid\" (type Pid)"). Rethrow with `throw;`.
  void add_context(const std::string& where);

 private:
  void compose();
  std::string where_, what_, hint_, message_;
};

// Topology: unknown block, type or port, width mismatch, driven twice, unconnected, loops.
class DiagramError : public Error {
 public:
  using Error::Error;
};

// A parameter has the wrong kind, is out of range, or is unknown. `param()` names it.
class ParamError : public Error {
 public:
  ParamError(std::string param, std::string what, std::string hint = "");
  const std::string& param() const { return param_; }

 private:
  std::string param_;
};

// The run failed. Holds the results logged up to the failure.
class SolverError : public Error {
 public:
  SolverError(std::string what, std::string hint, double time);
  double time() const { return time_; }
  // Results logged before the failure (never null once thrown by the simulator).
  const std::shared_ptr<const Result>& partial_result() const { return partial_; }
  void set_partial_result(std::shared_ptr<const Result> r) { partial_ = std::move(r); }

 private:
  double time_;
  std::shared_ptr<const Result> partial_;
};

// The run was stopped from outside: SimOptions::interrupt returned true (Ctrl-C in the CLI and in
// Python). Like every SolverError it holds the results logged up to the stop.
class Interrupted : public SolverError {
 public:
  Interrupted(std::string what, double time);
};

// `block "pid" (type Pid)`: the way every message names a block.
std::string describe_block(const std::string& name, const std::string& type);

// A number as messages print it: %g with `precision` significant digits and a short exponent
// (0.1, 1e-6, 1e13, inf, nan).
std::string format_number(double x, int precision = 6);

}  // namespace blocksim
