#pragma once
// Watches the shadow twin's residuals and raises alarms (warnings, never safety trips) when a
// residual statistic leaves its band.
//
// Statistic: per signal, the exponentially weighted moving RMS of the residual (time constant
// window_s), beside its exponentially weighted mean (its sign and steadiness say which fault it
// is). An alarm rises when the moving RMS exceeds the signal's threshold, and re-arms once it
// falls below half of it: one alarm per episode and signal. Thresholds come from a clean run
// (baselineThresholds: a factor over the largest moving RMS seen there, with a floor) or are the
// defaults below.
//
// Causes, from the pattern of the mean residuals (r = measured - twin), in this order:
//   one signal off by a steady amount, others fine  -> transmitter drift on that signal
//   ps below the twin (the chambers follow it)      -> pump or PRV fault (supply below the twin)
//   p1 and p2 closer to each other than the twin    -> internal leakage up
//   p1 and p2 both below the twin                   -> external leakage up or a pressure loss
//   motion (x, v) off at the same command           -> valve flow gain (worn spool) or friction
// The cause is read classify_s after the crossing (the alarm keeps the crossing time).
// The loop thread calls update() every tick: no allocation, alarms in a fixed-size list.
// Another thread (the GUI's drain) may read the alarms while it runs: an alarm is written in
// full before alarmCount() (release/acquire) counts it, and never changes afterwards.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "rig/ShadowTwin.h"

namespace ehss::rig {

struct MonitorConfig {
    double window_s = 0.25;  // time constant of the moving RMS and mean
    // Moving-RMS thresholds (SI) per signal: x, v, p1, p2, ps.
    std::array<double, kTwinSignals> threshold{2e-4, 1e-2, 2e5, 2e5, 2e5};
    double settle_s = 0.5;  // no alarm this soon after the twin is anchored
    // An alarm's cause is read this long after its statistic crossed the threshold (the means
    // of a step need a few time constants to tell a steady offset from a leak); the alarm keeps
    // the crossing time.
    double classify_s = 0.4;
};

struct TwinAlarm {
    TwinSignal signal = TwinSignal::P1;
    double t_s = 0.0;
    // The largest moving RMS from the crossing to the reading of the cause, against the
    // threshold it crossed (SI): the statistic is never below its threshold.
    double statistic = 0.0, threshold = 0.0;
    double mean = 0.0;                         // moving mean of the residual at that time
    const char* cause = "";                    // static text
};

// Every cause an alarm can give (TwinAlarm::cause points at one of them): static English text,
// which front ends translate by the text itself (ehss-lab: context "TwinCause").
std::span<const char* const> twinCauses() noexcept;

struct ResidualStats {
    std::uint64_t count = 0;
    std::array<double, kTwinSignals> sumSquares{}, maxAbs{};
    double rms(std::size_t i) const;
};

class ResidualMonitor {
public:
    static constexpr std::size_t kMaxAlarms = 64;

    explicit ResidualMonitor(const MonitorConfig& config = {});
    void reset() noexcept;
    // One tick at time t_s; returns how many alarms rose at it.
    int update(double t_s, const TwinSample& sample, double dt_s) noexcept;

    // The run ended (or tripped) before a pending alarm's cause was read: classify them with
    // the means so far (the alarms keep their crossing times). Returns how many rose.
    int flushPending() noexcept;

    std::size_t alarmCount() const { return count_.load(std::memory_order_acquire); }  // any thread
    const TwinAlarm& alarm(std::size_t i) const { return alarms_[i]; }
    std::uint64_t alarmsDropped() const { return dropped_; }
    const ResidualStats& stats() const { return stats_; }
    const std::array<double, kTwinSignals>& movingRms() const { return rms_; }
    const MonitorConfig& config() const { return config_; }

private:
    const char* cause(std::size_t signal) const noexcept;
    void raise(std::size_t signal) noexcept;

    MonitorConfig config_;
    std::array<double, kTwinSignals> meanSq_{}, mean_{}, rms_{};
    std::array<bool, kTwinSignals> raised_{}, pending_{};
    std::array<double, kTwinSignals> pendingSince_{}, pendingPeak_{};
    double since_s_ = 0.0;
    std::array<TwinAlarm, kMaxAlarms> alarms_{};
    std::atomic<std::size_t> count_{0};
    std::uint64_t dropped_ = 0;
    ResidualStats stats_;
};

// Thresholds from a clean run's largest moving RMS per signal: factor times it, at least floor.
std::array<double, kTwinSignals> baselineThresholds(const std::array<double, kTwinSignals>& largestMovingRms,
                                                    double factor = 3.0,
                                                    const std::array<double, kTwinSignals>& floor = {5e-5, 2e-3, 3e4,
                                                                                                     3e4, 3e4});

// A twin baseline file (ehss-cli twin-baseline --out): {"format": "ehss-lab twin baseline 1",
// "window_s": W, "thresholds": {"x": m, "v": m/s, "p1": Pa, "p2": Pa, "ps": Pa}}. Reading checks
// every value (positive, finite) and throws std::invalid_argument naming the file and the key.
nlohmann::json twinBaselineJson(const MonitorConfig& config);
MonitorConfig loadTwinBaseline(const std::string& path);

}  // namespace ehss::rig
