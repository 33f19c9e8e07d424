#include "blocksim/snapshot.hpp"

#include <cmath>
#include <cstdint>

#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"
#include "blocksim/model.hpp"
#include "json_reader.hpp"

namespace blocksim {
namespace {

constexpr const char* kFormat = "blocksim-snapshot";
constexpr int kVersion = 1;

// FNV-1a, 64 bits: the fingerprint is a check against mistakes, not against forgery (a file
// that fakes it still has every size checked before use).

Json number_to_json(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

// Reads a snapshot's JSON, naming the JSON pointer of what is wrong.
class Reader {
 public:
  explicit Reader(const std::string& origin) : origin_(origin) {}

  [[noreturn]] void fail(const std::string& ptr, const std::string& what) const {
    throw DiagramError(origin_ + ": " + (ptr.empty() ? "/" : ptr) + ": " + what,
                       "a snapshot is written by a run (--save-state, Result.final_state.save)");
  }
  const Json& member(const Json& obj, const std::string& ptr, const char* key) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(ptr, std::string("the member \"") + key + "\" is missing");
    return *it;
  }
  std::string text(const Json& v, const std::string& ptr) const {
    if (!v.is_string()) fail(ptr, "expected a string");
    return v.get<std::string>();
  }
  double number(const Json& v, const std::string& ptr) const {
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) {
      const auto& s = v.get_ref<const std::string&>();
      if (s == "inf") return kInfinity;
      if (s == "-inf") return -kInfinity;
      if (s == "nan") return std::nan("");
    }
    fail(ptr, "expected a number (or \"inf\", \"-inf\", \"nan\")");
  }
  const Json& array(const Json& v, const std::string& ptr) const {
    if (!v.is_array()) fail(ptr, "expected an array");
    return v;
  }
  std::vector<double> numbers(const Json& v, const std::string& ptr) const {
    std::vector<double> out;
    out.reserve(array(v, ptr).size());
    for (std::size_t i = 0; i < v.size(); ++i)
      out.push_back(number(v[i], ptr + "/" + std::to_string(i)));
    return out;
  }
  std::vector<long> counts(const Json& v, const std::string& ptr) const {
    std::vector<long> out;
    for (std::size_t i = 0; i < array(v, ptr).size(); ++i) {
      const double k = number(v[i], ptr + "/" + std::to_string(i));
      if (!(k >= 0 && k <= 9e15 && k == std::floor(k)))
        fail(ptr + "/" + std::to_string(i), "expected a count (a whole number >= 0)");
      out.push_back(static_cast<long>(k));
    }
    return out;
  }

