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
// Causes, on the evidence of every residual over the evidence window (classify_s from the
// crossing: plain means and RMS of each signal over the window, and how the chamber pressures
// moved against each other). A mean is evidence when it exceeds evidence_fraction of its
// signal's threshold. In this order:
//   one signal off by a steady amount (|mean| >= steady_fraction x its RMS), the means of the
//   others below quiet_fraction of their thresholds     -> transmitter drift on that signal (on
//                                                            v: a force, the motion cause below)
//   ps below the twin (the chambers follow it)            -> pump or PRV fault (supply below the twin)
//   p1 and p2 closer to each other than the twin, one down and one up
//                                                         -> internal leakage up or valve flow
//                                                            gain down (worn spool)
//   p1 and p2 further apart than the twin, or both above it
//                                                         -> a load force the twin does not have
//   p1 and p2 both below the twin                         -> external leakage up or a pressure loss
//   motion (x, v) off, chamber pressures as the twin's    -> friction or a load force
// "Closer" is measured, not guessed from signs: the mean of -(r_p1 - r_p2) sgn(p1 - p2 of the
// twin), against the chambers' mean threshold; pushed apart is the same statistic below
// -evidence_fraction. The alarm keeps its crossing time.
// Clocks: the monitor judges on loop time (update's loop_s: classify_s passes while a run is
// held), and reports an alarm at the experiment time of its crossing. Rows that are not judged
// (approach, hold, tripped: TwinTick::judged false, the rule of TwinWatch, rig/TwinWatch.h)
// leave every statistic as it is.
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
    // The evidence window: an alarm's cause is read this long (loop time) after its statistic
    // crossed the threshold, from the residuals of that window (the means of a step need a few
    // time constants to tell a steady offset from a leak); the alarm keeps the crossing time.
    double classify_s = 0.4;
    // An alarm re-arms when its moving RMS falls below this fraction of the threshold.
    double rearm_fraction = 0.5;
    // A window mean is evidence of a cause above this fraction of its signal's threshold.
    double evidence_fraction = 0.5;
    // A steady offset: the window's |mean| is at least this fraction of its RMS.
    double steady_fraction = 0.8;
    // The others are quiet (a drift on one signal): their window |mean| below this fraction
    // of their thresholds.
    double quiet_fraction = 0.5;
};

// One row for the monitor.
struct TwinTick {
    double loop_s = 0.0;        // loop time: the monitor's clock (classify_s, settle_s)
    double experiment_s = 0.0;  // experiment time: an alarm's reported time
    double dt_s = 0.0;          // the measurement interval before this row
    bool judged = true;         // false: approach, hold or tripped (no statistic changes)
};

// What a twin on the built-in thresholds says of itself (run --json's twin.note, the GUI).
inline constexpr const char* kUncommissionedTwinNote =
    "uncommissioned: the twin runs on built-in thresholds, which fit only a rig that is the model; "
    "commission it on this rig (ehss-lab: Rig > Commission twin, or ehss-cli twin-baseline)";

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
    // One row; returns how many alarms rose at it.
    int update(const TwinTick& tick, const TwinSample& sample) noexcept;
    // A judged row on one clock.
    int update(double t_s, const TwinSample& sample, double dt_s) noexcept {
        return update(TwinTick{t_s, t_s, dt_s, true}, sample);
    }
    // The twin is settled (settle_s of valid rows after its anchor): rows count from now.
    bool settled() const { return since_s_ >= config_.settle_s - 1e-12; }

    // The run ended (or tripped) before a pending alarm's cause was read: classify them with
    // the means so far (the alarms keep their crossing times). Returns how many rose.
    int flushPending() noexcept;

    std::size_t alarmCount() const { return count_.load(std::memory_order_acquire); }  // any thread
    const TwinAlarm& alarm(std::size_t i) const { return alarms_[i]; }
    std::uint64_t alarmsDropped() const { return dropped_; }
    const ResidualStats& stats() const { return stats_; }
    const std::array<double, kTwinSignals>& movingRms() const { return rms_; }
    const MonitorConfig& config() const { return config_; }

    // The evidence of one pending alarm: sums over its window (see the causes above).
    struct Evidence {
        std::uint64_t n = 0;
        std::array<double, kTwinSignals> sum{}, sumSq{};
        double closer = 0.0;  // sum of -(r_p1 - r_p2) sgn(p1 - p2 of the twin)
    };

private:
    const char* cause(std::size_t signal) const noexcept;
    void raise(std::size_t signal) noexcept;

    MonitorConfig config_;
    std::array<double, kTwinSignals> meanSq_{}, mean_{}, rms_{};
    std::array<bool, kTwinSignals> raised_{}, pending_{};
    std::array<double, kTwinSignals> pendingSince_{}, pendingPeak_{}, pendingAt_{};  // loop, peak, experiment
    std::array<Evidence, kTwinSignals> evidence_{};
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
// The same check of a baseline object read elsewhere (a setup's "twin_baseline"); source names
// it in messages.
MonitorConfig twinBaselineFromJson(const nlohmann::json& j, const std::string& source);

}  // namespace ehss::rig
