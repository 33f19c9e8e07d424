#include "blocksim/block.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"

namespace blocksim {
namespace {
std::string num(double x) { return format_number(x); }
}  // namespace

void check_port_width(int width, const std::string& port) {
  if (width < 1 || width > kMaxPortWidth)
    throw ParamError("width", "must be in [1, " + num(kMaxPortWidth) + "], got " +
                                  std::to_string(width) + (port.empty() ? "" : " (" + port + ")"));
}

int Block::input_index(std::string_view name) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].name == name) return static_cast<int>(i);
  return -1;
}

int Block::output_index(std::string_view name) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    if (outputs_[i].name == name) return static_cast<int>(i);
  return -1;
}

void Block::calc_derivatives(const Context&, double*) const {}
void Block::calc_zero_crossings(const Context&, double*) const {}
void Block::on_zero_crossing(int, bool, EventContext&) const {}
double Block::next_time_event(const Context&) const { return kInfinity; }
void Block::on_time_event(EventContext&) const {}
void Block::on_sample_hit(int, EventContext&) const {}
void Block::initialize(EventContext&) const {}
void Block::on_step_accepted(const Context&, Work&) const {}
std::unique_ptr<Work> Block::make_work() const { return nullptr; }
bool Work::save(std::vector<double>&) const { return false; }
bool Work::restore(const double*, std::size_t) { return false; }
void Block::calc_partials(const Context&, double*) const {}

void Block::declare_file_read(std::string path, std::string param) {
  if (path.empty()) throw ParamError(param, "must not be empty");
  if (path.find('\0') != std::string::npos) throw ParamError(param, "contains a NUL byte");
  files_.push_back({std::move(path), std::move(param), false});
}

void Block::declare_file_written(std::string name, std::string param) {
  const std::string why = relative_name_problem(name);
  if (!why.empty())
    throw ParamError(param, "\"" + excerpt(name, 200) + "\" " + why,
                     "files a diagram writes are named relative to the output folder the user "
                     "chooses (--out-dir, out_dir=), without \"..\"");
  files_.push_back({std::move(name), std::move(param), true});
}

std::vector<Partial> Block::jacobian_pattern() const {
  if (declares_pattern_) return partials_;
  std::vector<Partial> all;
  const int nx = num_states();
  auto depends_on_all = [&](int of_port, int of_index, const std::vector<int>& inputs) {
    for (int j = 0; j < nx; ++j) all.push_back({of_port, of_index, -1, j});
    for (int q : inputs)
      for (int k = 0; k < inputs_[q].width; ++k) all.push_back({of_port, of_index, q, k});
  };
  std::vector<int> every_input;
  for (std::size_t q = 0; q < inputs_.size(); ++q) every_input.push_back(static_cast<int>(q));
  for (int i = 0; i < nx; ++i) depends_on_all(-1, i, every_input);
  for (std::size_t p = 0; p < outputs_.size(); ++p)
    for (int k = 0; k < outputs_[p].width; ++k)
      depends_on_all(static_cast<int>(p), k, outputs_[p].feedthrough);
  return all;
}

long long Block::jacobian_pattern_size() const {
  if (declares_pattern_) return static_cast<long long>(partials_.size());
  long long input_elements = 0;
  for (const auto& in : inputs_) input_elements += in.width;
  const long long nx = num_states();
  long long n = nx * (nx + input_elements);
  for (const auto& out : outputs_) {
    long long feedthrough = nx;
    for (int q : out.feedthrough) feedthrough += inputs_[q].width;
    n += out.width * feedthrough;
  }
  return n;
}

