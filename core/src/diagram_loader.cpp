#include <climits>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <set>

#include "blocksim/diagram_file.hpp"
#include "blocksim/files.hpp"
#include "blocksim/model.hpp"
#include "blocksim/plugin.hpp"
#include "blocksim/subsystem.hpp"
#include "expressions.hpp"
#include "json_reader.hpp"
#include "suggest.hpp"

namespace blocksim {
namespace {

// A key as a JSON pointer token (RFC 6901: "~" -> "~0", "/" -> "~1"), cut like quoted names.
std::string token(const std::string& key) {
  std::string out;
  for (char c : key.size() <= 200 ? key : key.substr(0, 197)) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return key.size() <= 200 ? out : out + "...";
}

// Names quoted in messages are cut to this length: a hostile file cannot flood the terminal.
std::string quoted(const std::string& s) {
  return "\"" + (s.size() <= 200 ? s : s.substr(0, 197) + "...") + "\"";
}

std::string kind_of(const Json& v) {
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "a number";
  return "null";
}

std::string dir_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

std::string join_path(const std::string& dir, const std::string& file) {
  if (!file.empty() && file[0] == '/') return file;
  return dir == "." ? file : dir + "/" + file;
}

// The canonical path of an existing file (symlinks, "." and ".." resolved), or "".
std::string canonical(const std::string& path) {
  if (path.find('\0') != std::string::npos) return "";
  char resolved[PATH_MAX];
  return realpath(path.c_str(), resolved) ? std::string(resolved) : std::string();
}

// An override's target as the caller wrote it (LoadOptions::override_syntax).
std::string override_text(const LoadOptions& o, const std::string& target) {
  std::string out = o.override_syntax;
  const auto at = out.find('%');
  return at == std::string::npos ? out + " " + target : out.replace(at, 1, target);
}

// State shared by every document of one load: options, problems, files read, budgets.
struct Session {
  Session(const Registry& r, const LoadOptions& o) : registry(r), options(o) {}
  SuggestionBudget suggestions{50000000};  // "did you mean" work for the whole load (~50 ms)
  const Registry& registry;
  const LoadOptions& options;
  std::vector<std::string> problems;  // the first kMaxProblems
  std::size_t total_problems = 0;
  std::map<std::string, std::shared_ptr<const Json>> files;  // by canonical path, read once
  long blocks = 0, instances = 0, elements = 0;
  std::vector<std::string> unchecked;
  std::vector<std::string> notes;  // DiagramFile::notes
  // Simulink names used: alias -> (its note in `notes`, blocks using it). One note per name
  // per load, however many blocks (a converted model has a Scope in every corner).
  std::map<std::string, std::pair<std::size_t, long>> aliases_used;
  std::vector<std::string> skipped_plugins;  // listed but not loaded (PluginPolicy::Never)
  bool refused_plugins = false;              // listed and refused (PluginPolicy::LoadedOnly)
  static constexpr std::size_t kMaxProblems = 200;
};

// Loads one document (a file or an inline subsystem) into a Diagram, collecting every problem.
class Loader {
 public:
  explicit Loader(Session& session)
      : session_(session), registry_(session.registry), problems_(session.problems) {}

  // Reads and parses a file once per load (by canonical path); returns nullptr (with a problem
  // recorded at `where`) when it cannot be read or parsed.
  std::shared_ptr<const Json> read(const std::string& path, const std::string& where,
                                   const std::string& who = "") {
    const std::string key = canonical(path);
    if (!key.empty()) {
      const auto it = session_.files.find(key);
      if (it != session_.files.end()) return it->second;
    }
    std::string text;
    const std::string why = read_regular_file(path, session_.options.limits.max_file_bytes, text);
    const std::string suffix = who.empty() ? "" : " (" + who + ")";
    if (!why.empty()) {
      problem_at(where, "cannot open " + quoted(path) + ": " + why + suffix,
                 "check the path (relative paths start at the including file)");
      return nullptr;
    }
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
      problem_at(path, "the file is empty" + suffix,
                 "a diagram is a JSON object, see docs/diagram-format.md");
      return nullptr;
    }
    auto doc = std::make_shared<Json>();
    JsonReadError err;
    if (!read_json(text, *doc, err)) {
      problem_at(path + ":" + err.where, err.what + suffix, "");
      return nullptr;
    }
    if (!key.empty()) session_.files[key] = doc;
    return doc;
  }

