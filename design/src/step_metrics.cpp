#include "blocksim/design/step_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/blocks/step_info.hpp"
#include "common.hpp"

namespace blocksim {
namespace {

using design_detail::block_params;
using design_detail::unique_name;

// Points of dense output asked for across the two solver steps around a sampled extreme.
constexpr int kDensePoints = 65;

// The signal at every point StepInfo samples it (the start, every accepted step, both sides of
// every event), so that the extremes StepInfo found can be bracketed by their neighbours. The
// samples go to a buffer owned by one measurement: StepProbe::measure swaps a fresh sampler into
// the model it runs, so concurrent measurements of one model keep their samples apart.
class StepSampler : public Block {
 public:
  struct Samples {
    std::vector<double> t, u;
  };
  explicit StepSampler(std::shared_ptr<Samples> out) : out_(std::move(out)) {
    add_input("u");
    request_step_hook(/*reads_outputs=*/false);
  }
  void calc_output(const Context&, int, double*) const override {}
  void on_step_accepted(const Context& ctx, Work&) const override {
    if (!out_) return;  // the placeholder in the diagram, replaced for each measurement
    out_->t.push_back(ctx.time());
    out_->u.push_back(ctx.in(0));
  }
  std::unique_ptr<Work> make_work() const override { return std::make_unique<Work>(); }

 private:
  std::shared_ptr<Samples> out_;
};

// An extreme of s u at an interior sample: t[k-1] < t[k] < t[k+1], s u[k] above both neighbours.
struct Bracket {
  double lo = 0, hi = 0;
  bool ok = false;
};

// The sample of the largest s u (sign s = +-1) at t >= t_step, earliest on ties, and its
// neighbours when it is an interior local extreme of a smooth stretch (no event on either side).
Bracket bracket_extreme(const StepSampler::Samples& smp, double s, double t_step) {
  const std::size_t n = smp.t.size();
  std::size_t k = n;
  for (std::size_t i = 0; i < n; ++i)
    if (smp.t[i] >= t_step && (k == n || s * smp.u[i] > s * smp.u[k])) k = i;
  Bracket b;
  if (k == n || k == 0 || k + 1 >= n) return b;
  if (!(smp.t[k - 1] >= t_step) || !(smp.t[k - 1] < smp.t[k]) || !(smp.t[k] < smp.t[k + 1]))
    return b;
  if (!(s * smp.u[k] > s * smp.u[k - 1]) || !(s * smp.u[k] > s * smp.u[k + 1])) return b;
  b.lo = smp.t[k - 1];
  b.hi = smp.t[k + 1];
  b.ok = true;
  return b;
}

struct Extreme {
  double t = 0, u = 0;
};

// The extreme of s u over dense samples (t, u) of one bracket: the best sample, then the vertex of
// the parabola through it and its two neighbours (kept only when it is inside them and better).
Extreme refine_extreme(const std::vector<double>& t, const std::vector<double>& u, double s) {
  std::size_t j = 0;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (s * u[i] > s * u[j]) j = i;
  Extreme e{t[j], u[j]};
  if (j == 0 || j + 1 >= t.size()) return e;
  const double a = u[j - 1], b = u[j], c = u[j + 1];
  const double h = 0.5 * (t[j + 1] - t[j - 1]);
  const double curv = a - 2 * b + c;
  if (!(s * curv < 0)) return e;
  const double off = 0.5 * h * (a - c) / curv;
  if (!(std::fabs(off) <= h)) return e;
  const double v = b - 0.25 * (a - c) * off / h;
  if (s * v >= s * b) e = {t[j] + off, v};
  return e;
}

// The dense samples of `y` that lie in [lo, hi].
void slice(const Result& r, const std::string& y, double lo, double hi, std::vector<double>& t,
           std::vector<double>& u) {
  t.clear();
  u.clear();
  const auto col = r.column(y);
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] >= lo && r.t[i] <= hi) {
      t.push_back(r.t[i]);
      u.push_back(col[i]);
    }
}

void add_grid(std::vector<double>& times, const Bracket& b) {
  for (int i = 0; i < kDensePoints; ++i)
    times.push_back(b.lo + (b.hi - b.lo) * i / (kDensePoints - 1));
}

}  // namespace