int Block::declare_partial(Of of, Wrt wrt) {
  auto fail = [](const std::string& what) {
    throw DiagramError("declare_partial: " + what,
                       "declare ports and states before the partials that name them");
  };
  const int n_out = static_cast<int>(outputs_.size()), n_in = static_cast<int>(inputs_.size());
  if (of.port < -1 || of.port >= n_out) fail("no output port " + std::to_string(of.port));
  const int of_size = of.port < 0 ? num_states() : outputs_[of.port].width;
  if (of.index < 0 || of.index >= of_size)
    fail((of.port < 0 ? "no derivative " : "no element ") + std::to_string(of.index));
  if (wrt.port < -1 || wrt.port >= n_in) fail("no input port " + std::to_string(wrt.port));
  const int wrt_size = wrt.port < 0 ? num_states() : inputs_[wrt.port].width;
  if (wrt.index < 0 || wrt.index >= wrt_size)
    fail((wrt.port < 0 ? "no state " : "no input element ") + std::to_string(wrt.index));
  if (of.port >= 0 && wrt.port >= 0) {
    const auto& ft = outputs_[of.port].feedthrough;
    if (std::find(ft.begin(), ft.end(), wrt.port) == ft.end())
      fail("output \"" + outputs_[of.port].name + "\" reads input \"" + inputs_[wrt.port].name +
           "\", which is not in its feedthrough");
  }
  declares_pattern_ = true;
  count_elements(1, "Jacobian entry");
  partials_.push_back({of.port, of.index, wrt.port, wrt.index});
  return static_cast<int>(partials_.size()) - 1;
}

int Block::declare_diagonal(Of of, Wrt wrt, int count) {
  const int first = static_cast<int>(partials_.size());
  for (int k = 0; k < count; ++k)
    declare_partial({of.port, of.index + k}, {wrt.port, wrt.index + k});
  declares_pattern_ = true;
  return first;
}

void Block::count_elements(long count, const std::string& what) {
  if (count > kMaxBlockElements - elements_)
    throw DiagramError("the block declares more than " + std::to_string(kMaxBlockElements) +
                           " elements (port widths, states, zero crossings and Jacobian "
                           "entries together) at " +
                           what,
                       "reduce its width or its number of inputs, or split it into blocks");
  elements_ += count;
}

int Block::add_input(std::string name, int width, bool optional) {
  check_port_width(width, "input \"" + name + "\"");
  if (input_index(name) >= 0) throw DiagramError("duplicate input port \"" + name + "\"");
  count_elements(width, "input \"" + name + "\"");
  inputs_.push_back({std::move(name), width, optional});
  const int index = static_cast<int>(inputs_.size()) - 1;
  for (auto& o : outputs_)  // Feedthrough::all() means every input, whenever it is declared
    if (o.reads_all_inputs) o.feedthrough.push_back(index);
  return index;
}

int Block::add_output(std::string name, int width, Feedthrough ft) {
  check_port_width(width, "output \"" + name + "\"");
  if (output_index(name) >= 0) throw DiagramError("duplicate output port \"" + name + "\"");
  count_elements(width, "output \"" + name + "\"");
  std::vector<int> ports;
  if (ft.is_all()) {
    for (std::size_t i = 0; i < inputs_.size(); ++i) ports.push_back(static_cast<int>(i));
  } else {
    for (int p : ft.ports()) {
      if (p < 0 || p >= static_cast<int>(inputs_.size()))
        throw DiagramError("output \"" + name + "\" declares feedthrough from input " +
                               std::to_string(p) + ", which does not exist",
                           "declare inputs before the outputs that read them");
      ports.push_back(p);
    }
  }
  outputs_.push_back({std::move(name), width, std::move(ports), ft.is_all()});
  return static_cast<int>(outputs_.size()) - 1;
}

int Block::add_states(const std::vector<double>& initial) {
  const int offset = num_states();
  count_elements(static_cast<long>(initial.size()), "its states");
  x0_.insert(x0_.end(), initial.begin(), initial.end());
  return offset;
}

int Block::add_discrete_states(const std::vector<double>& initial) {
  const int offset = num_discrete_states();
  count_elements(static_cast<long>(initial.size()), "its discrete states");
  xd0_.insert(xd0_.end(), initial.begin(), initial.end());
  return offset;
}

int Block::add_zero_crossing(std::string name, Crossing direction) {
  count_elements(1, "zero crossing \"" + name + "\"");
  zero_crossings_.push_back({std::move(name), direction});
  return static_cast<int>(zero_crossings_.size()) - 1;
}

int Block::add_sample_time(double period, double offset) {
  if (!(period > 0) || !std::isfinite(period))
    throw ParamError("sample_time", "must be > 0, got " + num(period));
  if (!(offset >= 0) || !std::isfinite(offset))
    throw ParamError("offset", "must be >= 0, got " + num(offset));
  sample_times_.push_back({period, offset});
  return static_cast<int>(sample_times_.size()) - 1;
}

}  // namespace blocksim
