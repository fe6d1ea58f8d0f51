// getrusage of the ibond process (see process_usage.hpp).
#include "io/process_usage.hpp"

#include <sys/resource.h>

namespace ibond {

ProcessUsage processUsage() {
  rusage u{};
  ProcessUsage p;
  if (getrusage(RUSAGE_SELF, &u) != 0) return p;  // cannot fail for RUSAGE_SELF with a valid pointer
  p.peak_rss_bytes = static_cast<long long>(u.ru_maxrss) * 1024;  // Linux: KiB
  p.cpu_user_s = double(u.ru_utime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec);
  p.cpu_system_s = double(u.ru_stime.tv_sec) + 1e-6 * double(u.ru_stime.tv_usec);
  return p;
}

}  // namespace ibond
