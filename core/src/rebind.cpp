#include "blocksim/rebind.hpp"

#include <map>

#include "blocksim/errors.hpp"
#include "expressions.hpp"
#include "suggest.hpp"

namespace blocksim {
namespace {

bool is_block_target(const std::string& target) { return target.find('.') != std::string::npos; }

}  // namespace

Rebinder::Rebinder(DiagramFile base, std::vector<std::string> targets, const Registry& registry,
                   std::function<void(Diagram&)> extend)
    : base_(std::move(base)),
      targets_(std::move(targets)),
      registry_(registry),
      extend_(std::move(extend)) {
  if (!base_.model) throw DiagramError("the diagram to rebind was not compiled", "");
  if (extend_) {
    extend_(base_.diagram);
    base_.model = std::make_shared<const Model>(base_.diagram, model_options(base_.options));
  }
  std::set<std::string> seen, swept;
  for (const auto& t : targets_) {
    if (!seen.insert(t).second) throw ParamError(t, "is set twice", "give each parameter once");
    if (is_block_target(t)) {
      const std::string block = t.substr(0, t.find('.'));
      const BlockEntry& e = base_.diagram.entry(block);  // unknown block: DiagramError, hint
      if (e.subsystem || e.params.is_null())
        throw ParamError(t, "a subsystem's or custom block's parameters cannot be set",
                         "set a diagram parameter instead");
      const std::string param = t.substr(t.find('.') + 1);
      if (!registry_.get(e.type).find(param)) {
        std::vector<std::string> names;
        for (const auto& s : registry_.get(e.type).params) names.push_back(s.name);
        throw ParamError(t, describe_block(block, e.type) + " has no parameter \"" + param + "\"",
                         suggestion_hint(param, names));
      }
      continue;
    }
    const Json* table =
        base_.source && base_.source->is_object() && base_.source->contains("parameters")
            ? &(*base_.source)["parameters"]
            : nullptr;
    if (!table || !table->is_object() || !table->contains(t)) {
      std::vector<std::string> names;
      for (auto it = base_.parameters.begin(); it != base_.parameters.end(); ++it)
        names.push_back(it.key());
      throw ParamError(
          t,
          base_.source ? "no diagram parameter of that name"
                       : "diagram parameters can only be set on a diagram loaded "
                         "from a file or a JSON document",
          base_.source ? suggestion_hint(t, names) : "set block parameters (\"block.param\")");
    }
    swept.insert(t);
    any_diagram_target_ = true;
  }
  if (swept.empty()) return;
  const Json& blocks = (*base_.source)["blocks"];
  for (const auto& [who, uses] : base_.parameter_uses) {
    bool uses_swept = false;
    for (const auto& s : swept) uses_swept = uses_swept || uses.count(s);
    if (!uses_swept) continue;
    if (who.rfind("simulation/", 0) == 0) {  // a setting: taken from the reloaded document
      reload_ = true;
      reloaded_settings_.push_back(who.substr(std::string("simulation/").size()));
      continue;
    }
    const int i = base_.diagram.entry_index(who);
    if (i < 0 || base_.diagram.entries()[static_cast<std::size_t>(i)].subsystem) {
      reload_ = true;  // a subsystem instance (or the settings as a whole)
      continue;
    }
    const BlockEntry& e = base_.diagram.entries()[static_cast<std::size_t>(i)];
    for (const auto& b : blocks)
      if (b.is_object() && b.value("name", "") == who)
        dependents_.push_back({who, &registry_.get(e.type), b.value("params", Json::object())});
  }
}

Rebinder::Case Rebinder::bind(const std::vector<Json>& values) const {
  if (values.size() != targets_.size())
    throw ParamError("", "a case has " + std::to_string(values.size()) + " values for " +
                             std::to_string(targets_.size()) + " parameters");
  if (reload_) {
    LoadOptions lo;
    for (std::size_t j = 0; j < values.size(); ++j)
      lo.overrides.push_back({targets_[j], values[j]});
    DiagramFile f = load_diagram_json(*base_.source, base_.origin, base_.base_dir, lo, registry_);
    if (extend_) {
      extend_(f.diagram);
      f.model = std::make_shared<const Model>(f.diagram, model_options(base_.options));
    }
    // The base's settings (which may differ from the file's: --sim, Python keywords), with the
    // settings that use a swept parameter as the document evaluates them now.
    const Json now = sim_option_table().to_json(f.options);
    Json changed = Json::object();
    for (const auto& k : reloaded_settings_) changed[k] = now.at(k);
    return {f.model, sim_options_from_json(changed, base_.options), true};
  }
  // The parameter table of this case: the document's entries with the swept ones replaced.
  DiagramParameters table;
  if (any_diagram_target_) {
    const Json& raw = (*base_.source)["parameters"];
    for (auto it = raw.begin(); it != raw.end(); ++it) table.define(it.key(), it.value());
  } else {
    for (auto it = base_.parameters.begin(); it != base_.parameters.end(); ++it)
      table.define(it.key(), it.value());
  }
  for (std::size_t j = 0; j < values.size(); ++j)
    if (!is_block_target(targets_[j])) table.define(targets_[j], values[j]);

  std::map<std::string, Json> changes;  // block -> its changed parameters
  for (const auto& d : dependents_) {
    Json& c = changes.emplace(d.name, Json::object()).first->second;
    for (auto it = d.given.begin(); it != d.given.end(); ++it) {
      try {
        c[it.key()] = evaluate_param(it.value(), d.type->find(it.key()), table);
      } catch (Error& e) {
        e.add_context(describe_block(d.name, d.type->name) + " parameter \"" + it.key() + "\"");
        throw;
      }
    }
  }
  for (std::size_t j = 0; j < values.size(); ++j) {
    const std::string& t = targets_[j];
    if (!is_block_target(t)) continue;
    const std::string block = t.substr(0, t.find('.')), param = t.substr(t.find('.') + 1);
    try {
      const ParamSpec* spec = registry_.get(base_.diagram.entry(block).type).find(param);
      changes[block][param] = evaluate_param(values[j], spec, table);
    } catch (Error& e) {
      e.add_context(t);
      throw;
    }
  }

  std::vector<std::pair<int, std::shared_ptr<const Block>>> swaps;
  for (const auto& [name, c] : changes) {
    const BlockEntry& e = base_.diagram.entry(name);
    Json params = e.params;
    for (auto it = c.begin(); it != c.end(); ++it) params[it.key()] = it.value();
    try {
      swaps.emplace_back(base_.model->find_block(name), registry_.get(e.type).create(params));
    } catch (Error& err) {
      err.add_context(describe_block(name, e.type));
      throw;
    }
  }
  if (auto m = base_.model->with_blocks(swaps)) return {m, base_.options, false};
  Diagram d = base_.diagram;  // the structure changes: compile this case's diagram
  for (const auto& [name, c] : changes) d.set_params(name, c, registry_);
  return {std::make_shared<const Model>(d, model_options(base_.options)), base_.options, true};
}

}  // namespace blocksim