  // Builds `doc` into `out`. `file` names the document in messages; `params` are the values
  // visible to it (the enclosing scope for inline subsystems); `overrides` replace entries of
  // its own parameter table.
  void build(const Json& doc, const std::string& file, const std::string& prefix,
             const std::string& base_dir, DiagramParameters params, const Json& overrides,
             std::vector<std::string> stack, DiagramFile& out, int depth) {
    file_ = file;
    prefix_ = prefix;
    if (!doc.is_object()) {
      problem("", "a diagram must be a JSON object, got " + kind_of(doc), "");
      return;
    }
    static const std::vector<std::string> keys = {
        "version", "description", "parameters", "blocks",   "connections",
        "log",     "simulation",  "plugins",    "metadata", "$schema"};
    for (auto it = doc.begin(); it != doc.end(); ++it)
      if (std::find(keys.begin(), keys.end(), it.key()) == keys.end())
        problem("/" + token(it.key()), "unknown key \"" + it.key().substr(0, 60) + "\"",
                suggestion_hint(it.key(), keys));
    if (!doc.contains("version")) {
      problem("", "missing \"version\"", "add \"version\": 1 (the diagram format version)");
    } else if (doc["version"] != kDiagramFormatVersion) {
      problem("/version", "unsupported format version " + doc["version"].dump().substr(0, 20),
              "this blocksim reads version " + std::to_string(kDiagramFormatVersion));
    }
    if (doc.contains("description")) {
      if (doc["description"].is_string())
        out.description = doc["description"];
      else
        problem("/description", "must be a string", "");
    }
    if (doc.contains("metadata")) out.metadata = doc["metadata"];

    // Parameters: own table, then overrides (masked-subsystem values or --set).
    std::set<std::string> rejected;  // reported once, not again when evaluated
    if (doc.contains("parameters")) {
      const Json& table = doc["parameters"];
      if (!table.is_object()) {
        problem("/parameters", "must be an object of name: value", "");
      } else {
        for (auto it = table.begin(); it != table.end(); ++it) {
          if (!is_valid_block_name(it.key())) {
            problem("/parameters/" + token(it.key()), "invalid parameter name " + quoted(it.key()),
                    "use letters, digits and '_'");
            rejected.insert(it.key());
            continue;
          }
          try {
            check_parameter_name(it.key());
            params.define(it.key(), it.value());
          } catch (const Error& e) {
            problem("/parameters/" + token(it.key()), e.detail(), e.hint());
            rejected.insert(it.key());
          }
        }
      }
    }
    for (auto it = overrides.begin(); it != overrides.end(); ++it) {
      if (!doc.contains("parameters") || !doc["parameters"].is_object() ||
          !doc["parameters"].contains(it.key())) {
        std::vector<std::string> own;
        if (doc.contains("parameters") && doc["parameters"].is_object())
          for (auto p = doc["parameters"].begin(); p != doc["parameters"].end(); ++p)
            own.push_back(p.key());
        // At the top the overrides are the caller's; below, a masked subsystem's values.
        const std::string by = depth == 0 ? override_text(session_.options, it.key()) + ": " : "";
        problem("", by + "no parameter " + quoted(it.key()) + " to set",
                suggestion_hint(it.key(), own));
        continue;
      }
      params.define(it.key(), it.value());
    }
    if (doc.contains("parameters") && doc["parameters"].is_object())
      for (auto it = doc["parameters"].begin(); it != doc["parameters"].end(); ++it) {
        if (rejected.count(it.key())) continue;
        try {
          out.parameters[it.key()] = params.value(it.key());
        } catch (const BrokenParameter&) {  // it uses an entry reported already
        } catch (const Error& e) {
          problem("/parameters/" + token(it.key()), e.detail(), e.hint());
        }
      }

    if (doc.contains("plugins")) {
      const Json& pl = doc["plugins"];
      if (!pl.is_array()) {
        problem("/plugins", "must be an array of library paths", "");
      } else {
        for (std::size_t i = 0; i < pl.size(); ++i) {
          if (!pl[i].is_string()) {
            problem("/plugins/" + std::to_string(i), "must be a path string", "");
            continue;
          }
          const std::string lib = join_path(base_dir, pl[i]);
          const std::string ptr = "/plugins/" + std::to_string(i);
          out.plugins.push_back(lib);
          use_plugin(lib, ptr);  // before the blocks, which may use its types
        }
      }
    }

    std::set<std::string> failed;  // blocks that could not be created: skip their connections
    if (!doc.contains("blocks")) {
      problem("", "missing \"blocks\"", "a diagram lists its blocks in \"blocks\": [...]");
    } else if (!doc["blocks"].is_array()) {
      problem("/blocks", "must be an array, got " + kind_of(doc["blocks"]), "");
    } else {
      const Json& blocks = doc["blocks"];
      for (std::size_t i = 0; i < blocks.size(); ++i) {
        if (depth == 0) params.begin_uses();
        add_block(blocks[i], "/blocks/" + std::to_string(i), base_dir, params, stack, out, depth,
                  failed);
        if (depth == 0) record_uses(blocks[i], params, out);
      }
    }
    if (doc.contains("connections")) {
      const Json& cs = doc["connections"];
      if (!cs.is_array()) {
        problem("/connections", "must be an array, got " + kind_of(cs), "");
      } else {
        for (std::size_t k = 0; k < cs.size(); ++k)
          add_connection(cs[k], "/connections/" + std::to_string(k), out.diagram, failed);
      }
    }
    if (doc.contains("simulation")) {
      if (depth == 0) params.begin_uses();
      read_simulation(doc["simulation"], params, out.options,
                      depth == 0 ? &out.parameter_uses : nullptr);
      if (depth == 0) out.parameter_uses["simulation"] = params.end_uses();
    }
    if (depth == 0) check_simulation(doc, out.options);
    if (doc.contains("log")) {
      const Json& log = doc["log"];
      if (!log.is_array()) {
        problem("/log", "must be an array of \"block.port\" names", "");
      } else {
        for (std::size_t i = 0; i < log.size(); ++i) {
          if (!log[i].is_string())
            problem("/log/" + std::to_string(i), "must be a string", "");
          else
            out.options.log.push_back(log[i]);
        }
      }
    }
  }

