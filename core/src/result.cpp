#include "blocksim/result.hpp"

#include <algorithm>
#include <charconv>
#include <ostream>

#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"
#include "blocksim/params.hpp"
#include "suggest.hpp"

namespace blocksim {

bool Result::has(const std::string& name) const {
  for (const auto& s : series)
    if (s.name == name) return true;
  return false;
}

namespace {

const Series& find_series(const std::vector<Series>& list, const std::string& name,
                          const char* how) {
  for (const auto& s : list)
    if (s.name == name) return s;
  std::vector<std::string> names;
  for (const auto& s : list) names.push_back(s.name);
  throw DiagramError("signal \"" + name + "\" was not " + how, suggestion_hint(name, names));
}

void check_element(const Series& s, int k) {
  if (k < 0 || k >= s.width)
    throw DiagramError("signal \"" + s.name + "\" has width " + std::to_string(s.width) +
                       ", no element " + std::to_string(k));
}

}  // namespace

const Series& Result::get(const std::string& name) const {
  return find_series(series, name, "logged");
}

double Result::final_value(const std::string& name, int k) const {
  const Series& s = find_series(final_values, name, "recorded at the end (log_final)");
  check_element(s, k);
  return s.data[static_cast<std::size_t>(k)];
}

std::vector<double> Result::column(const std::string& name, int k) const {
  const Series& s = get(name);
  check_element(s, k);
  std::vector<double> out(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) out[i] = s.data[i * s.width + k];
  return out;
}

double Result::at(const std::string& name, double tq, int k) const {
  const auto col = column(name, k);
  if (col.empty()) throw Error("signal \"" + name + "\" has no samples");
  if (tq <= t.front()) return col.front();
  if (tq >= t.back()) return col.back();
  const auto it = std::upper_bound(t.begin(), t.end(), tq);
  const std::size_t i = static_cast<std::size_t>(it - t.begin());
  const double t0 = t[i - 1], t1 = t[i];
  if (t1 == t0) return col[i];
  return col[i - 1] + (col[i] - col[i - 1]) * (tq - t0) / (t1 - t0);
}

namespace {
// Shortest text that reads back to the same double.
void put(std::ostream& os, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  os.write(buf, r.ptr - buf);
}
}  // namespace

void Result::write_csv(std::ostream& os) const {
  os << "t";
  for (const auto& s : series) {
    if (s.width == 1) {
      os << ',' << s.name;
    } else {
      for (int k = 0; k < s.width; ++k) os << ',' << s.name << '[' << k << ']';
    }
  }
  os << '\n';
  for (std::size_t i = 0; i < t.size(); ++i) {
    put(os, t[i]);
    for (const auto& s : series)
      for (int k = 0; k < s.width; ++k) {
        os << ',';
        put(os, s.data[i * s.width + k]);
      }
    os << '\n';
  }
}

void Result::write_json(std::ostream& os) const {
  Json sig = Json::object();
  for (const auto& s : series) {
    Json col = Json::array();
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (s.width == 1) {
        col.push_back(s.data[i]);
      } else {
        col.push_back(
            std::vector<double>(s.data.begin() + i * s.width, s.data.begin() + (i + 1) * s.width));
      }
    }
    sig[s.name] = std::move(col);
  }
  Json ev = Json::array();
  for (const auto& e : events) ev.push_back({{"t", e.t}, {"block", e.block}, {"what", e.what}});
  Json st = {{"steps", stats.steps},
             {"rhs_evals", stats.rhs_evals},
             {"jac_evals", stats.jac_evals},
             {"root_evals", stats.root_evals},
             {"error_test_failures", stats.error_test_failures},
             {"nonlinear_iterations", stats.nonlinear_iterations},
             {"nonlinear_failures", stats.nonlinear_failures},
             {"zero_crossings", stats.zero_crossings},
             {"time_events", stats.time_events},
             {"sample_hits", stats.sample_hits},
             {"reinits", stats.reinits}};
  st["linear_solver"] = linear_solver;
  st["jacobian"] = jacobian;
  Json out = {{"t", t}, {"signals", sig}, {"events", ev}, {"stats", st}, {"ok", ok}};
  if (!ok) out["error"] = error;
  os << out.dump() << "\n";
}

void Result::write_csv(const std::string& path) const {
  OutputFile f(path);  // whole or not at all
  write_csv(f.stream());
  f.commit();
}

}  // namespace blocksim
