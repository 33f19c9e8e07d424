#include "blocksim/diagram.hpp"

#include <algorithm>
#include <cctype>

#include "blocksim/subsystem.hpp"
#include "suggest.hpp"

namespace blocksim {
namespace {

std::vector<std::string> port_names(const Block& b, bool output) {
  std::vector<std::string> out;
  if (output)
    for (const auto& p : b.outputs()) out.push_back(p.name);
  else
    for (const auto& p : b.inputs()) out.push_back(p.name);
  return out;
}

std::string list(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

}  // namespace

bool is_valid_block_name(const std::string& name) {
  if (name.empty() || name.size() > 200) return false;
  if (!(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

const Block& Diagram::insert(BlockEntry e) {
  if (!is_valid_block_name(e.name))
    throw DiagramError("invalid block name \"" + e.name.substr(0, 60) + "\"",
                       "use letters, digits and '_', starting with a letter or '_'");
  if (has_block(e.name))
    throw DiagramError("duplicate block name \"" + e.name + "\"", "block names must be unique");
  if (e.subsystem && e.subsystem->depth() + 1 > kMaxSubsystemDepth)
    throw DiagramError("subsystems nested deeper than " + std::to_string(kMaxSubsystemDepth),
                       "flatten some levels of the hierarchy");
  entries_.push_back(std::move(e));
  index_entry(entries_.size() - 1);
  return *entries_.back().block;
}

void Diagram::index_entry(std::size_t i) {
  const BlockEntry& e = entries_[i];
  index_[e.name] = i;
  drivers_.emplace_back(e.block->inputs().size(), -1);
  int position = -1;
  if (!e.subsystem && dynamic_cast<const Inport*>(e.block.get())) {
    position = static_cast<int>(inports_.size());
    inports_.push_back(e.name);
  } else if (!e.subsystem && dynamic_cast<const Outport*>(e.block.get())) {
    position = static_cast<int>(outports_.size());
    outports_.push_back(e.name);
  }
  port_position_.push_back(position);
  if (e.subsystem) depth_ = std::max(depth_, e.subsystem->depth() + 1);
}

void Diagram::rebuild_indexes() {
  index_.clear();
  drivers_.clear();
  inports_.clear();
  outports_.clear();
  port_position_.clear();
  depth_ = 0;
  for (std::size_t i = 0; i < entries_.size(); ++i) index_entry(i);
  for (std::size_t k = 0; k < connections_.size(); ++k) {
    const PortRef& to = connections_[k].to;
    drivers_[index_.at(to.block)][to.port] = static_cast<int>(k);
  }
}

const Block& Diagram::add(const std::string& type, const std::string& name, const Json& params,
                          const Registry& registry) {
  BlockEntry e;
  e.name = name;
  e.type = type;
  try {
    const BlockType& t = registry.get(type);
    e.type = t.name;  // an alias ("TransferFcn") is stored as the type's own name
    e.params = t.normalize(params);
    e.block = t.create(params);
  } catch (Error& err) {
    err.add_context(describe_block(name, type));
    throw;
  }
  return insert(std::move(e));
}

const Block& Diagram::add_block(const std::string& name, std::shared_ptr<const Block> block,
                                const std::string& type) {
  if (!block) throw DiagramError(describe_block(name, type) + ": null block");
  BlockEntry e;
  e.name = name;
  e.type = type;
  e.block = std::move(block);
  return insert(std::move(e));
}

const Block& Diagram::add_subsystem(const std::string& name, const Diagram& inner) {
  auto copy = std::make_shared<const Diagram>(inner);
  BlockEntry e;
  e.name = name;
  e.type = Subsystem::kType;
  e.subsystem = copy;
  e.block = std::make_shared<Subsystem>(*copy);
  return insert(std::move(e));
}

int Diagram::entry_index(const std::string& name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? -1 : static_cast<int>(it->second);
}

int Diagram::port_position(const std::string& name) const {
  const int i = entry_index(name);
  return i < 0 ? -1 : port_position_[i];
}

const BlockEntry& Diagram::entry(const std::string& name) const {
  auto it = index_.find(name);
  if (it == index_.end()) {
    std::vector<std::string> names;  // the first few thousand: a hint, not a listing
    const std::size_t n =
        suggestions_available() ? std::min<std::size_t>(entries_.size(), 5000) : 0;
    for (std::size_t i = 0; i < n; ++i) names.push_back(entries_[i].name);
    throw DiagramError("unknown block \"" + name.substr(0, 60) + "\"",
                       n ? suggestion_hint(name, names) : "");
  }
  return entries_[it->second];
}

PortRef Diagram::parse(const std::string& text, bool output) const {
  const char* dir = output ? "output" : "input";
  const auto dot = text.rfind('.');
  const std::string block = dot == std::string::npos ? text : text.substr(0, dot);
  const BlockEntry& e = entry(block);
  const auto names = port_names(*e.block, output);
  if (dot == std::string::npos) {
    if (names.size() != 1)
      throw DiagramError(describe_block(block, e.type) + ": has " + std::to_string(names.size()) +
                             " " + dir + " ports, name one",
                         "write \"" + block + ".port\"; " + dir + "s: " + list(names));
    return {block, 0};
  }
  const std::string port = text.substr(dot + 1);
  const int idx = output ? e.block->output_index(port) : e.block->input_index(port);
  if (idx < 0) {
    std::string hint = suggestion_hint(port, names);
    if (hint.empty()) hint = std::string("it has no ") + dir + " ports";
    throw DiagramError(
        describe_block(block, e.type) + ": no " + dir + " port \"" + port.substr(0, 60) + "\"",
        hint);
  }
  return {block, idx};
}

PortRef Diagram::output_ref(const std::string& text) const { return parse(text, true); }
PortRef Diagram::input_ref(const std::string& text) const { return parse(text, false); }

std::string Diagram::port_name(const PortRef& ref, bool output) const {
  const Block& b = *entry(ref.block).block;
  return ref.block + "." + (output ? b.outputs()[ref.port].name : b.inputs()[ref.port].name);
}

void Diagram::connect(const std::string& from, const std::string& to) {
  connect(output_ref(from), input_ref(to));
}

void Diagram::connect(const PortRef& from, const PortRef& to) {
  const BlockEntry& src = entry(from.block);
  const BlockEntry& dst = entry(to.block);
  if (from.port < 0 || from.port >= static_cast<int>(src.block->outputs().size()))
    throw DiagramError(describe_block(from.block, src.type) + ": no output port " +
                       std::to_string(from.port));
  if (to.port < 0 || to.port >= static_cast<int>(dst.block->inputs().size()))
    throw DiagramError(describe_block(to.block, dst.type) + ": no input port " +
                       std::to_string(to.port));
  const std::string from_name = port_name(from, true), to_name = port_name(to, false);
  if (const Connection* c = driver_of(to))
    throw DiagramError("input " + to_name + " is driven twice: by " + port_name(c->from, true) +
                           " and by " + from_name,
                       "an input takes one signal; add a Sum to combine them");
  check_widths(*src.block, from, *dst.block, to);
  drivers_[entry_index(to.block)][to.port] = static_cast<int>(connections_.size());
  connections_.push_back({from, to});
}

void Diagram::remove(const std::string& name) { remove(std::vector<std::string>{name}); }

void Diagram::remove(const std::vector<std::string>& names) {
  std::vector<char> gone(entries_.size(), 0);
  for (const auto& name : names) {
    entry(name);  // throws "unknown block" with a hint, before anything changes
    gone[index_.at(name)] = 1;
  }
  auto removed = [&](const std::string& block) { return gone[index_.at(block)] != 0; };
  connections_.erase(std::remove_if(connections_.begin(), connections_.end(),
                                    [&](const Connection& c) {
                                      return removed(c.from.block) || removed(c.to.block);
                                    }),
                     connections_.end());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (!gone[i]) {
      if (kept != i) entries_[kept] = std::move(entries_[i]);  // a self-move would empty it
      ++kept;
    }
  entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(kept), entries_.end());
  rebuild_indexes();
}

std::string Diagram::disconnect(const std::string& to) {
  const PortRef input = input_ref(to);
  const Connection* c = driver_of(input);
  if (!c) {
    std::vector<std::string> driven;
    for (const auto& k : connections_)
      if (k.to.block == input.block) driven.push_back(port_name(k.to, false));
    throw DiagramError("input " + port_name(input, false) + " is not connected",
                       "connected inputs of " + input.block + ": " + list(driven));
  }
  const std::string from = port_name(c->from, true);
  connections_.erase(connections_.begin() + (c - connections_.data()));
  rebuild_indexes();
  return from;
}

void Diagram::disconnect(const std::string& from, const std::string& to) {
  const PortRef output = output_ref(from), input = input_ref(to);
  const Connection* c = driver_of(input);
  if (!c || c->from.block != output.block || c->from.port != output.port)
    throw DiagramError(
        "no connection " + port_name(output, true) + " -> " + port_name(input, false),
        c ? port_name(input, false) + " is driven by " + port_name(c->from, true)
          : port_name(input, false) + " is not connected");
  disconnect(to);
}

void Diagram::check_widths(const Block& src, const PortRef& from, const Block& dst,
                           const PortRef& to) const {
  const int wf = src.outputs()[from.port].width;
  const int wt = dst.inputs()[to.port].width;
  if (wf != wt)
    throw DiagramError("width mismatch connecting " + from.block + "." +
                           src.outputs()[from.port].name + " (width " + std::to_string(wf) +
                           ") to " + to.block + "." + dst.inputs()[to.port].name + " (width " +
                           std::to_string(wt) + ")",
                       "use Mux/Demux or set the blocks' widths to agree");
}

const Block& Diagram::set_params(const std::string& name, const Json& changes,
                                 const Registry& registry) {
  const int i = entry_index(name);
  if (i < 0) entry(name);  // throws "unknown block" with a hint
  BlockEntry& e = entries_[static_cast<std::size_t>(i)];
  if (e.subsystem || e.params.is_null())
    throw DiagramError(describe_block(name, e.type) +
                           ": parameters can only be set on blocks "
                           "added by type name",
                       e.subsystem ? "set a parameter of the diagram it was made from"
                                   : "re-create the object and add it again");
  if (!changes.is_object()) throw ParamError("", "parameters must be an object of name: value");
  Json params = e.params;
  for (auto it = changes.begin(); it != changes.end(); ++it) params[it.key()] = it.value();
  std::shared_ptr<const Block> block;
  Json normalized;
  try {
    const BlockType& t = registry.get(e.type);
    normalized = t.normalize(params);
    block = t.create(params);
  } catch (Error& err) {
    err.add_context(describe_block(name, e.type));
    throw;
  }
  // Every connection keeps its port (by index and name) and widths must still agree.
  auto same_port = [&](const auto& before, const auto& after, int k, const char* dir) {
    if (k < static_cast<int>(after.size()) && after[k].name == before[k].name) return;
    throw DiagramError(describe_block(name, e.type) + ": the new parameters remove " + dir +
                           " port \"" + before[k].name + "\", which is connected",
                       "disconnect it first, or keep the number of ports");
  };
  for (const auto& c : connections_) {
    if (c.from.block == name) {
      same_port(e.block->outputs(), block->outputs(), c.from.port, "output");
      check_widths(*block, c.from, *entry(c.to.block).block, c.to);
    }
    if (c.to.block == name) {
      same_port(e.block->inputs(), block->inputs(), c.to.port, "input");
      check_widths(*entry(c.from.block).block, c.from, *block, c.to);
    }
  }
  drivers_[static_cast<std::size_t>(i)].resize(block->inputs().size(), -1);
  e.params = std::move(normalized);
  e.block = std::move(block);
  return *e.block;
}

const Connection* Diagram::driver_of(const PortRef& input) const {
  const int i = entry_index(input.block);
  if (i < 0 || input.port < 0 || input.port >= static_cast<int>(drivers_[i].size())) return nullptr;
  const int c = drivers_[i][input.port];
  return c < 0 ? nullptr : &connections_[c];
}

}  // namespace blocksim