 private:
  // What top-level block `b` used of the parameters (DiagramFile::parameter_uses). An inline
  // subsystem sees the whole scope, so it counts as using every entry.
  static void record_uses(const Json& b, DiagramParameters& params, DiagramFile& out) {
    std::set<std::string> uses = params.end_uses();
    if (!b.is_object() || !b.contains("name") || !b["name"].is_string()) return;
    if (b.contains("diagram"))
      for (const auto& n : params.names()) uses.insert(n);
    out.parameter_uses[b["name"].get<std::string>()] = std::move(uses);
  }

  // A problem at a JSON pointer of the current document.
  void problem(const std::string& pointer, const std::string& what, const std::string& hint) {
    const std::string full = prefix_ + pointer;
    problem_at(full.empty() ? file_ : file_ + ":" + full, what, hint);
  }
  // A problem at a location given in full (a file, file:line:column).
  void problem_at(const std::string& where, const std::string& what, const std::string& hint) {
    std::string s = where + ": " + what;
    if (!hint.empty()) s += ". Hint: " + hint;
    ++session_.total_problems;
    if (problems_.size() < Session::kMaxProblems) problems_.push_back(s);
  }

  // Evaluates the parameters of a registered type: expressions for numeric kinds.
  Json evaluate_params(const Json& given, const BlockType& type, DiagramParameters& params,
                       const std::string& ptr, bool& ok) {
    Json out = Json::object();
    for (auto it = given.begin(); it != given.end(); ++it) {
      try {
        out[it.key()] = evaluate_param(it.value(), type.find(it.key()), params);
      } catch (const BrokenParameter&) {  // a diagram parameter it uses, reported already
        ok = false;
      } catch (const Error& e) {
        problem(ptr + "/" + token(it.key()), e.detail(), e.hint());
        ok = false;
      }
    }
    return out;
  }

