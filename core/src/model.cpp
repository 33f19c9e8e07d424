#include "blocksim/model.hpp"

#include <algorithm>
#include <map>
#include <optional>

#include "blocksim/diagram.hpp"
#include "blocksim/errors.hpp"

namespace blocksim {
namespace {

struct FlatPort {
  int block;
  int port;
};

// Flattening: walks the subsystem tree, creating flat blocks and resolving every input to the
// flat output that drives it.
class Flattener {
 public:
  std::vector<FlatBlock> blocks;
  std::map<std::string, int> index;  // path -> flat block
  // For each flat block and input port: its driver (if any), and a readable name of the input.
  std::vector<std::vector<std::optional<FlatPort>>> drivers;
  // Inputs fed (through any nesting) by an Inport that nothing drives: the Inport's name.
  std::map<std::pair<int, int>, std::string> undriven;
  // "sub.out" and "a/sub.out" names of subsystem outputs -> the flat output behind them.
  std::vector<std::pair<std::string, FlatPort>> aliases;

  void flatten(const Diagram& d, const std::string& prefix,
               const std::vector<std::optional<FlatPort>>& inport_sources) {
    // Blocks first so that sources can be resolved in any order.
    for (const auto& e : d.entries()) {
      if (e.subsystem || e.type == "Inport" || e.type == "Outport") continue;
      FlatBlock fb;
      fb.path = prefix + e.name;
      fb.type = e.type;
      fb.block = e.block;
      index[fb.path] = static_cast<int>(blocks.size());
      blocks.push_back(std::move(fb));
      drivers.emplace_back(e.block->inputs().size());
    }
    for (const auto& e : d.entries()) {
      if (!e.subsystem) continue;
      flatten(*e.subsystem, prefix + e.name + "/", subsystem_inputs(d, prefix, inport_sources, e));
    }
    for (const auto& c : d.connections()) {
      const BlockEntry& dst = d.entry(c.to.block);
      if (dst.subsystem || dst.type == "Outport") continue;  // resolved from the other side
      const int b = index.at(prefix + c.to.block);
      drivers[b][c.to.port] = resolve(d, prefix, inport_sources, c.from);
      const BlockEntry& src = d.entry(c.from.block);
      if (!drivers[b][c.to.port] && src.type == "Inport")
        undriven[{b, c.to.port}] = prefix + src.name;
    }
    for (const auto& e : d.entries()) {  // subsystem outputs under their own names
      if (!e.subsystem) continue;
      const auto outs = e.subsystem->outports();
      for (std::size_t i = 0; i < outs.size(); ++i)
        if (auto src = resolve(d, prefix, inport_sources, {e.name, static_cast<int>(i)}))
          aliases.push_back({prefix + e.name + "." + outs[i], *src});
    }
  }

 private:
  std::vector<std::optional<FlatPort>> subsystem_inputs(
      const Diagram& d, const std::string& prefix,
      const std::vector<std::optional<FlatPort>>& inport_sources, const BlockEntry& sub) {
    std::vector<std::optional<FlatPort>> sources(sub.block->inputs().size());
    for (std::size_t i = 0; i < sources.size(); ++i)
      if (const Connection* c = d.driver_of({sub.name, static_cast<int>(i)}))
        sources[i] = resolve(d, prefix, inport_sources, c->from);
    return sources;
  }

