#include "blocksim/errors.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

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

// A name quoted in a message, cut so a hostile file cannot make a huge message.
std::string cut(const std::string& x) { return x.size() <= 200 ? x : x.substr(0, 197) + "..."; }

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
    : Error(param.empty() ? what : "parameter \"" + cut(param) + "\": " + what, std::move(hint)),
      param_(std::move(param)) {}

SolverError::SolverError(std::string what, std::string hint, double time)
    : Error(std::move(what), std::move(hint)), time_(time) {}

Interrupted::Interrupted(std::string what, double time) : SolverError(std::move(what), "", time) {}

std::string describe_block(const std::string& name, const std::string& type) {
  // Names come from files: a 10 MB name must not become a 10 MB message.
  std::string s = "block \"" + cut(name) + "\"";
  if (!type.empty()) s += " (type " + cut(type) + ")";
  return s;
}

std::string format_number(double x, int precision) {
  if (std::isnan(x)) return "nan";  // never "-nan" (the sign of a NaN means nothing)
  std::ostringstream os;
  os.precision(precision);
  os << x;
  std::string s = os.str();
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string exp = s.substr(e + 1);  // "+13", "-06"
  const bool neg = !exp.empty() && exp[0] == '-';
  if (!exp.empty() && (exp[0] == '+' || exp[0] == '-')) exp.erase(0, 1);
  exp.erase(0, std::min(exp.find_first_not_of('0'), exp.size() - 1));
  return s.substr(0, e) + "e" + (neg ? "-" : "") + exp;
}

}  // namespace blocksim