  void add_block(const Json& b, const std::string& ptr, const std::string& base_dir,
                 DiagramParameters& params, const std::vector<std::string>& stack, DiagramFile& out,
                 int depth, std::set<std::string>& failed) {
    if (!b.is_object()) {
      problem(ptr, "a block must be an object with \"name\" and \"type\", got " + kind_of(b), "");
      return;
    }
    static const std::vector<std::string> keys = {"name", "type",    "params",
                                                  "file", "diagram", "metadata"};
    for (auto it = b.begin(); it != b.end(); ++it)
      if (std::find(keys.begin(), keys.end(), it.key()) == keys.end())
        problem(ptr + "/" + token(it.key()), "unknown key \"" + it.key().substr(0, 60) + "\"",
                suggestion_hint(it.key(), keys));
    if (!b.contains("name") || !b["name"].is_string()) {
      problem(ptr, "missing \"name\" (a string)", "");
      return;
    }
    const std::string name = b["name"];
    if (!b.contains("type") || !b["type"].is_string()) {
      problem(ptr, describe_block(name, "") + ": missing \"type\" (a string)", "");
      failed.insert(name);
      return;
    }
    const std::string type = b["type"];
    const std::string who = describe_block(name, type);
    const Json given = b.contains("params") ? b["params"] : Json::object();
    if (!given.is_object()) {
      problem(ptr + "/params", who + ": \"params\" must be an object, got " + kind_of(given), "");
      failed.insert(name);
      return;
    }
    if (type == Subsystem::kType) {
      add_subsystem(b, ptr, who, name, given, base_dir, params, stack, out, depth, failed);
      return;
    }
    const LoadLimits& limits = session_.options.limits;
    if (++session_.blocks > limits.max_blocks) {
      if (session_.blocks == limits.max_blocks + 1)
        problem(ptr,
                who + ": more than " + std::to_string(limits.max_blocks) +
                    " blocks in this load (at " + instance_path_ + name + ", files " +
                    chain(stack) + ")",
                "raise LoadLimits::max_blocks if the model is really this large");
      failed.insert(name);
      return;
    }
    if (session_.elements > limits.max_elements) {  // reported once, by count_elements
      failed.insert(name);
      return;
    }
    if (!registry_.contains(type)) {
      if (session_.refused_plugins) {  // already reported: the type may come from it
        failed.insert(name);
        return;
      }
      if (!session_.skipped_plugins.empty()) {  // validate: the type may come from a plugin
        std::string libs;
        for (const auto& l : session_.skipped_plugins) libs += (libs.empty() ? "" : ", ") + l;
        session_.unchecked.push_back(file_ + ":" + prefix_ + ptr + ": " + who +
                                     ": not checked: the type is not built in and would come "
                                     "from a plugin (" +
                                     libs + "), which validate does not load");
        failed.insert(name);
        return;
      }
      problem(ptr + "/type", who + ": unknown block type " + quoted(type.substr(0, 60)),
              registry_.unknown_type_hint(type));
      failed.insert(name);
      return;
    }
    if (const std::string* own = registry_.alias_of(type)) {
      auto [use, first] = session_.aliases_used.emplace(type, std::make_pair(0, 0));
      if (first) {
        use->second.first = session_.notes.size();
        session_.notes.push_back(file_ + ":" + prefix_ + ptr + "/type: " + who + ": \"" + type +
                                 "\" is Simulink's name; loaded as " + *own);
      }
      ++use->second.second;
    }
    bool ok = true;
    Json evaluated = evaluate_params(given, registry_.get(type), params, ptr + "/params", ok);
    // Files the block reads are found beside the diagram, as subsystem files are.
    for (auto it = evaluated.begin(); it != evaluated.end(); ++it) {
      const ParamSpec* spec = registry_.get(type).find(it.key());
      if (spec && spec->check.input_file && it->is_string() && !it->get<std::string>().empty() &&
          it->get<std::string>().find('\0') == std::string::npos)
        *it = join_path(base_dir, it->get<std::string>());
    }
    if (!ok) {
      failed.insert(name);
      return;
    }
    try {
      count_elements(out.diagram.add(type, name, evaluated, registry_), ptr, who, name, stack);
    } catch (const ParamError& e) {
      const bool known = !e.param().empty() && given.contains(base_param(e.param()));
      problem(known ? ptr + "/params/" + token(base_param(e.param())) : ptr, e.what(), "");
      failed.insert(name);
    } catch (const Error& e) {
      problem(ptr, e.what(), "");
      failed.insert(name);
    } catch (const std::exception& e) {  // a plugin's constructor, or memory
      problem(ptr, who + ": building the block failed: " + e.what(), "");
      failed.insert(name);
    }
  }