  // The flat output behind output `from` of diagram `d`.
  std::optional<FlatPort> resolve(const Diagram& d, const std::string& prefix,
                                  const std::vector<std::optional<FlatPort>>& inport_sources,
                                  const PortRef& from) {
    const BlockEntry& e = d.entry(from.block);
    if (e.type == "Inport" && !e.subsystem) {
      const auto names = d.inports();
      const auto pos = std::find(names.begin(), names.end(), e.name) - names.begin();
      return static_cast<std::size_t>(pos) < inport_sources.size() ? inport_sources[pos]
                                                                   : std::nullopt;
    }
    if (e.subsystem) {
      const Diagram& inner = *e.subsystem;
      const std::string outport = inner.outports()[from.port];
      const Connection* c = inner.driver_of({outport, 0});
      if (!c) return std::nullopt;
      return resolve(inner, prefix + e.name + "/", subsystem_inputs(d, prefix, inport_sources, e),
                     c->from);
    }
    return FlatPort{index.at(prefix + e.name), from.port};
  }
};

std::string out_name(const std::vector<FlatBlock>& blocks, int b, int p) {
  return blocks[b].path + "." + blocks[b].block->outputs()[p].name;
}
std::string in_name(const std::vector<FlatBlock>& blocks, int b, int p) {
  return blocks[b].path + "." + blocks[b].block->inputs()[p].name;
}

}  // namespace

Model::Model(const Diagram& diagram) {
  Flattener f;
  f.flatten(diagram, "", {});
  blocks_ = std::move(f.blocks);
  const int nb = static_cast<int>(blocks_.size());

  // Signal buffer: every output port, then one zero slot for unconnected optional inputs.
  std::vector<std::vector<int>> node_of(nb);  // (block, port) -> node id
  for (int b = 0; b < nb; ++b) {
    const Block& blk = *blocks_[b].block;
    for (std::size_t p = 0; p < blk.outputs().size(); ++p) {
      SignalInfo s;
      s.name = out_name(blocks_, b, static_cast<int>(p));
      s.block = b;
      s.port = static_cast<int>(p);
      s.offset = signal_size_;
      s.width = blk.outputs()[p].width;
      signal_size_ += s.width;
      node_of[b].push_back(static_cast<int>(signals_.size()));
      blocks_[b].slots.output_offsets.push_back(s.offset);
      signals_.push_back(std::move(s));
    }
  }
  int zero_width = 0;
  for (const auto& fb : blocks_)
    for (const auto& in : fb.block->inputs()) zero_width = std::max(zero_width, in.width);
  const int zero_slot = signal_size_;
  signal_size_ += zero_width;

  // Slots and input resolution.
  for (int b = 0; b < nb; ++b) {
    FlatBlock& fb = blocks_[b];
    const Block& blk = *fb.block;
    fb.slots.index = b;
    fb.slots.x_offset = num_states_;
    fb.slots.xd_offset = num_discrete_;
    fb.zc_offset = num_zc_;
    num_states_ += blk.num_states();
    num_discrete_ += blk.num_discrete_states();
    num_zc_ += static_cast<int>(blk.zero_crossings().size());
    for (std::size_t i = 0; i < blk.inputs().size(); ++i) {
      const auto& drv = f.drivers[b][i];
      if (!drv && !blk.inputs()[i].optional) {
        const auto via = f.undriven.find({b, static_cast<int>(i)});
        if (via != f.undriven.end())
          throw DiagramError("input " + in_name(blocks_, b, static_cast<int>(i)) +
                                 " is fed by Inport \"" + via->second + "\", which nothing drives",
                             "this diagram is a subsystem: use it as a block in a diagram that "
                             "connects its inputs");
        throw DiagramError(
            "input " + in_name(blocks_, b, static_cast<int>(i)) + " is not connected",
            "connect it, or feed it from a Constant block");
      }
      fb.slots.input_offsets.push_back(drv ? blocks_[drv->block].slots.output_offsets[drv->port]
                                           : zero_slot);
      fb.slots.input_widths.push_back(blk.inputs()[i].width);
      fb.slots.input_connected.push_back(drv ? 1 : 0);
    }
    if (blk.num_states() > 0) state_blocks_.push_back(b);
    if (!blk.zero_crossings().empty()) zc_blocks_.push_back(b);
    if (blk.wants_step_hook()) hook_blocks_.push_back(b);
  }

  // Port-level dependency graph: node (A, r) -> (B, p) when B's output p feeds through from an
  // input driven by A.r. Kahn's algorithm gives the evaluation order.
  const int nn = static_cast<int>(signals_.size());
  std::vector<std::vector<std::pair<int, int>>> succ(nn);  // (to node, via input of to-block)
  std::vector<int> indegree(nn, 0);
  for (int b = 0; b < nb; ++b) {
    const Block& blk = *blocks_[b].block;
    for (std::size_t p = 0; p < blk.outputs().size(); ++p) {
      for (int q : blk.outputs()[p].feedthrough) {
        const auto& drv = f.drivers[b][q];
        if (!drv) continue;
        succ[node_of[drv->block][drv->port]].push_back({node_of[b][p], q});
        ++indegree[node_of[b][p]];
      }
    }
  }
  std::vector<int> ready;
  for (int n = nn - 1; n >= 0; --n)
    if (indegree[n] == 0) ready.push_back(n);
  while (!ready.empty()) {
    const int n = ready.back();
    ready.pop_back();
    schedule_.push_back({signals_[n].block, signals_[n].port});
    for (auto [m, via] : succ[n])
      if (--indegree[m] == 0) ready.push_back(m);
  }
  for (const auto& [name, port] : f.aliases) {
    SignalInfo s = signals_[node_of[port.block][port.port]];
    s.name = name;
    aliases_.push_back(std::move(s));
  }
  if (static_cast<int>(schedule_.size()) == nn) return;

  // An algebraic loop: walk predecessors among the unscheduled nodes until one repeats.
  std::vector<std::pair<int, int>> pred(nn, {-1, -1});  // (from node, via input)
  for (int n = 0; n < nn; ++n)
    if (indegree[n] > 0)
      for (auto [m, via] : succ[n])
        if (indegree[m] > 0) pred[m] = {n, via};
  int start = 0;
  while (indegree[start] == 0) ++start;
  std::vector<int> seen(nn, -1), path;
  int n = start;
  while (seen[n] < 0) {
    seen[n] = static_cast<int>(path.size());
    path.push_back(n);
    n = pred[n].first;
  }
  std::vector<int> cycle(path.begin() + seen[n], path.end());
  std::reverse(cycle.begin(), cycle.end());  // now in signal-flow order
  std::string text;
  for (std::size_t i = 0; i < cycle.size(); ++i) {
    const int from = cycle[i], to = cycle[(i + 1) % cycle.size()];
    const int via = pred[to].second;
    text += signals_[from].name + " -> " + in_name(blocks_, signals_[to].block, via) + " -> ";
  }
  text += signals_[cycle[0]].name;
  throw DiagramError(
      "algebraic loop: " + text,
      "break the loop with a block whose output does not feed through "
      "(Integrator, TransferFunction with more poles than zeros, UnitDelay, Memory)");
}

const SignalInfo* Model::find_signal(const std::string& name) const {
  for (const auto& s : signals_)
    if (s.name == name) return &s;
  for (const auto& s : aliases_)
    if (s.name == name) return &s;
  return nullptr;
}

int Model::find_block(const std::string& path) const {
  for (std::size_t b = 0; b < blocks_.size(); ++b)
    if (blocks_[b].path == path) return static_cast<int>(b);
  return -1;
}

std::vector<double> Model::initial_states() const {
  std::vector<double> x;
  for (const auto& fb : blocks_)
    x.insert(x.end(), fb.block->initial_states().begin(), fb.block->initial_states().end());
  return x;
}

std::vector<double> Model::initial_discrete_states() const {
  std::vector<double> xd;
  for (const auto& fb : blocks_)
    xd.insert(xd.end(), fb.block->initial_discrete_states().begin(),
              fb.block->initial_discrete_states().end());
  return xd;
}

}  // namespace blocksim
