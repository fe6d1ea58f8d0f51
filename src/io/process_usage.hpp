// Resource use of the ibond process so far (getrusage(RUSAGE_SELF)): peak resident set size and CPU time, for
// solver_stats.json (`memory`, `time_s.cpu_user` / `cpu_system`). Linux reports ru_maxrss in KiB; here in bytes.
#pragma once

namespace ibond {

struct ProcessUsage {
  long long peak_rss_bytes = 0;  ///< largest resident set size of the process so far [bytes]
  double cpu_user_s = 0;         ///< user CPU time of the process so far (all threads) [s]
  double cpu_system_s = 0;       ///< system CPU time of the process so far [s]
};

ProcessUsage processUsage();

}  // namespace ibond
