// Timing and memory helpers shared by the benchmarks.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace bench {

using clock_type = std::chrono::steady_clock;

inline double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Resident memory of this process in MiB (Linux /proc/self/status: VmRSS now, VmHWM its peak
// since the last reset_peak_memory(), which sets the peak to the current value); -1 where
// unavailable. peak - current at the reset = what a piece of work added at its peak.
inline double status_mib(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k = key;
  while (std::getline(in, line))
    if (line.rfind(k, 0) == 0) return std::stod(line.substr(k.size())) / 1024.0;
  return -1;
}
inline double current_memory_mib() { return status_mib("VmRSS:"); }
inline double peak_memory_mib() { return status_mib("VmHWM:"); }
// Resets the peak and returns the current resident memory.
inline double reset_peak_memory() {
  std::ofstream("/proc/self/clear_refs") << "5";
  return current_memory_mib();
}

// The same hand-written program linked to Debian's libsundials (handwritten_debian, built when
// the system has libsundials-dev): its median time over `reps` runs, NaN where it is missing.
struct Reference {
  double seconds = std::nan("");
  long steps = 0;
};
inline Reference debian_reference(int reps, const std::string& args) {
  Reference r;
#ifdef HANDWRITTEN_DEBIAN
  // The path in single quotes (a build folder may have spaces); args are numbers and names.
  const std::string command =
      "'" + std::string(HANDWRITTEN_DEBIAN) + "' " + std::to_string(reps) + " " + args;
  if (FILE* p = popen(command.c_str(), "r")) {
    if (std::fscanf(p, "%lf %ld", &r.seconds, &r.steps) != 2) r.seconds = std::nan("");
    if (pclose(p) != 0) r.seconds = std::nan("");
  }
#else
  (void)reps;
  (void)args;
#endif
  return r;
}

}  // namespace bench
