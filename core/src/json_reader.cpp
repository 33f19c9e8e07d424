#include "json_reader.hpp"

#include <cmath>
#include <iterator>
#include <unordered_map>
#include <vector>

namespace blocksim {
namespace {

// A character iterator that tells how far the parser has read: the position of SAX events.
class CountingIterator {
 public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* p, const char* base, std::size_t* read)
      : p_(p), base_(base), read_(read) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    ++p_;
    *read_ = static_cast<std::size_t>(p_ - base_);
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const CountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_;
  const char* base_;
  std::size_t* read_;
};

std::string shortened(const std::string& s) { return s.size() <= 60 ? s : s.substr(0, 57) + "..."; }

// Builds the DOM like nlohmann's own SAX DOM parser, with the checks above. Returning false
// stops the parse at once.
class StrictDomBuilder {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  StrictDomBuilder(Json& root, const std::string& text, const std::size_t& read)
      : root_(root), text_(text), read_(read) {}

  bool null() { return add(nullptr); }
  bool boolean(bool v) { return add(v); }
  bool number_integer(number_integer_t v) {
    constexpr number_integer_t limit = number_integer_t{1} << 53;
    if (v > limit || v < -limit) return big_integer(std::to_string(v));
    return add(v);
  }
  bool number_unsigned(number_unsigned_t v) {
    if (v > (number_unsigned_t{1} << 53)) return big_integer(std::to_string(v));
    return add(v);
  }
  bool number_float(number_float_t v, const string_t& text) {
    if (!std::isfinite(v))
      return fail("number " + shortened(text) + " is out of range (beyond +-1.8e308)");
    return add(v);
  }
  bool string(string_t& v) { return add(std::move(v)); }
  bool binary(binary_t&) { return fail("binary values are not JSON"); }
  bool start_object(std::size_t) {
    if (!open(Json::object())) return false;
    keys_.emplace_back();
    return true;
  }
  bool key(string_t& k) {
    auto& seen = keys_.back();
    const auto [it, fresh] = seen.emplace(k, read_);
    if (!fresh)
      return fail("duplicate key \"" + shortened(k) + "\" (first at " +
                  line_column(text_, it->second) + ")");
    key_ = std::move(k);
    return true;
  }
  bool end_object() {
    keys_.pop_back();
    stack_.pop_back();
    return true;
  }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_array() {
    stack_.pop_back();
    return true;
  }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& e) {
    // "[json.exception.parse_error.101] parse error at line 2, column 9: syntax error while
    // parsing object - ..." -> "syntax error while parsing object - ..."
    if (e.id == 406) {  // the parser's own range check of numbers
      error_ = {line_column(text_, position == 0 ? 0 : position - 1),
                "number " + shortened(last_token) + " is out of range (beyond +-1.8e308)"};
      return false;
    }
    std::string msg = e.what();
    const auto colon = msg.find(": ", msg.find("parse error"));
    if (colon != std::string::npos) msg = msg.substr(colon + 2);
    error_ = {line_column(text_, position == 0 ? 0 : position - 1), msg};
    return false;
  }

  bool failed() const { return !error_.what.empty(); }
  const JsonReadError& error() const { return error_; }

 private:
  bool big_integer(const std::string& digits) {
    return fail("integer " + shortened(digits) +
                " is beyond 2^53 and cannot be represented exactly; write it as a decimal "
                "number (e.g. 1e16) if an approximation is meant");
  }
  bool fail(const std::string& what) {
    error_ = {line_column(text_, read_ == 0 ? 0 : read_ - 1), what};
    return false;
  }
  // Places a scalar or a new container at the current position; returns a pointer to it.
  Json* place(Json&& v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Json& parent = *stack_.back();
    if (parent.is_array()) {
      parent.push_back(std::move(v));
      return &parent.back();
    }
    Json& slot = parent[key_];
    slot = std::move(v);
    return &slot;
  }
  bool add(Json&& v) {
    place(std::move(v));
    return true;
  }
  bool open(Json&& container) {
    if (static_cast<int>(stack_.size()) >= kMaxJsonDepth)
      return fail("JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    stack_.push_back(place(std::move(container)));
    return true;
  }

  Json& root_;
  const std::string& text_;
  const std::size_t& read_;
  std::vector<Json*> stack_;
  std::vector<std::unordered_map<std::string, std::size_t>> keys_;  // per open object
  std::string key_;
  JsonReadError error_;
};

}  // namespace

std::string line_column(const std::string& text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return std::to_string(line) + ":" + std::to_string(col);
}

bool read_json(const std::string& text, Json& out, JsonReadError& error) {
  std::size_t read = 0;
  const char* base = text.data();
  CountingIterator first(base, base, &read), last(base + text.size(), base, &read);
  Json root;
  StrictDomBuilder builder(root, text, read);
  const bool ok = Json::sax_parse(first, last, &builder);
  if (!ok || builder.failed()) {
    error =
        builder.failed() ? builder.error() : JsonReadError{line_column(text, read), "invalid JSON"};
    return false;
  }
  out = std::move(root);
  return true;
}

}  // namespace blocksim