Json to_json(const StepMetrics& m) {
  return {{"overshoot", m.overshoot},
          {"overshoot_percent", 100 * m.overshoot},
          {"peak", m.peak},
          {"t_peak", m.t_peak},
          {"rise_time", m.rise_time},
          {"settling_2", m.settling_2},
          {"settling_5", m.settling_5},
          {"undershoot", m.undershoot},
          {"steady_error", m.steady_error},
          {"settled_2", m.settled_2},
          {"settled_5", m.settled_5},
          {"final", m.final_value},
          {"initial", m.initial_value},
          {"t_step", m.t_step},
          {"t_end", m.t_end},
          {"runs", m.runs}};
}

// The rows StepSpec shares with StepInfo's parameters take the block's unit, doc and check.
const ParamTable<StepSpec>& StepSpec::table() {
  static const auto t = [] {
    ParamTable<StepSpec> out;
    auto like_step_info = [&out](const char* name, double StepSpec::*m) {
      for (const auto& s : StepInfo::param_table().specs())
        if (s.name == name) out.number(name, m, s.unit.c_str(), s.doc.c_str(), s.check);
    };
    like_step_info("final", &StepSpec::final_value);
    out.required();
    like_step_info("initial", &StepSpec::initial_value);
    like_step_info("t_step", &StepSpec::t_step);
    out.string("derivative", &StepSpec::derivative,
               "a signal carrying d(signal)/dt: the peak is located as its zero (else the "
               "largest sample, refined on the dense output)");
    like_step_info("band_2", &StepSpec::band_2);
    like_step_info("band_5", &StepSpec::band_5);
    like_step_info("rise_low", &StepSpec::rise_low);
    like_step_info("rise_high", &StepSpec::rise_high);
    return out;
  }();
  return t;
}

StepProbe::StepProbe(Diagram& g, const std::vector<std::string>& signals, const StepSpec& spec)
    : spec_(spec) {
  const std::string dsig =
      spec.derivative.empty() ? "" : g.port_name(g.output_ref(spec.derivative), true);
  const Json params = block_params("StepInfo", {{"final", spec.final_value},
                                                {"initial", spec.initial_value},
                                                {"t_step", spec.t_step},
                                                {"band_2", spec.band_2},
                                                {"band_5", spec.band_5},
                                                {"rise_low", spec.rise_low},
                                                {"rise_high", spec.rise_high}});
  for (const auto& signal : signals) {
    Probe p;
    p.signal = g.port_name(g.output_ref(signal), true);
    p.info = unique_name(g, "stepinfo");
    g.add("StepInfo", p.info, params);
    g.connect(p.signal, p.info + ".u");
    if (!dsig.empty()) {
      g.connect(dsig, p.info + ".u_dot");
    } else {
      p.sampler = unique_name(g, "stepinfo_samples");
      g.add_block(p.sampler, std::make_shared<StepSampler>(nullptr), "StepSampler");
      g.connect(p.signal, p.sampler + ".u");
    }
    probes_.push_back(std::move(p));
  }
}

