#include "blocksim/blocks/to_file.hpp"

#include <cstdio>
#include <mutex>
#include <optional>
#include <set>

#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"
#include "blocksim/sim_options.hpp"

namespace blocksim {
namespace {

// The files open for writing by some run in this process, so that two runs never write one
// file at the same time (the second would silently replace the first's).
std::mutex& open_mutex() {
  static std::mutex m;
  return m;
}
std::set<std::string>& open_paths() {
  static std::set<std::string> s;
  return s;
}

class FileWork : public Work {
 public:
  ~FileWork() override { release(); }
  // Opens the run's file (a temporary one until finish()) and writes the header; throws Error.
  void open(const SimOptions& o, const std::string& name, int width) {
    const std::string path = resolve_output_name(o.out_dir, name, o.run_index, o.overwrite);
    {
      const std::lock_guard<std::mutex> lock(open_mutex());
      if (!open_paths().insert(path).second)
        throw Error("\"" + excerpt(path, 200) + "\" is being written by another run",
                    "put {run} in the name to give each run its own file");
    }
    path_ = path;  // ours now: released when the run ends
    file_.emplace(path_, o.overwrite);
    std::string header = "t";
    for (int k = 0; k < width; ++k) header += width == 1 ? ",u" : ",u[" + std::to_string(k) + "]";
    file_->write(header + "\n");
  }
  void write(double t, const double* u, int width) {
    char buf[32];
    std::string& row = row_;
    row.clear();
    row.append(buf, static_cast<std::size_t>(std::snprintf(buf, sizeof buf, "%.17g", t)));
    for (int k = 0; k < width; ++k)
      row.append(buf, static_cast<std::size_t>(std::snprintf(buf, sizeof buf, ",%.17g", u[k])));
    row += '\n';
    file_->write(row);  // throws at a failed write: the run fails, and no file is left
  }
  bool is_open() const { return file_.has_value(); }
  void finish() override {
    if (!file_) return;
    try {
      file_->commit();
    } catch (...) {
      release();
      throw;
    }
    release();
  }
  // Nothing to keep: a continued run writes its file anew.
  bool save(std::vector<double>&) const override { return true; }
  bool restore(const double*, std::size_t n) override { return n == 0; }

 private:
  void release() {
    file_.reset();  // an unfinished file is removed
    if (path_.empty()) return;
    const std::lock_guard<std::mutex> lock(open_mutex());
    open_paths().erase(path_);
    path_.clear();
  }
  std::string path_;
  std::optional<OutputFile> file_;
  std::string row_;
};

}  // namespace

const ParamTable<ToFile::Params>& ToFile::param_table() {
  static const auto t =
      ParamTable<Params>()
          .string("file", &Params::file,
                  "CSV file to write, relative to the output folder the user chose (--out-dir, "
                  "out_dir=); \"{run}\": the run's number")
          .required()
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

ToFile::ToFile(const Params& p) : file_(p.file), width_(p.width) {
  declare_file_written(file_, "file");
  declare_no_time_events();
  declare_observer();
  request_step_hook(/*reads_outputs=*/false);
  add_input("u", width_);
  provide_partials();  // no outputs: nothing depends on it
}

void ToFile::calc_output(const Context&, int, double*) const {}

std::unique_ptr<Work> ToFile::make_work() const { return std::make_unique<FileWork>(); }

void ToFile::on_step_accepted(const Context& ctx, Work& work) const {
  auto& w = static_cast<FileWork&>(work);
  if (!w.is_open()) w.open(ctx.options(), file_, width_);  // the run's first point
  w.write(ctx.time(), ctx.input(0), width_);
}

}  // namespace blocksim
