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
    since_s_ = 0.0;
    count_.store(0, std::memory_order_release);
    dropped_ = 0;
    stats_ = {};
}

namespace {
enum Cause {
    kDriftX, kDriftV, kDriftP1, kDriftP2, kDriftPs,  // by TwinSignal
    kSupplyLow, kInternalLeak, kExternalLeak, kMotion, kSupplyOff, kChamberOff, kCauseCount
};
constexpr const char* kCauseText[kCauseCount] = {
    "a steady offset on x alone: position transmitter drift",
    "a steady offset on v alone: velocity transmitter drift",
    "a steady offset on p1 alone: p1 transmitter drift",
    "a steady offset on p2 alone: p2 transmitter drift",
    "a steady offset on ps alone: ps transmitter drift",
    "supply pressure below the twin at the same command: pump or PRV fault",
    "p1 and p2 closer to each other than the twin: internal leakage up",
    "p1 and p2 both below the twin: external leakage up or a pressure loss",
    "motion differs from the twin at the same command: valve flow gain (worn spool) or friction",
    "supply pressure differs from the twin: pump, PRV or ps transmitter",
    "chamber pressure differs from the twin: load, leakage or transmitter",
};
}  // namespace

std::span<const char* const> twinCauses() noexcept { return kCauseText; }

const char* ResidualMonitor::cause(std::size_t s) const noexcept {
    const auto P1 = static_cast<std::size_t>(TwinSignal::P1), P2 = static_cast<std::size_t>(TwinSignal::P2),
               PS = static_cast<std::size_t>(TwinSignal::Ps);
    auto significant = [&](std::size_t i) { return std::abs(mean_[i]) > 0.5 * config_.threshold[i]; };
    // One signal off by a steady amount (its mean carries its RMS), the others within their bands.
    bool othersQuiet = true;
    for (std::size_t i = 0; i < kTwinSignals; ++i) {
        if (i != s && rms_[i] > 0.5 * config_.threshold[i]) othersQuiet = false;
    }
    if (othersQuiet && std::abs(mean_[s]) > 0.8 * rms_[s]) return kCauseText[kDriftX + s];
    // The chambers are fed from ps: a supply below the twin pulls them down with it.
    if (significant(PS) && mean_[PS] < 0.0) return kCauseText[kSupplyLow];
    const bool chambers = significant(P1) && significant(P2);
    if (chambers && mean_[P1] * mean_[P2] < 0.0) return kCauseText[kInternalLeak];
    if (chambers && mean_[P1] < 0.0 && mean_[P2] < 0.0) return kCauseText[kExternalLeak];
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
    alarms_[n] = {static_cast<TwinSignal>(i), pendingSince_[i], pendingPeak_[i], config_.threshold[i], mean_[i],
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

int ResidualMonitor::update(double t_s, const TwinSample& sample, double dt_s) noexcept {
    if (!sample.valid) {  // no residual: an irregular tick is skipped, a re-anchor settles again
        if (sample.reanchored) since_s_ = 0.0;
        return 0;
    }
    since_s_ += dt_s;
    const double a = std::min(1.0, dt_s / config_.window_s);
    ++stats_.count;
    for (std::size_t i = 0; i < kTwinSignals; ++i) {
        const double r = sample.residual[i];
        stats_.sumSquares[i] += r * r;
        stats_.maxAbs[i] = std::max(stats_.maxAbs[i], std::abs(r));
        meanSq_[i] += a * (r * r - meanSq_[i]);
        mean_[i] += a * (r - mean_[i]);
        rms_[i] = std::sqrt(meanSq_[i]);
    }
    int risen = 0;
    if (since_s_ < config_.settle_s) return 0;
    for (std::size_t i = 0; i < kTwinSignals; ++i) {
        if (pending_[i]) pendingPeak_[i] = std::max(pendingPeak_[i], rms_[i]);
        if (pending_[i] && t_s - pendingSince_[i] >= config_.classify_s - 1e-12) {
            raise(i);
            ++risen;
        }
        if (raised_[i]) {
            if (!pending_[i] && rms_[i] < 0.5 * config_.threshold[i]) raised_[i] = false;
            continue;
        }
        if (rms_[i] <= config_.threshold[i]) continue;
        raised_[i] = true;
        pending_[i] = true;
        pendingSince_[i] = t_s;
        pendingPeak_[i] = rms_[i];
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
    const nlohmann::json j = model::readJsonFile(path, "twin baseline");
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
