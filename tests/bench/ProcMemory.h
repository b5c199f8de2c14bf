#pragma once
// This process's resident memory from /proc/self/status (Linux), for the memory benchmarks.
#include <cstdlib>
#include <fstream>
#include <string>

namespace ehss::bench {

// VmRSS (resident now) and VmHWM (its peak) in MB; 0 where not reported.
inline void processMemory_MB(double& rss, double& hwm) {
    std::ifstream f("/proc/self/status");
    std::string line;
    rss = hwm = 0.0;
    while (std::getline(f, line)) {
        if (line.rfind("VmRSS:", 0) == 0) rss = std::atof(line.c_str() + 6) / 1024.0;
        if (line.rfind("VmHWM:", 0) == 0) hwm = std::atof(line.c_str() + 6) / 1024.0;
    }
}

}  // namespace ehss::bench
