#pragma once
// The one latency histogram of the project: a fixed-bin histogram of durations (round-trip
// times of the fieldbus transactions in ModbusBackend, wake-up lateness of the live loop in
// experiment::LiveRun): 1 us bins up to 1 ms, 100 us bins up to 100 ms, one overflow bin.
// record() is lock-free and allocation-free (one writer); stats() may be called from any
// thread. A negative duration counts as 0.
#include <array>
#include <atomic>
#include <cstdint>

namespace ehss::rig {

class DurationHistogram {
public:
    struct Stats {
        std::uint64_t count = 0;
        double p50_s = 0.0, p99_s = 0.0, p999_s = 0.0, max_s = 0.0, mean_s = 0.0;
    };
    void record(std::int64_t duration_ns) noexcept;
    Stats stats() const noexcept;  // percentiles are bin upper edges; max and mean are exact
    void reset() noexcept;

private:
    static constexpr int kFineBins = 1000;
    static constexpr int kCoarseBins = 990;
    static constexpr int kBins = kFineBins + kCoarseBins + 1;
    static double binUpper_s(int bin) noexcept;
    std::array<std::atomic<std::uint64_t>, kBins> bins_{};
    std::atomic<std::uint64_t> count_{0};
    std::atomic<std::int64_t> max_ns_{0};
    std::atomic<std::int64_t> sum_ns_{0};
};

}  // namespace ehss::rig
