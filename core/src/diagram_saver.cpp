#include <sstream>

#include "blocksim/diagram_file.hpp"
#include "blocksim/files.hpp"

namespace blocksim {

Json diagram_to_json(const Diagram& d, const SimOptions* options, const std::string& description) {
  Json out = Json::object();
  out["version"] = kDiagramFormatVersion;
  if (!description.empty()) out["description"] = description;
  Json blocks = Json::array();
  for (const auto& e : d.entries()) {
    Json b = {{"name", e.name}, {"type", e.type}};
    if (e.subsystem) {
      b["diagram"] = diagram_to_json(*e.subsystem);
    } else if (e.params.is_null()) {
      throw DiagramError(describe_block(e.name, e.type) +
                             ": was added as a C++ object and has no parameters to save",
                         "register its type (Registry::add) and add it by type name");
    } else {
      b["params"] = e.params;
    }
    blocks.push_back(std::move(b));
  }
  out["blocks"] = std::move(blocks);
  Json cs = Json::array();
  for (const auto& c : d.connections())
    cs.push_back(Json::array({d.port_name(c.from, true), d.port_name(c.to, false)}));
  out["connections"] = std::move(cs);
  if (options) {
    out["simulation"] = sim_options_to_json(*options);
  }
  return out;
}

void save_diagram_file(const std::string& path, const Diagram& diagram, const SimOptions* options,
                       const std::string& description) {
  write_text_file(path, diagram_to_json(diagram, options, description).dump(2) + "\n");
}

namespace {

std::string dot_id(const std::string& path) {
  std::string s = "\"" + path + "\"";
  return s;
}

void dot_body(const Diagram& d, const std::string& prefix, std::ostringstream& os, int indent) {
  const std::string pad(indent, ' ');
  for (const auto& e : d.entries()) {
    const std::string id = prefix + e.name;
    if (e.subsystem) {
      os << pad << "subgraph \"cluster_" << id << "\" {\n"
         << pad << "  label=\"" << e.name << " (Subsystem)\";\n";
      dot_body(*e.subsystem, id + "/", os, indent + 2);
      os << pad << "}\n";
      continue;
    }
    std::string ins, outs;
    for (const auto& p : e.block->inputs())
      ins += (ins.empty() ? "" : "|") + ("<i_" + p.name + "> " + p.name);
    for (const auto& p : e.block->outputs())
      outs += (outs.empty() ? "" : "|") + ("<o_" + p.name + "> " + p.name);
    os << pad << dot_id(id) << " [label=\"{{" << ins << "}|" << e.name << "\\n"
       << e.type << "|{" << outs << "}}\"];\n";
  }
  for (const auto& c : d.connections()) {
    const auto& src = d.entry(c.from.block);
    const auto& dst = d.entry(c.to.block);
    auto end = [&](const BlockEntry& e, int port, bool out) {
      if (e.subsystem) {  // edges end at the inner Inport/Outport block
        const auto names = out ? e.subsystem->outports() : e.subsystem->inports();
        return dot_id(prefix + e.name + "/" + names[port]);
      }
      const std::string pname = out ? e.block->outputs()[port].name : e.block->inputs()[port].name;
      return dot_id(prefix + e.name) + ":" + (out ? "o_" : "i_") + pname;
    };
    os << pad << end(src, c.from.port, true) << " -> " << end(dst, c.to.port, false) << ";\n";
  }
}

}  // namespace

std::string diagram_to_dot(const Diagram& d) {
  std::ostringstream os;
  os << "digraph blocksim {\n  rankdir=LR;\n  node [shape=record, fontname=\"Helvetica\", "
        "fontsize=10];\n";
  dot_body(d, "", os, 2);
  os << "}\n";
  return os.str();
}

}  // namespace blocksim
