// Simulation settings as JSON ("simulation" in a diagram file, Python keyword arguments, the
// CLI): one parser, so every front end accepts and rejects the same values.
#include <algorithm>
#include <cmath>

#include "blocksim/diagram_file.hpp"
#include "suggest.hpp"

namespace blocksim {

Json sim_options_to_json(const SimOptions& o) {
  Json s = Json::object();
  s["t_start"] = o.t_start;
  s["t_end"] = o.t_end;
  s["solver"] = o.method == Method::Bdf ? "bdf" : "adams";
  s["rtol"] = o.rtol;
  s["atol"] = o.atol;
  if (o.max_step > 0) s["max_step"] = o.max_step;
  if (o.initial_step > 0) s["initial_step"] = o.initial_step;
  s["max_steps"] = o.max_steps;
  if (o.output_step > 0) s["output_step"] = o.output_step;
  if (!o.output_times.empty()) s["output_times"] = o.output_times;
  if (o.log_steps) s["log_steps"] = true;
  if (o.log_events) s["log_events"] = true;
  s["max_consecutive_events"] = o.max_consecutive_events;
  if (o.max_samples != SimOptions{}.max_samples) s["max_samples"] = o.max_samples;
  if (o.timeout > 0) s["timeout"] = o.timeout;
  return s;
}

const std::vector<std::string>& sim_option_names() {
  static const std::vector<std::string> names = {"t_start",
                                                 "t_end",
                                                 "solver",
                                                 "rtol",
                                                 "atol",
                                                 "max_step",
                                                 "initial_step",
                                                 "max_steps",
                                                 "output_step",
                                                 "output_times",
                                                 "log_steps",
                                                 "log_events",
                                                 "max_consecutive_events",
                                                 "max_samples",
                                                 "timeout",
                                                 "log"};
  return names;
}

namespace {

// A positive whole number that may exceed int (max_samples).
long to_count(const std::string& name, const Json& v) {
  if (!v.is_number() || v.is_boolean())
    throw ParamError(name, "expected a positive integer, got " + std::string(v.type_name()));
  const double x = v.get<double>();
  if (!(x >= 1) || x != std::floor(x) || x > 1e15)
    throw ParamError(name, "expected an integer in [1, 1e15], got " + v.dump());
  return static_cast<long>(x);
}

void apply(const std::string& k, const Json& v, SimOptions& o) {
  auto number = [&] { return param_value::to_number(k, v, {}); };
  if (k == "t_start")
    o.t_start = number();
  else if (k == "t_end")
    o.t_end = number();
  else if (k == "rtol")
    o.rtol = number();
  else if (k == "atol")
    o.atol = number();
  else if (k == "max_step")
    o.max_step = number();
  else if (k == "initial_step")
    o.initial_step = number();
  else if (k == "output_step")
    o.output_step = number();
  else if (k == "timeout")
    o.timeout = param_value::to_number(k, v, check::nonnegative());
  else if (k == "max_steps")
    o.max_steps = param_value::to_integer(k, v, check::at_least(1));
  else if (k == "max_consecutive_events")
    o.max_consecutive_events = param_value::to_integer(k, v, check::at_least(1));
  else if (k == "max_samples")
    o.max_samples = to_count(k, v);
  else if (k == "output_times")
    o.output_times = param_value::to_vector(k, v, {});
  else if (k == "log_steps")
    o.log_steps = param_value::to_boolean(k, v);
  else if (k == "log_events")
    o.log_events = param_value::to_boolean(k, v);
  else if (k == "solver") {
    const std::string m = param_value::to_string(k, v, check::one_of({"bdf", "adams"}));
    o.method = m == "bdf" ? Method::Bdf : Method::Adams;
  } else if (k == "log") {
    if (!v.is_array()) throw ParamError(k, "must be an array of \"block.port\" names");
    o.log.clear();
    for (const auto& x : v) o.log.push_back(param_value::to_string(k, x, {}));
  }
}

}  // namespace

SimOptions sim_options_from_json(const Json& s, SimOptions o) {
  if (!s.is_object()) throw ParamError("simulation", "settings must be an object");
  const auto& names = sim_option_names();
  for (auto it = s.begin(); it != s.end(); ++it) {
    const std::string& k = it.key();
    const Json& v = it.value();
    if (std::find(names.begin(), names.end(), k) == names.end()) {
      ParamError e(k, "unknown setting", suggestion_hint(k, names));
      e.add_context("simulation");
      throw e;
    }
    try {
      apply(k, v, o);
    } catch (ParamError& e) {
      e.add_context("simulation");  // the loader reports detail() at /simulation/<k> instead
      throw;
    }
  }
  return o;
}

}  // namespace blocksim
