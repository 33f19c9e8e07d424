// Shared by the CLI commands (core/cli run, design/cli, ensemble/cli): option flags generated
// from an options table, and the default step time.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <string>
#include <vector>

#include "blocksim/design/options.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

// One flag per row of an options table; values() gives the JSON object of those given, for
// ParamTable::parse (which checks them and fills in the defaults).
class TableFlags {
 public:
  template <class P>
  TableFlags(CLI::App* cmd, const ParamTable<P>& table) : specs_(&table.specs()) {
    const Json defaults = table.to_json(P{});
    values_.resize(specs_->size());
    for (std::size_t i = 0; i < specs_->size(); ++i) {
      const ParamSpec& s = (*specs_)[i];
      Value& v = values_[i];
      if (s.kind == ParamKind::Vector || s.kind == ParamKind::Matrix ||
          s.kind == ParamKind::Strings)
        continue;  // no single flag value (the commands take these as --sim NAME=[...] or so)
      std::string help = s.doc + (s.unit.empty() ? "" : " [" + s.unit + "]");
      if (s.kind == ParamKind::Boolean) {
        v.negated = defaults.at(s.name) == true;
        v.option = cmd->add_flag(option_flag(s, defaults), v.flag, help);
        continue;
      }
      const Json& d = defaults.at(s.name);
      if (!s.required && !d.is_null() && !(d.is_string() && d.get<std::string>().empty()))
        help += " (default " + (d.is_string() ? d.get<std::string>() : d.dump()) + ")";
      v.option = cmd->add_option(option_flag(s, defaults), v.text, help);
      v.option->type_name(s.kind == ParamKind::String ? "TEXT" : "NUMBER");
      if (s.required) v.option->required();
    }
  }

  bool given(const std::string& name) const {
    for (std::size_t i = 0; i < specs_->size(); ++i)
      if ((*specs_)[i].name == name) return values_[i].option && values_[i].option->count() > 0;
    return false;
  }

  Json values() const {
    Json out = Json::object();
    for (std::size_t i = 0; i < specs_->size(); ++i) {
      const ParamSpec& s = (*specs_)[i];
      const Value& v = values_[i];
      if (!v.option || v.option->count() == 0) continue;
      if (s.kind == ParamKind::Boolean) {
        out[s.name] = !v.negated;
      } else if (s.kind == ParamKind::String) {
        out[s.name] = v.text;
      } else if (s.check.automatic && v.text == "auto") {
        out[s.name] = v.text;
      } else {
        char* end = nullptr;
        const double x = std::strtod(v.text.c_str(), &end);
        if (v.text.empty() || *end != '\0')
          throw ParamError(s.name, "must be a number, got \"" + v.text + "\"",
                           s.check.automatic ? "or \"auto\"" : "");
        out[s.name] = x;
      }
    }
    return out;
  }

 private:
  struct Value {
    CLI::Option* option = nullptr;
    std::string text;
    bool flag = false, negated = false;
  };
  const std::vector<ParamSpec>* specs_;
  std::vector<Value> values_;
};

// The diagram's only Step block when it has exactly one with a numeric "time" (the default
// t_step of the step metrics), else null.
inline const BlockEntry* only_step_block(const Diagram& d) {
  const BlockEntry* step = nullptr;
  int steps = 0;
  for (const auto& e : d.entries())
    if (e.type == "Step") step = (++steps == 1) ? &e : step;
  if (steps == 1 && step->params.contains("time") && step->params["time"].is_number()) return step;
  return nullptr;
}

}  // namespace blocksim
