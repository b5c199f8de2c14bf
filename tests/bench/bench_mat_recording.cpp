// MAT recording memory benchmark: the MAT writer (io/RecordFormat.h) fed as the Recorder's
// writer thread feeds it during a 1 kHz hardware run: one chunk of 50 rows and a verified
// flush every 50 ms, here back to back (as fast as the disk allows). After every simulated
// hour (72,000 chunks) it prints VmRSS, VmHWM and the wall time of that hour's writes: both
// stay flat when the writer keeps no per-chunk state. The file is removed at the end (its
// consolidation is the Recorder's close(), not measured here).
//
//   bench_mat_recording [--hours H] [--lanes N] [--file PATH]
//   --hours  simulated hours (1..24, default 2); --lanes 1..3 (default 1, a hardware run)
//   --file   default /tmp/bench_mat_recording.mat
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "ProcMemory.h"
#include "io/RecordFormat.h"
#include "io/Recording.h"
#include "model/PlantParams.h"

int main(int argc, char** argv) {
    using namespace ehss;
    long hours = 2, lanes = 1;
    std::string path = "/tmp/bench_mat_recording.mat";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        char* end = nullptr;
        if (i + 1 < argc && (a == "--hours" || a == "--lanes")) {
            const long v = std::strtol(argv[++i], &end, 10);
            const long hi = a == "--hours" ? 24 : 3;
            if (*end != '\0' || v < 1 || v > hi) {
                std::fprintf(stderr, "bench_mat_recording: %s '%s' must be an integer 1..%ld\n", a.c_str(), argv[i], hi);
                return 2;
            }
            (a == "--hours" ? hours : lanes) = v;
        } else if (i + 1 < argc && a == "--file") {
            path = argv[++i];
        } else {
            std::fprintf(stderr, "usage: bench_mat_recording [--hours 1..24] [--lanes 1..3] [--file PATH]\n");
            return 2;
        }
    }
    io::RecordingInfo info;
    info.experiment = "harmonic";
    info.controller = "absmc";
    info.profile = "paper";
    info.sampleTime_s = 1e-3;
    for (long l = 0; l < lanes; ++l) info.supplies.push_back(static_cast<model::SupplyKind>(l));
    const auto columns = io::recordingColumns(info);
    auto format = io::makeMatFormat(path, io::headerJson(info), columns);
    constexpr std::size_t kRows = 50;             // 50 ms at 1 kHz per flush
    constexpr long kChunksPerHour = 3600 * 20;    // one per 50 ms
    std::vector<double> rows(kRows * columns.size());
    double rss = 0.0, hwm = 0.0;
    bench::processMemory_MB(rss, hwm);
    std::printf("%zu columns, %zu rows per chunk; start: VmRSS %.1f MB\n", columns.size(), kRows, rss);
    std::printf("%6s %10s %10s %14s\n", "hour", "VmRSS_MB", "VmHWM_MB", "hour_wall_s");
    std::uint64_t tick = 0;
    for (long h = 1; h <= hours; ++h) {
        const auto t0 = std::chrono::steady_clock::now();
        for (long c = 0; c < kChunksPerHour; ++c) {
            for (std::size_t r = 0; r < kRows; ++r, ++tick) {
                for (std::size_t k = 0; k < columns.size(); ++k) rows[r * columns.size() + k] = 1e-3 * static_cast<double>(tick + k);
            }
            format->writeRows(rows.data(), kRows, columns.size());
            format->flush();
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        bench::processMemory_MB(rss, hwm);
        std::printf("%6ld %10.1f %10.1f %14.1f\n", h, rss, hwm, wall);
        std::fflush(stdout);
    }
    format.reset();
    std::remove(path.c_str());
    return 0;
}
