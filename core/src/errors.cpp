#include "blocksim/errors.hpp"

namespace blocksim {

Error::Error(std::string what, std::string hint) : what_(std::move(what)), hint_(std::move(hint)) {
  compose();
}

void Error::add_context(const std::string& where) {
  if (where.empty()) return;
  where_ = where_.empty() ? where : where + ": " + where_;
  compose();
}

void Error::compose() {
  message_ = where_.empty() ? what_ : where_ + ": " + what_;
  if (!hint_.empty()) message_ += ". Hint: " + hint_;
}

ParamError::ParamError(std::string param, std::string what, std::string hint)
    : Error(param.empty() ? what : "parameter \"" + param + "\": " + what, std::move(hint)),
      param_(std::move(param)) {}

SolverError::SolverError(std::string what, std::string hint, double time)
    : Error(std::move(what), std::move(hint)), time_(time) {}

std::string describe_block(const std::string& name, const std::string& type) {
  std::string s = "block \"" + name + "\"";
  if (!type.empty()) s += " (type " + type + ")";
  return s;
}

}  // namespace blocksim
