#include "rig/ResidualMonitor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/JsonFile.h"

namespace ehss::rig {

double ResidualStats::rms(std::size_t i) const {
    return count ? std::sqrt(sumSquares[i] / static_cast<double>(count)) : 0.0;
}

ResidualMonitor::ResidualMonitor(const MonitorConfig& config) : config_(config) {}

void ResidualMonitor::reset() noexcept {
    meanSq_ = {};
    mean_ = {};
    rms_ = {};
    raised_ = {};
    pending_ = {};
    pendingSince_ = {};
    pendingPeak_ = {};
    pendingAt_ = {};
    evidence_ = {};
    since_s_ = 0.0;
    count_.store(0, std::memory_order_release);
    dropped_ = 0;
    stats_ = {};
}

namespace {
enum Cause {
    kDriftX, kDriftP1, kDriftP2, kDriftPs,
    kSupplyLow, kInternalLeak, kLoad, kExternalLeak, kMotion, kSupplyOff, kChamberOff, kCauseCount
};
constexpr const char* kCauseText[kCauseCount] = {
    "a steady offset on x alone: position transmitter drift (or a velocity transmitter offset)",
    "a steady offset on p1 alone: p1 transmitter drift",
    "a steady offset on p2 alone: p2 transmitter drift",
    "a steady offset on ps alone: ps transmitter drift",
    "supply pressure below the twin at the same command: pump or PRV fault",
    "p1 and p2 closer to each other than the twin: internal leakage up or valve flow gain down (worn spool)",
    "p1 and p2 pushed apart or both up against the twin: a load force the twin does not have",
    "p1 and p2 both below the twin: external leakage up or a pressure loss",
    "motion differs from the twin with the chamber pressures as the twin's: friction or a load force",
    "supply pressure differs from the twin: pump, PRV or ps transmitter",
    "chamber pressure differs from the twin: load, leakage or transmitter",
};
constexpr auto P1 = static_cast<std::size_t>(TwinSignal::P1), P2 = static_cast<std::size_t>(TwinSignal::P2),
               PS = static_cast<std::size_t>(TwinSignal::Ps);
}  // namespace

std::span<const char* const> twinCauses() noexcept { return kCauseText; }

const char* ResidualMonitor::cause(std::size_t s) const noexcept {
    const MonitorConfig& c = config_;
    // The window's means and RMS; an empty window (an alarm flushed at its crossing) reads the
    // moving ones.
    const Evidence& e = evidence_[s];
    std::array<double, kTwinSignals> mean = mean_, rms = rms_;
    double closer = 0.0;
    if (e.n > 0) {
        const auto n = static_cast<double>(e.n);
        for (std::size_t i = 0; i < kTwinSignals; ++i) {
            mean[i] = e.sum[i] / n;
            rms[i] = std::sqrt(e.sumSq[i] / n);
        }
        closer = e.closer / n;
    }
    // Each mean in units of its threshold.
    std::array<double, kTwinSignals> z{};
    for (std::size_t i = 0; i < kTwinSignals; ++i) z[i] = mean[i] / c.threshold[i];
    const double zCloser = closer / (0.5 * (c.threshold[P1] + c.threshold[P2]));
    // One signal off by a steady amount, the others quiet.
    bool othersQuiet = true;
    for (std::size_t i = 0; i < kTwinSignals; ++i) {
        if (i != s && std::abs(z[i]) >= c.quiet_fraction) othersQuiet = false;
    }
    // Not for v: the twin takes the measured velocity as its own every tick, so its velocity
    // residual is the tick's acceleration difference, a force (friction, load) the twin does
    // not have; a velocity transmitter offset shows in x instead (its position integrates it).
    constexpr Cause kDrift[kTwinSignals] = {kDriftX, kMotion, kDriftP1, kDriftP2, kDriftPs};
    if (othersQuiet && std::abs(mean[s]) >= c.steady_fraction * rms[s]) return kCauseText[kDrift[s]];
    const double ev = c.evidence_fraction;
    // The chambers are fed from ps: a supply below the twin pulls them down with it.
    if (z[PS] <= -ev) return kCauseText[kSupplyLow];
    // A leak between the chambers moves them towards each other, one down and one up; a load
    // pushes them apart, or both up (the oil column is stiff).
    if (zCloser >= ev && z[P1] * z[P2] < 0.0) return kCauseText[kInternalLeak];
    if (zCloser <= -ev || (z[P1] >= ev && z[P2] >= ev)) return kCauseText[kLoad];
    if (z[P1] <= -ev && z[P2] <= -ev) return kCauseText[kExternalLeak];
    if (s <= static_cast<std::size_t>(TwinSignal::Velocity)) return kCauseText[kMotion];
    if (s == PS) return kCauseText[kSupplyOff];
    return kCauseText[kChamberOff];
}

void ResidualMonitor::raise(std::size_t i) noexcept {
    pending_[i] = false;
    const std::size_t n = count_.load(std::memory_order_relaxed);
    if (n == kMaxAlarms) {
        ++dropped_;
        return;
    }
    alarms_[n] = {static_cast<TwinSignal>(i), pendingAt_[i], pendingPeak_[i], config_.threshold[i], mean_[i],
                  cause(i)};
    count_.store(n + 1, std::memory_order_release);  // published in full
}

int ResidualMonitor::flushPending() noexcept {
    int risen = 0;
    for (std::size_t i = 0; i < kTwinSignals; ++i) {
        if (pending_[i]) {
            raise(i);
            ++risen;
        }
    }
    return risen;
}

int ResidualMonitor::update(const TwinTick& tick, const TwinSample& sample) noexcept {
    int risen = 0;
    // The evidence window runs on loop time, whether or not this row is judged (a hold does
    // not delay a cause).
    for (std::size_t i = 0; i < kTwinSignals; ++i) {
        if (pending_[i] && tick.loop_s - pendingSince_[i] >= config_.classify_s - 1e-12) {
            raise(i);
            ++risen;
        }
    }
    if (!sample.valid) {  // no residual: an irregular tick is skipped, a re-anchor settles again
        if (sample.reanchored) since_s_ = 0.0;
        return risen;
    }
    since_s_ += tick.dt_s;
    if (!tick.judged) return risen;
    const double a = std::min(1.0, tick.dt_s / config_.window_s);
    ++stats_.count;
    for (std::size_t i = 0; i < kTwinSignals; ++i) {
        const double r = sample.residual[i];
        stats_.sumSquares[i] += r * r;
        stats_.maxAbs[i] = std::max(stats_.maxAbs[i], std::abs(r));
        meanSq_[i] += a * (r * r - meanSq_[i]);
        mean_[i] += a * (r - mean_[i]);
        rms_[i] = std::sqrt(meanSq_[i]);
    }
    const double predictedDp = sample.predicted[P1] - sample.predicted[P2];
    const double closer = -(sample.residual[P1] - sample.residual[P2]) *
                          (predictedDp > 0.0 ? 1.0 : predictedDp < 0.0 ? -1.0 : 0.0);
    for (std::size_t i = 0; i < kTwinSignals; ++i) {
        if (!pending_[i]) continue;
        Evidence& e = evidence_[i];
        ++e.n;
        for (std::size_t j = 0; j < kTwinSignals; ++j) {
            e.sum[j] += sample.residual[j];
            e.sumSq[j] += sample.residual[j] * sample.residual[j];
        }
        e.closer += closer;
        pendingPeak_[i] = std::max(pendingPeak_[i], rms_[i]);
    }
    if (!settled()) return risen;
    for (std::size_t i = 0; i < kTwinSignals; ++i) {
        if (raised_[i]) {
            if (!pending_[i] && rms_[i] < config_.rearm_fraction * config_.threshold[i]) raised_[i] = false;
            continue;
        }
        if (rms_[i] <= config_.threshold[i]) continue;
        raised_[i] = true;
        pending_[i] = true;
        pendingSince_[i] = tick.loop_s;
        pendingAt_[i] = tick.experiment_s;
        pendingPeak_[i] = rms_[i];
        evidence_[i] = {};
    }
    return risen;
}

std::array<double, kTwinSignals> baselineThresholds(const std::array<double, kTwinSignals>& largest, double factor,
                                                    const std::array<double, kTwinSignals>& floor) {
    std::array<double, kTwinSignals> t{};
    for (std::size_t i = 0; i < kTwinSignals; ++i) t[i] = std::max(floor[i], factor * largest[i]);
    return t;
}

nlohmann::json twinBaselineJson(const MonitorConfig& config) {
    nlohmann::json j{{"format", "ehss-lab twin baseline 1"}, {"window_s", config.window_s}};
    for (std::size_t i = 0; i < kTwinSignals; ++i) {
        j["thresholds"][twinSignalName(static_cast<TwinSignal>(i))] = config.threshold[i];
    }
    return j;
}

MonitorConfig loadTwinBaseline(const std::string& path) {
    return twinBaselineFromJson(model::readJsonFile(path, "twin baseline"), path);
}

MonitorConfig twinBaselineFromJson(const nlohmann::json& j, const std::string& path) {
    MonitorConfig c;
    auto positive = [&](const nlohmann::json& v, const std::string& key) {
        if (!v.is_number() || !(v.get<double>() > 0.0) || !std::isfinite(v.get<double>())) {
            throw std::invalid_argument(path + ": '" + key + "' must be a positive number, got " + model::quoteJson(v));
        }
        return v.get<double>();
    };
    if (!j.is_object() || j.value("format", std::string()) != "ehss-lab twin baseline 1") {
        throw std::invalid_argument(path + ": not a twin baseline (format 'ehss-lab twin baseline 1' expected)");
    }
    if (j.contains("window_s")) c.window_s = positive(j["window_s"], "window_s");
    if (!j.contains("thresholds") || !j["thresholds"].is_object()) {
        throw std::invalid_argument(path + ": 'thresholds' must be an object {x, v, p1, p2, ps}");
    }
    for (std::size_t i = 0; i < kTwinSignals; ++i) {
        const std::string name = twinSignalName(static_cast<TwinSignal>(i));
        if (!j["thresholds"].contains(name)) throw std::invalid_argument(path + ": 'thresholds." + name + "' is missing");
        c.threshold[i] = positive(j["thresholds"][name], "thresholds." + name);
    }
    return c;
}

}  // namespace ehss::rig
