// Timing and memory helpers shared by the benchmarks.
#pragma once

#include <algorithm>
#include <chrono>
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

}  // namespace bench
