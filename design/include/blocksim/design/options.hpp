// The design tools' option tables (StepSpec, IdentifyOptions, DeovershootOptions: ParamTable<P>)
// as documentation: one Markdown table per options struct, which docs/design-tools.md contains
// verbatim (a test compares them), so that adding an option is one field plus one table row.
#pragma once

#include <string>
#include <vector>

#include "blocksim/params.hpp"

namespace blocksim {

// The CLI flag of an option: "--t-step" for "t_step"; "--no-fit" for a boolean "fit" whose
// default (in `defaults`, table.to_json(P{})) is true.
std::string option_flag(const ParamSpec& spec, const Json& defaults);
// | option | CLI | default | meaning |, one row per spec.
std::string options_markdown(const std::vector<ParamSpec>& specs, const Json& defaults);

}  // namespace blocksim
