#include "blocksim/blocks/to_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <set>

#include "blocksim/errors.hpp"

namespace blocksim {
namespace {

// The paths open for writing by some run in this process, so that two runs never interleave
// rows in one file.
std::mutex& open_mutex() {
  static std::mutex m;
  return m;
}
std::set<std::string>& open_paths() {
  static std::set<std::string> s;
  return s;
}
std::atomic<long> next_run{0};

class FileWork : public Work {
 public:
  ~FileWork() override { close(); }
  // Opens the run's file and writes the header; throws Error.
  void open(const std::string& pattern, int width) {
    std::string path = pattern;
    const auto at = path.find("{run}");
    if (at != std::string::npos) path.replace(at, 5, std::to_string(next_run++));
    {
      const std::lock_guard<std::mutex> lock(open_mutex());
      if (!open_paths().insert(path).second)
        throw Error("ToFile: \"" + path + "\" is already being written by another run",
                    "put {run} in the path to give each run its own file");
    }
    path_ = path;  // ours now: released when the run ends
    file_ = std::fopen(path_.c_str(), "w");
    if (!file_) {
      const std::string why = std::strerror(errno);
      release();
      throw Error("ToFile: cannot write \"" + path + "\": " + why, "");
    }
    std::fputs("t", file_);
    for (int k = 0; k < width; ++k)
      width == 1 ? std::fputs(",u", file_) : std::fprintf(file_, ",u[%d]", k);
    std::fputs("\n", file_);
  }
  void write(double t, const double* u, int width) {
    std::fprintf(file_, "%.17g", t);
    for (int k = 0; k < width; ++k) std::fprintf(file_, ",%.17g", u[k]);
    std::fputs("\n", file_);
  }
  bool is_open() const { return file_ != nullptr; }
  // Nothing to keep: a continued run writes its file anew.
  bool save(std::vector<double>&) const override { return true; }
  bool restore(const double*, std::size_t n) override { return n == 0; }

 private:
  void close() {
    if (file_) std::fclose(file_);
    file_ = nullptr;
    if (!path_.empty()) release();
  }
  void release() {
    const std::lock_guard<std::mutex> lock(open_mutex());
    open_paths().erase(path_);
    path_.clear();
  }
  std::string path_;
  std::FILE* file_ = nullptr;
};

}  // namespace

const ParamTable<ToFile::Params>& ToFile::param_table() {
  static const auto t =
      ParamTable<Params>()
          .string("file", &Params::file,
                  "CSV file to write (\"{run}\": the run number; relative to the current "
                  "directory)")
          .required()
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

ToFile::ToFile(const Params& p) : file_(p.file), width_(p.width) {
  if (file_.empty()) throw ParamError("file", "must not be empty");
  declare_no_time_events();
  declare_observer();
  request_step_hook();
  add_input("u", width_);
  provide_partials();  // no outputs: nothing depends on it
}

void ToFile::calc_output(const Context&, int, double*) const {}

std::unique_ptr<Work> ToFile::make_work() const { return std::make_unique<FileWork>(); }

void ToFile::on_step_accepted(const Context& ctx, Work& work) const {
  auto& w = static_cast<FileWork&>(work);
  if (!w.is_open()) w.open(file_, width_);  // the run's first point
  w.write(ctx.time(), ctx.input(0), width_);
}

}  // namespace blocksim
