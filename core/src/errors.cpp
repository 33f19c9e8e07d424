#include "blocksim/errors.hpp"

namespace blocksim {
namespace {

// Messages quote user input (file contents, names): keep them valid UTF-8 and printable, so that
// a terminal, a log or Python's str() never chokes on them. Bad bytes become \xNN.
std::string printable(const std::string& s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t len = c < 0x80         ? 1
                      : (c >> 5) == 6  ? 2
                      : (c >> 4) == 14 ? 3
                      : (c >> 3) == 30 ? 4
                                       : 0;
    bool ok = len > 0 && i + len <= s.size();
    for (std::size_t k = 1; ok && k < len; ++k)
      ok = (static_cast<unsigned char>(s[i + k]) >> 6) == 2;
    if (ok && len == 1 && c < 0x20 && c != '\n' && c != '\t') ok = false;
    if (!ok) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
      ++i;
      continue;
    }
    out.append(s, i, len);
    i += len;
  }
  return out;
}

}  // namespace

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
  message_ = printable(message_);
}

ParamError::ParamError(std::string param, std::string what, std::string hint)
    : Error(param.empty() ? what : "parameter \"" + param + "\": " + what, std::move(hint)),
      param_(std::move(param)) {}

SolverError::SolverError(std::string what, std::string hint, double time)
    : Error(std::move(what), std::move(hint)), time_(time) {}

Interrupted::Interrupted(std::string what, double time) : SolverError(std::move(what), "", time) {}

std::string describe_block(const std::string& name, const std::string& type) {
  std::string s = "block \"" + name + "\"";
  if (!type.empty()) s += " (type " + type + ")";
  return s;
}

}  // namespace blocksim