std::vector<StepMetrics> StepProbe::measure(const Model& base, const SimOptions& options,
                                            Result* result) const {
  // Fresh samplers for this measurement, in a copy of the model that shares everything else.
  std::vector<std::shared_ptr<StepSampler::Samples>> samples(probes_.size());
  std::vector<std::pair<int, std::shared_ptr<const Block>>> samplers;
  for (std::size_t k = 0; k < probes_.size(); ++k)
    if (!probes_[k].sampler.empty()) {
      samples[k] = std::make_shared<StepSampler::Samples>();
      samplers.emplace_back(base.find_block(probes_[k].sampler),
                            std::make_shared<StepSampler>(samples[k]));
    }
  std::shared_ptr<const Model> own = samplers.empty() ? nullptr : base.with_blocks(samplers);
  const Model& model = own ? *own : base;

  // StepInfo's outputs are what it measured up to the end: only their final values are read.
  SimOptions o = options;
  for (const auto& p : probes_) {
    if (!o.log.empty()) o.log.push_back(p.signal);
    o.log_final.push_back(p.info);
  }
  // Both runs use the same model and StepInfo's step hook puts CVODE in one-step mode, where
  // the output grid does not change the steps: the second run retraces the first exactly.
  Result r = simulate(model, o);
  const StepSpec& spec = spec_;
  const double size = std::fabs(spec.final_value - spec.initial_value);
  const double s = spec.final_value >= spec.initial_value ? 1.0 : -1.0;
  std::vector<StepMetrics> out(probes_.size());
  std::vector<Bracket> peaks(probes_.size()), troughs(probes_.size());
  SimOptions o2 = options;
  o2.log.clear();
  o2.output_step = 0;
  o2.output_times.clear();
  o2.log_steps = false;
  o2.log_events = false;
  double t_last = -kInfinity;
  for (std::size_t k = 0; k < probes_.size(); ++k) {
    const std::string& name = probes_[k].info;
    auto last = [&](const char* port) { return r.final_value(name + "." + port); };
    StepMetrics& m = out[k];
    m.runs = 1;
    m.overshoot = last("overshoot");
    m.peak = last("peak");
    m.t_peak = last("t_peak");
    m.rise_time = last("rise_time");
    m.settling_2 = last("settling_2");
    m.settling_5 = last("settling_5");
    m.undershoot = last("undershoot");
    m.steady_error = last("steady_error");
    m.settled_2 = std::fabs(m.steady_error) <= spec.band_2 * size;
    m.settled_5 = std::fabs(m.steady_error) <= spec.band_5 * size;
    m.final_value = spec.final_value;
    m.initial_value = spec.initial_value;
    m.t_step = spec.t_step;
    m.t_end = r.final_time;
    // Without a derivative: the sampled extremes inside the run, refined on the dense output.
    if (!samples[k]) continue;
    peaks[k] = bracket_extreme(*samples[k], s, spec.t_step);
    troughs[k] = m.undershoot > 0 ? bracket_extreme(*samples[k], -s, spec.t_step) : Bracket{};
    for (const Bracket* b : {&peaks[k], &troughs[k]})
      if (b->ok) {
        add_grid(o2.output_times, *b);
        t_last = std::max(t_last, b->hi);
        if (std::find(o2.log.begin(), o2.log.end(), probes_[k].signal) == o2.log.end())
          o2.log.push_back(probes_[k].signal);
      }
  }
  if (!o2.output_times.empty()) {
    std::sort(o2.output_times.begin(), o2.output_times.end());
    // The run stops at the first step past the last bracket: progress() flags it after that
    // step is logged, and the interrupt check at the start of the next step throws Interrupted
    // with everything logged so far. Neither callback changes the steps.
    bool past = false;
    o2.progress = [&past, t_last](double t) { past = past || t >= t_last; };
    o2.interrupt = [&past, user = options.interrupt] { return past || (user && user()); };
    for (auto& smp : samples)
      if (smp) {
        smp->t.clear();
        smp->u.clear();
      }
    Result dense;
    try {
      dense = simulate(model, o2);
    } catch (const Interrupted& e) {
      if (!past || !e.partial_result()) throw;  // the caller's interrupt
      dense = *e.partial_result();
    }
    std::vector<double> t, u;
    for (std::size_t k = 0; k < probes_.size(); ++k) {
      StepMetrics& m = out[k];
      if (peaks[k].ok) {
        slice(dense, probes_[k].signal, peaks[k].lo, peaks[k].hi, t, u);
        const Extreme e = refine_extreme(t, u, s);
        m.peak = e.u;
        m.t_peak = e.t - spec.t_step;
        m.overshoot = std::max(0.0, s * (m.peak - spec.final_value)) / size;
      }
      if (troughs[k].ok) {
        slice(dense, probes_[k].signal, troughs[k].lo, troughs[k].hi, t, u);
        const Extreme e = refine_extreme(t, u, -s);
        m.undershoot = std::max(0.0, s * (spec.initial_value - e.u)) / size;
      }
      if (peaks[k].ok || troughs[k].ok) m.runs = 2;
    }
  }
  if (result) *result = std::move(r);
  return out;
}

StepMetrics measure_step(const Diagram& diagram, const SimOptions& options,
                         const std::string& signal, const StepSpec& spec, Result* result) {
  Diagram g = diagram;  // the copy shares the blocks (immutable; runs keep their state apart)
  const StepProbe probe(g, {signal}, spec);
  const Model model(g);
  return probe.measure(model, options, result).front();
}

StepMetrics measure_step(const DiagramFile& f, const std::string& signal, const StepSpec& spec,
                         Result* result) {
  return measure_step(f.diagram, f.options, signal, spec, result);
}

}  // namespace blocksim
