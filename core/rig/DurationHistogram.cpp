#include "rig/DurationHistogram.h"

#include <algorithm>

namespace ehss::rig {

void DurationHistogram::record(std::int64_t ns) noexcept {
    if (ns < 0) ns = 0;
    int bin;
    if (ns < 1'000'000) bin = static_cast<int>(ns / 1000);
    else if (ns < 100'000'000) bin = kFineBins + static_cast<int>((ns - 1'000'000) / 100'000);
    else bin = kBins - 1;
    bins_[bin].fetch_add(1, std::memory_order_relaxed);
    count_.fetch_add(1, std::memory_order_relaxed);
    sum_ns_.fetch_add(ns, std::memory_order_relaxed);
    std::int64_t m = max_ns_.load(std::memory_order_relaxed);
    while (ns > m && !max_ns_.compare_exchange_weak(m, ns, std::memory_order_relaxed)) {
    }
}

double DurationHistogram::binUpper_s(int bin) noexcept {
    if (bin < kFineBins) return (bin + 1) * 1e-6;
    if (bin < kBins - 1) return 1e-3 + (bin - kFineBins + 1) * 1e-4;
    return 1e9;
}

DurationHistogram::Stats DurationHistogram::stats() const noexcept {
    Stats s;
    s.count = count_.load(std::memory_order_relaxed);
    s.max_s = static_cast<double>(max_ns_.load(std::memory_order_relaxed)) * 1e-9;
    if (s.count == 0) return s;
    s.mean_s = static_cast<double>(sum_ns_.load(std::memory_order_relaxed)) * 1e-9 / static_cast<double>(s.count);
    const double targets[3] = {0.5, 0.99, 0.999};
    double* outs[3] = {&s.p50_s, &s.p99_s, &s.p999_s};
    std::uint64_t cum = 0;
    int t = 0;
    for (int b = 0; b < kBins && t < 3; ++b) {
        cum += bins_[b].load(std::memory_order_relaxed);
        while (t < 3 && static_cast<double>(cum) >= targets[t] * static_cast<double>(s.count)) {
            *outs[t] = std::min(binUpper_s(b), s.max_s);
            ++t;
        }
    }
    for (; t < 3; ++t) *outs[t] = s.max_s;  // read while a record() was between count and bin
    return s;
}

void DurationHistogram::reset() noexcept {
    for (auto& b : bins_) b.store(0, std::memory_order_relaxed);
    count_.store(0);
    max_ns_.store(0);
    sum_ns_.store(0);
}

}  // namespace ehss::rig