  // The model-wide budget of declared elements (Block::declared_elements), after each block
  // (which kMaxBlockElements bounds): the memory a load may claim grows with it.
  void count_elements(const Block& blk, const std::string& ptr, const std::string& who,
                      const std::string& name, const std::vector<std::string>& stack) {
    const long n = blk.declared_elements();
    const long limit = session_.options.limits.max_elements;
    const bool was_within = session_.elements <= limit;
    session_.elements += n;
    if (was_within && session_.elements > limit)  // once, not per block
      problem(ptr,
              who + ": more than " + std::to_string(limit) +
                  " port, state and Jacobian elements in this load (at " + instance_path_ + name +
                  ", " + std::to_string(n) + " of them" +
                  (stack.empty() ? "" : "; files " + chain(stack)) + ")",
              "reduce the widths; LoadLimits::max_elements bounds the model's memory");
  }

  // A plugin listed by the diagram: loaded only as the policy allows (plugins are code).
  void use_plugin(const std::string& lib, const std::string& ptr) {
    if (lib.find('\0') != std::string::npos) {
      problem(ptr, "the path contains a NUL byte", "");
      return;
    }
    // Looked at, never opened, before any policy: a listed library that is not one is an error
    // also where it is not loaded (validate).
    if (const std::string why = regular_file_problem(lib); !why.empty()) {
      problem(ptr, "plugin " + quoted(lib) + ": " + why,
              "check the path (relative paths start at the diagram's folder)");
      return;
    }
    switch (session_.options.plugins) {
      case PluginPolicy::Never:
        if (!plugin_loaded(lib)) session_.skipped_plugins.push_back(lib);
        return;
      case PluginPolicy::LoadedOnly:
        if (plugin_loaded(lib)) return;
        session_.refused_plugins = true;
        problem(ptr,
                "the diagram asks to load plugin " + quoted(lib) +
                    ", which runs its code: not loaded without your consent",
                "if you trust it: blocksim run --allow-plugins, or --plugin " + lib +
                    "; in Python load(..., allow_plugins=True) or blocksim.load_plugin()");
        return;
      case PluginPolicy::Allow:
        try {
          load_plugin(lib);
        } catch (const Error& e) {
          problem(ptr, e.what(), "");
        }
        return;
    }
  }

  static std::string base_param(const std::string& p) { return p.substr(0, p.find('[')); }

