#include "blocksim/block.hpp"

#include <cmath>
#include <sstream>

#include "blocksim/errors.hpp"

namespace blocksim {
namespace {
std::string num(double x) { return format_number(x); }
}  // namespace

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

int Block::add_input(std::string name, int width, bool optional) {
  if (width < 1)
    throw ParamError("width",
                     "must be >= 1, got " + std::to_string(width) + " (input \"" + name + "\")");
  if (input_index(name) >= 0) throw DiagramError("duplicate input port \"" + name + "\"");
  inputs_.push_back({std::move(name), width, optional});
  const int index = static_cast<int>(inputs_.size()) - 1;
  for (auto& o : outputs_)  // Feedthrough::all() means every input, whenever it is declared
    if (o.reads_all_inputs) o.feedthrough.push_back(index);
  return index;
}

int Block::add_output(std::string name, int width, Feedthrough ft) {
  if (width < 1)
    throw ParamError("width",
                     "must be >= 1, got " + std::to_string(width) + " (output \"" + name + "\")");
  if (output_index(name) >= 0) throw DiagramError("duplicate output port \"" + name + "\"");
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
  x0_.insert(x0_.end(), initial.begin(), initial.end());
  return offset;
}

int Block::add_discrete_states(const std::vector<double>& initial) {
  const int offset = num_discrete_states();
  xd0_.insert(xd0_.end(), initial.begin(), initial.end());
  return offset;
}

int Block::add_zero_crossing(std::string name, Crossing direction) {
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
