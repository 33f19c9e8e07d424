// Diagram: blocks by unique name plus connections "block.port" -> "block.port" (fan-out allowed).
// Errors of names and widths surface at add()/connect(); unconnected inputs and algebraic loops
// at compile (see model.hpp).
//
// A diagram becomes a block through add_subsystem(): its Inport blocks become the subsystem's
// inputs and its Outport blocks its outputs, in the order they were added. Subsystems are
// flattened when the model is compiled, so they cost nothing at run time.
#pragma once

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"
#include "blocksim/registry.hpp"

namespace blocksim {

class Diagram;

// Subsystems nest at most this deep: every walk over the subsystem tree (flattening, saving,
// loading) may then recurse safely.
inline constexpr int kMaxSubsystemDepth = 32;

struct PortRef {
  std::string block;
  int port = 0;
};

struct Connection {
  PortRef from;  // an output
  PortRef to;    // an input
};

struct BlockEntry {
  std::string name;
  std::string type;
  Json params;  // canonical parameters (empty for blocks added as objects)
  std::shared_ptr<const Block> block;
  std::shared_ptr<const Diagram> subsystem;  // set when the block is a subsystem
};

class Diagram {
 public:
  // Creates a block of a registered type: d.add("Gain", "k", {{"k", 2.0}}).
  const Block& add(const std::string& type, const std::string& name, const Json& params = {},
                   const Registry& registry = default_registry());
  // Adds a block object built in C++ (a custom block not in the registry).
  const Block& add_block(const std::string& name, std::shared_ptr<const Block> block,
                         const std::string& type = "Custom");
  // Adds `inner` (copied) as a block whose ports are its Inport and Outport blocks. Throws
  // DiagramError when that would nest subsystems deeper than kMaxSubsystemDepth.
  const Block& add_subsystem(const std::string& name, const Diagram& inner);

  // Re-creates block `name` (one added by type name) with `changes` applied to its parameters,
  // keeping its connections, which are checked again (ports and widths); on any error the
  // diagram is unchanged. The way to change a parameter without rebuilding the diagram (--set,
  // Python's params=, sweeps). Throws DiagramError for subsystems and blocks added as objects,
  // ParamError for bad values.
  const Block& set_params(const std::string& name, const Json& changes,
                          const Registry& registry = default_registry());
  // "block.port" (or "block" when it has exactly one port of that direction).
  void connect(const std::string& from, const std::string& to);
  void connect(const PortRef& from, const PortRef& to);

  // Removes block `name` and every connection into or out of it; the other blocks keep their
  // order. Throws DiagramError (with a "did you mean" hint) for an unknown name.
  void remove(const std::string& name);
  // Removes all these blocks in one pass (removing N blocks one by one costs N passes over the
  // diagram). Every name is checked first: an unknown one changes nothing.
  void remove(const std::vector<std::string>& names);
  // Removes the connection into input `to` ("block.port") and returns its source's name;
  // throws DiagramError when nothing drives that input. With `from` too, the connection must be
  // from -> to.
  std::string disconnect(const std::string& to);
  void disconnect(const std::string& from, const std::string& to);

  bool has_block(const std::string& name) const { return index_.count(name) != 0; }
  const BlockEntry& entry(const std::string& name) const;  // throws DiagramError
  int entry_index(const std::string& name) const;          // -1 when unknown
  const std::vector<BlockEntry>& entries() const { return entries_; }
  const std::vector<Connection>& connections() const { return connections_; }
  // The connection into an input, or nullptr (constant time).
  const Connection* driver_of(const PortRef& input) const;

  PortRef output_ref(const std::string& text) const;  // parses and checks "block.port"
  PortRef input_ref(const std::string& text) const;
  std::string port_name(const PortRef& ref, bool output) const;  // "block.port"

  // Names of Inport / Outport blocks in order: the ports of this diagram used as a subsystem.
  const std::vector<std::string>& inports() const { return inports_; }
  const std::vector<std::string>& outports() const { return outports_; }
  // Position of an Inport/Outport block among inports()/outports(), or -1.
  int port_position(const std::string& name) const;
  // Subsystem nesting depth: 0 for a diagram without subsystems.
  int depth() const { return depth_; }

 private:
  const Block& insert(BlockEntry entry);
  void index_entry(std::size_t i);  // the lookups of entries_[i] (its connections aside)
  void rebuild_indexes();           // every lookup, after entries or connections were erased
  void check_widths(const Block& src, const PortRef& from, const Block& dst,
                    const PortRef& to) const;
  PortRef parse(const std::string& text, bool output) const;
  std::vector<BlockEntry> entries_;
  std::unordered_map<std::string, std::size_t> index_;
  std::vector<Connection> connections_;
  std::vector<std::vector<int>> drivers_;  // entry -> input port -> connection index, or -1
  std::vector<std::string> inports_, outports_;
  std::vector<int> port_position_;  // entry -> position among inports_/outports_, or -1
  int depth_ = 0;
};

// True for names usable as block names: [A-Za-z_][A-Za-z0-9_]*.
bool is_valid_block_name(const std::string& name);

}  // namespace blocksim