  void add_subsystem(const Json& b, const std::string& ptr, const std::string& who,
                     const std::string& name, const Json& given, const std::string& base_dir,
                     DiagramParameters& params, const std::vector<std::string>& stack,
                     DiagramFile& out, int depth, std::set<std::string>& failed) {
    failed.insert(name);  // until it is built
    if (depth >= kMaxSubsystemDepth) {
      problem(ptr, who + ": subsystems nested deeper than " + std::to_string(kMaxSubsystemDepth),
              "flatten some levels of the hierarchy");
      return;
    }
    const LoadLimits& limits = session_.options.limits;
    if (++session_.instances > limits.max_subsystem_instances) {
      if (session_.instances == limits.max_subsystem_instances + 1)  // once, not per instance
        problem(ptr,
                who + ": more than " + std::to_string(limits.max_subsystem_instances) +
                    " subsystem instances in this load (at " + instance_path_ + name + ", files " +
                    chain(stack) + ")",
                "a subsystem file included many times over multiplies: reduce the fan-out, or "
                "raise LoadLimits::max_subsystem_instances");
      return;
    }
    const bool has_file = b.contains("file"), has_inline = b.contains("diagram");
    if (has_file == has_inline) {
      problem(ptr, who + ": a Subsystem needs exactly one of \"file\" or \"diagram\"", "");
      return;
    }
    // Masked-subsystem parameters: evaluated here, they override the inner table's entries.
    Json overrides = Json::object();
    for (auto it = given.begin(); it != given.end(); ++it) {
      try {
        overrides[it.key()] = it.value().is_string() || it.value().is_array()
                                  ? params.resolve(it.value())
                                  : it.value();
      } catch (const Error& e) {
        problem(ptr + "/params/" + token(it.key()), who + ": " + e.detail(), e.hint());
        return;
      }
    }
    std::shared_ptr<const Json> inner_doc;
    std::string inner_file = file_, inner_prefix, inner_dir = base_dir;
    DiagramParameters scope;  // files see only their own table; inline diagrams see ours too
    std::vector<std::string> inner_stack = stack;
    if (has_file) {
      if (!b["file"].is_string()) {
        problem(ptr + "/file", who + ": \"file\" must be a path string", "");
        return;
      }
      const std::string path = join_path(base_dir, b["file"]);
      const std::string where = file_ + ":" + prefix_ + ptr + "/file";
      if (path.find('\0') != std::string::npos) {
        problem(ptr + "/file", who + ": the path contains a NUL byte", "");
        return;
      }
      const std::string key = canonical(path);  // ./a.json, a.json and a symlink are one file
      if (!key.empty() && std::find(stack.begin(), stack.end(), key) != stack.end()) {
        problem(ptr + "/file",
                who + ": subsystem file includes itself: " + chain(stack) + " -> " + key,
                "a diagram cannot contain itself");
        return;
      }
      inner_doc = read(path, where, who);
      if (!inner_doc) return;
      inner_file = path;
      inner_dir = dir_of(path);
      inner_stack.push_back(key);
    } else {
      inner_doc = std::shared_ptr<const Json>(&b["diagram"], [](const Json*) {});  // not owned
      inner_prefix = prefix_ + ptr + "/diagram";
      scope = params;
    }
    DiagramFile inner;
    Loader sub(session_);
    sub.instance_path_ = instance_path_ + name + "/";
    const std::size_t before = session_.total_problems;
    sub.build(*inner_doc, inner_file, inner_prefix, inner_dir, scope, overrides, inner_stack, inner,
              depth + 1);
    if (session_.total_problems > before) return;
    try {
      out.diagram.add_subsystem(name, inner.diagram);
      failed.erase(name);
    } catch (const Error& e) {
      problem(ptr, e.what(), "");
    }
  }

  static std::string chain(const std::vector<std::string>& stack) {
    std::string text;
    for (const auto& f : stack) text += (text.empty() ? "" : " -> ") + f;
    return text;
  }

