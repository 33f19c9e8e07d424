#include "blocksim/design/options.hpp"

#include <algorithm>
#include <cmath>

namespace blocksim {

std::string option_flag(const ParamSpec& spec, const Json& defaults) {
  const bool negated = spec.kind == ParamKind::Boolean && defaults.at(spec.name) == true;
  std::string flag = (negated ? "--no-" : "--") + spec.name;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

std::string options_markdown(const std::vector<ParamSpec>& specs, const Json& defaults) {
  std::string out = "| option | CLI | default | meaning |\n|---|---|---|---|\n";
  for (const auto& s : specs) {
    const Json& d = defaults.at(s.name);
    std::string def;
    if (s.required)
      def = "required";
    else if (d.is_null() || (d.is_number() && std::isnan(d.get<double>())))  // NaN: unset
      def = "automatic";
    else if (d.is_string())
      def = d.get<std::string>().empty() ? "none" : "`" + d.get<std::string>() + "`";
    else
      def = "`" + d.dump() + "`";
    const std::string unit = s.unit.empty() ? "" : " [" + s.unit + "]";
    out += "| `" + s.name + "` | `" + option_flag(s, defaults) + "` | " + def + " | " + s.doc +
           unit + " |\n";
  }
  return out;
}

}  // namespace blocksim