 private:
  const std::string& origin_;
};

std::string count_text(std::size_t n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

}  // namespace

std::string model_fingerprint(const Model& model) { return model.fingerprint(); }

void check_snapshot_fits(const Snapshot& snap, const Model& model) {
  if (!snap.unsaveable.empty())
    throw DiagramError(snap.unsaveable, "a block's work must implement Work::save/restore");
  const auto& blocks = model.blocks();
  const std::string hint =
      "a snapshot continues the diagram it was taken of; parameters may change, the blocks, "
      "their states and ports may not";
  auto differ = [&](const std::string& what) {
    throw DiagramError("the initial state does not fit this diagram: " + what, hint);
  };
  for (std::size_t b = 0; b < blocks.size() && b < snap.blocks.size(); ++b) {
    const FlatBlock& fb = blocks[b];
    const BlockSnapshot& s = snap.blocks[b];
    const std::string who = "block \"" + fb.path + "\"";
    if (s.path != fb.path)
      differ("block " + std::to_string(b) + " is \"" + fb.path + "\" here and \"" + s.path +
             "\" in the snapshot (blocks added, removed or renamed)");
    if (s.type != fb.type)
      differ(who + " is a " + fb.type + " here and a " + s.type + " in the snapshot");
    const Block& blk = *fb.block;
    if (s.x.size() != static_cast<std::size_t>(blk.num_states()))
      differ(who + " has " + count_text(blk.num_states(), "state") + " here and " +
             std::to_string(s.x.size()) + " in the snapshot");
    if (s.xd.size() != static_cast<std::size_t>(blk.num_discrete_states()))
      differ(who + " has " + count_text(blk.num_discrete_states(), "discrete state") +
             " here and " + std::to_string(s.xd.size()) + " in the snapshot");
    if (s.clocks.size() != blk.sample_times().size())
      differ(who + " has " + count_text(blk.sample_times().size(), "sample time") + " here and " +
             std::to_string(s.clocks.size()) + " in the snapshot");
    for (double v : s.x)
      if (!std::isfinite(v)) differ(who + ": a state in the snapshot is not finite");
    for (double v : s.xd)
      if (std::isnan(v)) differ(who + ": a discrete state in the snapshot is NaN");
  }
  if (snap.blocks.size() != blocks.size())
    differ("the diagram has " + count_text(blocks.size(), "block") + ", the snapshot " +
           std::to_string(snap.blocks.size()) +
           (snap.blocks.size() < blocks.size()
                ? " (block \"" + blocks[snap.blocks.size()].path + "\" is new)"
                : " (block \"" + snap.blocks[blocks.size()].path + "\" is gone)"));
  if (snap.fingerprint != model_fingerprint(model))
    differ("the structure differs (port widths or zero crossings): fingerprint " +
           model_fingerprint(model) + " here, " + snap.fingerprint + " in the snapshot");
}

Json snapshot_to_json(const Snapshot& snap) {
  if (!snap.unsaveable.empty())
    throw DiagramError(snap.unsaveable, "a block's work must implement Work::save/restore");
  auto numbers = [](const std::vector<double>& v) {
    Json a = Json::array();
    for (double x : v) a.push_back(number_to_json(x));
    return a;
  };
  Json blocks = Json::array();
  for (const BlockSnapshot& b : snap.blocks) {
    Json j = {{"path", b.path}, {"type", b.type}, {"x", numbers(b.x)}, {"xd", numbers(b.xd)}};
    j["work"] = b.has_work ? numbers(b.work) : Json(nullptr);
    j["clocks"] = b.clocks;
    blocks.push_back(std::move(j));
  }
  return {{"format", kFormat},
          {"version", kVersion},
          {"t", number_to_json(snap.t)},
          {"fingerprint", snap.fingerprint},
          {"blocks", std::move(blocks)}};
}

Snapshot snapshot_from_json(const Json& doc, const std::string& origin) {
  Reader r(origin);
  if (!doc.is_object()) r.fail("", "a snapshot is a JSON object");
  if (doc.value("format", Json()) != kFormat)
    r.fail("/format", std::string("not a blocksim snapshot (expected \"") + kFormat + "\")");
  if (doc.value("version", Json()) != kVersion)
    r.fail("/version",
           "unsupported version (this blocksim reads version " + std::to_string(kVersion) + ")");
  Snapshot s;
  s.t = r.number(r.member(doc, "", "t"), "/t");
  if (!std::isfinite(s.t)) r.fail("/t", "the time must be finite");
  s.fingerprint = r.text(r.member(doc, "", "fingerprint"), "/fingerprint");
  const Json& blocks = r.array(r.member(doc, "", "blocks"), "/blocks");
  s.blocks.reserve(blocks.size());
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const std::string ptr = "/blocks/" + std::to_string(i);
    const Json& j = blocks[i];
    if (!j.is_object()) r.fail(ptr, "expected an object");
    BlockSnapshot b;
    b.path = r.text(r.member(j, ptr, "path"), ptr + "/path");
    b.type = r.text(r.member(j, ptr, "type"), ptr + "/type");
    b.x = r.numbers(r.member(j, ptr, "x"), ptr + "/x");
    b.xd = r.numbers(r.member(j, ptr, "xd"), ptr + "/xd");
    const Json& work = r.member(j, ptr, "work");
    b.has_work = !work.is_null();
    if (b.has_work) b.work = r.numbers(work, ptr + "/work");
    b.clocks = r.counts(r.member(j, ptr, "clocks"), ptr + "/clocks");
    s.blocks.push_back(std::move(b));
  }
  return s;
}

void save_snapshot(const Snapshot& snap, const std::string& path) {
  try {
    write_text_file(path, snapshot_to_json(snap).dump() + "\n");
  } catch (Error& e) {
    e.add_context("cannot save the snapshot");
    throw;
  }
}

Snapshot load_snapshot(const std::string& path, std::size_t max_bytes) {
  std::string text;
  const std::string why = read_regular_file(path, max_bytes, text);
  if (!why.empty()) throw DiagramError("cannot read the snapshot \"" + path + "\": " + why);
  Json doc;
  JsonReadError err;
  if (!read_json(text, doc, err)) throw DiagramError(path + ":" + err.where + ": " + err.what);
  return snapshot_from_json(doc, path);
}

}  // namespace blocksim