  void add_connection(const Json& c, const std::string& ptr, Diagram& d,
                      const std::set<std::string>& failed) {
    std::string from;
    std::vector<std::string> to;
    if (c.is_array() && c.size() == 2 && c[0].is_string() && c[1].is_string()) {
      from = c[0];
      to = {c[1]};
    } else if (c.is_object() && c.contains("from") && c["from"].is_string() && c.contains("to")) {
      from = c["from"];
      if (c["to"].is_string()) {
        to = {c["to"]};
      } else if (c["to"].is_array()) {
        for (const auto& t : c["to"]) {
          if (!t.is_string()) {
            problem(ptr + "/to", "targets must be \"block.port\" strings", "");
            return;
          }
          to.push_back(t);
        }
      } else {
        problem(ptr + "/to", "must be \"block.port\" or an array of them", "");
        return;
      }
    } else {
      problem(ptr, "a connection is [\"from.port\", \"to.port\"] or {\"from\": ..., \"to\": ...}",
              "");
      return;
    }
    auto block_of = [](const std::string& s) { return s.substr(0, s.rfind('.')); };
    if (failed.count(block_of(from))) return;  // already reported
    for (const auto& t : to) {
      if (failed.count(block_of(t))) continue;
      try {
        d.connect(from, t);
      } catch (const Error& e) {
        problem(ptr, e.what(), "");
      }
    }
  }

  // The settings together (t_end > t_start, the number of output samples...): validate
  // rejects what simulate() would.
  void check_simulation(const Json& doc, const SimOptions& o) {
    try {
      check_sim_options(o);
    } catch (const ParamError& e) {
      const bool given = doc.contains("simulation") && doc["simulation"].is_object() &&
                         doc["simulation"].contains(e.param());
      problem(given ? "/simulation/" + e.param() : "/simulation", e.detail(), e.hint());
    }
  }

  // `uses`: where to record what each setting uses ("simulation/t_end"), or nullptr.
  void read_simulation(const Json& s, DiagramParameters& params, SimOptions& o,
                       std::map<std::string, std::set<std::string>>* uses) {
    if (!s.is_object()) {
      problem("/simulation", "must be an object", "");
      return;
    }
    const auto& table = sim_option_table();
    Json resolved = Json::object();  // known keys, expressions evaluated in numeric settings
    for (auto it = s.begin(); it != s.end(); ++it) {
      const ParamSpec* spec = table.find(it.key());
      if (!spec) {
        std::vector<std::string> keys;
        for (const auto& row : table.specs()) keys.push_back(row.name);
        problem("/simulation/" + token(it.key()),
                "unknown setting \"" + it.key().substr(0, 60) + "\"",
                suggestion_hint(it.key(), keys));
        continue;
      }
      try {
        if (uses) params.begin_uses();
        try {
          resolved[it.key()] = evaluate_param(it.value(), spec, params);
        } catch (...) {
          if (uses) params.end_uses();
          throw;
        }
        if (uses) (*uses)["simulation/" + it.key()] = params.end_uses();
      } catch (const Error& e) {
        problem("/simulation/" + token(it.key()), e.detail(), e.hint());
      }
    }
    for (auto it = resolved.begin(); it != resolved.end(); ++it) {
      try {
        o = sim_options_from_json(Json{{it.key(), it.value()}}, o);
      } catch (const ParamError& e) {
        problem("/simulation/" + token(it.key()), e.detail(), e.hint());
      }
    }
  }

  Session& session_;
  const Registry& registry_;
  std::vector<std::string>& problems_;
  std::string file_;
  std::string prefix_;         // JSON pointer of this document inside its file (inline subsystems)
  std::string instance_path_;  // "" at the top, "a/b/" inside subsystems a and b
};

void apply_block_overrides(DiagramFile& f, const std::vector<Override>& block_overrides,
                           const Session& session, std::vector<std::string>& problems) {
  for (const auto& o : block_overrides) {
    try {
      set_block_parameter(f.diagram, f.parameters, o, session.registry);
    } catch (const Error& e) {
      problems.push_back(override_text(session.options, o.target) + ": " + e.what());
    }
  }
}

// Logged names must exist: validate rejects what run would.
void check_log(const Model& model, const Json& doc, const std::vector<std::string>& log,
               const std::string& origin, std::vector<std::string>& problems) {
  const bool top = doc.is_object() && doc.contains("log") && doc["log"].is_array();
  std::vector<std::string> names;  // the first few thousand signals, for hints
  for (std::size_t i = 0; i < model.signals().size() && i < 5000; ++i)
    names.push_back(model.signals()[i].name);
  for (std::size_t i = 0; i < log.size(); ++i) {
    if (model.find_signal(log[i]) || model.find_block(log[i]) >= 0) continue;
    const bool here = top && i < doc["log"].size() && doc["log"][i] == log[i];
    problems.push_back(origin + ":" + (here ? "/log/" + std::to_string(i) : "/simulation/log") +
                       ": cannot log " + quoted(log[i]) +
                       ": no such signal. Hint: " + suggestion_hint(log[i], names));
  }
}

DiagramFile finish(std::shared_ptr<const Json> source, const std::string& origin,
                   const std::string& base_dir, Session& session, const std::string& path) {
  const Json& doc = *source;
  Json param_overrides = Json::object();
  std::vector<Override> block_overrides;
  for (const auto& o : session.options.overrides) {
    if (o.target.find('.') == std::string::npos)
      param_overrides[o.target] = o.value;
    else
      block_overrides.push_back(o);
  }
  auto& problems = session.problems;
  DiagramFile out;
  out.path = path;
  out.origin = origin;
  out.base_dir = base_dir;
  out.source = std::move(source);
  Loader loader(session);
  const std::string self = path.empty() ? "" : canonical(path);
  loader.build(doc, origin, "", base_dir, {}, param_overrides,
               self.empty() ? std::vector<std::string>{} : std::vector<std::string>{self}, out, 0);
  if (problems.empty()) apply_block_overrides(out, block_overrides, session, problems);
  out.unchecked = session.unchecked;
  for (const auto& [alias, use] : session.aliases_used)
    if (use.second > 1)
      session.notes[use.first] += " (and in " + std::to_string(use.second - 1) + " more block" +
                                  (use.second > 2 ? "s)" : ")");
  out.notes = session.notes;
  if (problems.empty() && out.unchecked.empty()) {
    try {
      if (session.options.algebraic_loops)
        out.options.algebraic_loops = *session.options.algebraic_loops;
      // Unconnected inputs, algebraic loops.
      out.model = std::make_shared<const Model>(out.diagram, model_options(out.options));
      check_log(*out.model, doc, out.options.log, origin, problems);
    } catch (const Error& e) {
      problems.push_back(origin + ": " + e.what());
    }
  }
  const std::size_t total = std::max(session.total_problems, problems.size());
  if (!problems.empty()) {
    std::string msg =
        total == 1 ? problems[0] : std::to_string(total) + " problems in " + origin + ":";
    if (total > 1)
      for (const auto& p : problems) msg += "\n  " + p;
    if (total > problems.size())
      msg += "\n  ... and " + std::to_string(total - problems.size()) + " more";
    throw DiagramError(msg);
  }
  return out;
}

}  // namespace

DiagramFile load_diagram_file(const std::string& path, const LoadOptions& options,
                              const Registry& registry) {
  Session session(registry, options);
  Loader reader(session);
  const auto doc = reader.read(path, path);
  if (!doc) throw DiagramError(session.problems.front());
  return finish(doc, path, dir_of(path), session, path);
}

DiagramFile load_diagram_file(const std::string& path, const std::vector<Override>& overrides,
                              const Registry& registry) {
  LoadOptions options;
  options.overrides = overrides;
  return load_diagram_file(path, options, registry);
}

DiagramFile load_diagram_json(const Json& doc, const std::string& origin,
                              const std::string& base_dir, const LoadOptions& options,
                              const Registry& registry) {
  Session session(registry, options);
  return finish(std::make_shared<const Json>(doc), origin, base_dir, session, "");
}

DiagramFile load_diagram_json(const Json& doc, const std::string& origin,
                              const std::string& base_dir, const std::vector<Override>& overrides,
                              const Registry& registry) {
  LoadOptions options;
  options.overrides = overrides;
  return load_diagram_json(doc, origin, base_dir, options, registry);
}

Json parse_json_text(const std::string& text, const std::string& origin) {
  Json out;
  JsonReadError err;
  if (!read_json(text, out, err)) throw DiagramError(origin + ":" + err.where + ": " + err.what);
  return out;
}

}  // namespace blocksim
