#include "rig/SafetySupervisor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "model/Quintic.h"

namespace ehss::rig {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinLoadWindow_s = 0.2;

double sensorValue(const model::Measurement& y, int i) noexcept {
    switch (i) {
        case 0: return y.position_m;
        case 1: return y.velocity_m_s;
        case 2: return y.p1_Pa;
        case 3: return y.p2_Pa;
        default: return y.ps_Pa;
    }
}

bool isCommFailure(IoStatus st) noexcept {
    return st == IoStatus::Timeout || st == IoStatus::CommError || st == IoStatus::BadReply;
}

template <std::size_t N>
void copyText(std::array<char, N>& to, const char* from) noexcept {
    std::snprintf(to.data(), N, "%s", from ? from : "");
}

// Whether a trip of this cause carries the backend's words for the failure.
bool carriesDetail(TripCause c) noexcept {
    return c == TripCause::CommLoss || c == TripCause::OtherMaster || c == TripCause::BackendFault;
}

}  // namespace

const char* tripCauseName(TripCause c) {
    switch (c) {
        case TripCause::None: return "none";
        case TripCause::EmergencyStop: return "emergency stop";
        case TripCause::CommLoss: return "communication loss";
        case TripCause::DeviceFault: return "device fault";
        case TripCause::BackendFault: return "backend fault";
        case TripCause::SensorNaN: return "sensor not a number";
        case TripCause::SensorRange: return "sensor out of range";
        case TripCause::SensorFrozen: return "sensors frozen";
        case TripCause::PositionLimit: return "position soft limit";
        case TripCause::PressureLimit: return "pressure limit";
        case TripCause::ValveRate: return "valve command rate";
        case TripCause::CommandNotFinite: return "command not a number";
        case TripCause::FollowingError: return "following error";
        case TripCause::Overload: return "loop overload";
        case TripCause::OtherMaster: return "rig in use by another master";
        case TripCause::RecordingFailed: return "recording failed";
    }
    return "?";
}

namespace {

// A device fault in words: the status word, its raw value and its set bits by the map's names,
// then what the operator can do (the set fault bits' remedies). No lane: a hardware run drives
// one supply.
std::string describeDeviceFault(const TripInfo& info) {
    const auto word = static_cast<std::uint16_t>(info.value >= 0.0 && info.value <= 65535.0 ? info.value : 0.0);
    char at[48];
    std::snprintf(at, sizeof at, " at t = %.3f s", info.experimentTime_s);
    std::string text = std::string(tripCauseName(info.cause)) + ": ";
    std::vector<std::string> remedies;
    if (info.deviceStatus) {
        text += info.deviceStatus->describe(word);
        remedies = info.deviceStatus->remedies(word);
    } else {
        char w[96];
        std::snprintf(w, sizeof w, "the device's status word (0x%04x) reports a fault", static_cast<unsigned>(word));
        text += w;
    }
    text += at;
    if (remedies.empty()) {
        remedies.push_back("Clear the fault on the device (its manual says what the status bits mean; a register map "
                           "can name them under the status signal's \"bits\"), then re-arm.");
    }
    text += ". What to do:";
    for (const std::string& r : remedies) text += " " + r;
    return text;
}

}  // namespace

std::string TripInfo::describe(const std::vector<std::string>& laneNames) const {
    if (cause == TripCause::None) return "not tripped";
    // Which supply's lane, in words, where a run drives several (a rig drives one: nothing).
    const std::string where = lane >= 0 && static_cast<std::size_t>(lane) < laneNames.size() && laneNames.size() > 1
                                  ? " (" + laneNames[static_cast<std::size_t>(lane)] + ")"
                                  : std::string();
    if (cause == TripCause::DeviceFault) return describeDeviceFault(*this) + where;
    char at[48];
    std::snprintf(at, sizeof at, " at t = %.3f s", experimentTime_s);
    const std::string said = detail.data();
    const std::string first = firstDetail.data();
    if (cause == TripCause::CommLoss && !said.empty()) {
        // The socket's error and the libmodbus text, not only "communication error": the first
        // failure of the run (what broke) where the last one is something else (the reconnects).
        char head[96];
        std::snprintf(head, sizeof head, "%s: %g consecutive failed transactions (", tripCauseName(cause), value);
        const std::string last = std::string(statusText(static_cast<IoStatus>(ioStatus))) + ": " + said;
        const std::string what = first.empty() || first == said ? "last: " + last : "first: " + first + "; last: " + last;
        return head + what + ")" + at + where;
    }
    if (carriesDetail(cause) && !said.empty()) {
        std::string head = tripCauseName(cause);
        if (cause == TripCause::BackendFault) head += std::string(" (") + statusText(static_cast<IoStatus>(ioStatus)) + ")";
        return head + at + ": " + said + where;
    }
    char buf[384];
    const char* sig = signal >= 0 ? signalName(static_cast<SignalId>(signal)) : "";
    const double t = experimentTime_s;
    // A sensor's value in the units an operator reads: mm, mm/s, bar.
    const bool length = signal == static_cast<int>(SignalId::Position) || signal == static_cast<int>(SignalId::Velocity);
    const double shown = length ? value * 1e3 : value * 1e-5;
    const char* unit = signal == static_cast<int>(SignalId::Position)   ? "mm"
                       : signal == static_cast<int>(SignalId::Velocity) ? "mm/s"
                                                                        : "bar";
    switch (cause) {
        case TripCause::CommLoss:
            std::snprintf(buf, sizeof buf, "%s: %g consecutive failed transactions (last: %s) at t = %.3f s",
                          tripCauseName(cause), value, statusText(static_cast<IoStatus>(ioStatus)), t);
            break;
        case TripCause::SensorNaN:
            std::snprintf(buf, sizeof buf, "%s: %s reads %g at t = %.3f s", tripCauseName(cause), sig, value, t);
            break;
        case TripCause::SensorRange:
        case TripCause::PositionLimit:
        case TripCause::PressureLimit:
            std::snprintf(buf, sizeof buf, "%s: %s = %.4g %s at t = %.3f s", tripCauseName(cause), sig, shown, unit, t);
            break;
        case TripCause::SensorFrozen:
            std::snprintf(buf, sizeof buf, "%s: every sensor unchanged for %g cycles at t = %.3f s",
                          tripCauseName(cause), value, t);
            break;
        case TripCause::ValveRate:
            std::snprintf(buf, sizeof buf, "%s: %g V/s (limit %g V/s) at t = %.3f s", tripCauseName(cause), value,
                          limit, t);
            break;
        case TripCause::CommandNotFinite:
            std::snprintf(buf, sizeof buf, "%s: %s command %g at t = %.3f s", tripCauseName(cause), sig, value, t);
            break;
        case TripCause::FollowingError:
            std::snprintf(buf, sizeof buf, "%s: |x - x_d| = %.1f mm above %.1f mm for longer than %.0f ms at t = %.3f s",
                          tripCauseName(cause), value * 1e3, limit * 1e3, limitTime_s * 1e3, t);
            break;
        case TripCause::Overload:
            // The rig's recent replies (a rig that slowed down mid-run), not the run's median.
            std::snprintf(buf, sizeof buf,
                          "%s: %.0f %% of the ticks skipped (limit %.0f %%); the rig's reply time %.2f ms (median of "
                          "the last %d exchanges, longest %.2f ms) against the %.2f ms control period%s at t = %.3f s",
                          tripCauseName(cause), value * 100.0, limit * 100.0, replyTime_s * 1e3, replyCount,
                          replyMax_s * 1e3, period_s * 1e3,
                          replyTime_s > period_s ? "" : ", so the loop itself is late (machine load or stalls)", t);
            break;
        default:
            // The I/O status only where it says something (never "(ok)").
            if (static_cast<IoStatus>(ioStatus) != IoStatus::Ok) {
                std::snprintf(buf, sizeof buf, "%s (%s) at t = %.3f s", tripCauseName(cause),
                              statusText(static_cast<IoStatus>(ioStatus)), t);
            } else {
                std::snprintf(buf, sizeof buf, "%s at t = %.3f s", tripCauseName(cause), t);
            }
    }
    return buf + where;
}

SafetyLimits SafetyLimits::defaults(const model::ParameterSet& params) {
    SafetyLimits l;
    const double stroke = params.get("plant.stroke");
    l.positionMin_m = 0.0125 * stroke;
    l.positionMax_m = stroke - 0.0125 * stroke;
    l.validMin.fill(-kInf);
    l.validMax.fill(kInf);
    l.followingErrorMax_m = params.get("safety.following_error_max");
    l.followingErrorTime_s = params.get("safety.following_error_time");
    l.overloadFraction = params.get("safety.overload_fraction");
    l.overloadWindow_s = params.get("safety.overload_window");
    return l;
}

SafetyLimits SafetyLimits::fromMap(const RegisterMap& map, const model::ParameterSet& params) {
    SafetyLimits l = defaults(params);
    for (int i = 0; i < kSensorCount; ++i) {
        const SignalMap& s = map.entries[static_cast<std::size_t>(i)];
        if (!s.present) continue;
        l.validMin[static_cast<std::size_t>(i)] = s.valid0;
        l.validMax[static_cast<std::size_t>(i)] = s.valid1;
    }
    if (auto sw = map.statusMeaning()) l.statusWord = std::make_shared<const StatusWordMeaning>(std::move(*sw));
    if (map.safetyJson.empty()) return l;
    const nlohmann::json j = nlohmann::json::parse(map.safetyJson);
    const std::string src = map.sourceName + ": safety";
    struct Key {
        const char* name;
        const char* unit;
        double scale, lo, hi;
        double* target;
        int* itarget;
    };
    double frozen = l.frozenCycles, comm = l.commLossTransactions;
    const Key keys[] = {
        {"position_min_mm", "mm", 1e-3, -1e4, 1e4, &l.positionMin_m, nullptr},
        {"position_max_mm", "mm", 1e-3, -1e4, 1e4, &l.positionMax_m, nullptr},
        {"p12_max_bar", "bar", 1e5, 1.0, 1000.0, &l.p12Max_Pa, nullptr},
        {"ps_max_bar", "bar", 1e5, 1.0, 1000.0, &l.psMax_Pa, nullptr},
        {"valve_rate_max_V_per_s", "V/s", 1.0, 1.0, 1e7, &l.valveRateMax_V_s, nullptr},
        {"frozen_cycles", "cycles", 1.0, 0.0, 1e6, &frozen, nullptr},
        {"comm_loss_transactions", "transactions", 1.0, 1.0, 100.0, &comm, nullptr},
        {"rearm_speed_mm_per_s", "mm/s", 1e-3, 0.1, 1000.0, &l.rearmSpeed_m_s, nullptr},
    };
    for (auto it = j.begin(); it != j.end(); ++it) {
        const Key* k = nullptr;
        std::string allowed;
        for (const auto& c : keys) {
            if (it.key() == c.name) k = &c;
            allowed += (allowed.empty() ? "" : ", ") + std::string(c.name);
        }
        if (!k) throw RegisterMapError(src + ": unknown key '" + it.key() + "'; allowed: " + allowed);
        if (!it.value().is_number()) {
            throw RegisterMapError(src + ": '" + it.key() + "' must be a number in " + k->unit + ", got " +
                                   it.value().dump());
        }
        const double v = it.value().get<double>();
        if (!(v >= k->lo && v <= k->hi)) {
            throw RegisterMapError(src + ": '" + it.key() + "' = " + model::formatValue(v) + " " + k->unit +
                                   " is out of range; allowed [" + model::formatValue(k->lo) + ", " +
                                   model::formatValue(k->hi) + "] " + k->unit);
        }
        *k->target = v * k->scale;
    }
    if (frozen != std::floor(frozen) || comm != std::floor(comm)) {
        throw RegisterMapError(src + ": 'frozen_cycles' and 'comm_loss_transactions' must be whole numbers");
    }
    l.frozenCycles = static_cast<int>(frozen);
    l.commLossTransactions = static_cast<int>(comm);
    if (!(l.positionMin_m < l.positionMax_m)) {
        throw RegisterMapError(src + ": 'position_min_mm' = " + model::formatValue(l.positionMin_m * 1e3) +
                               " mm must be below 'position_max_mm' = " +
                               model::formatValue(l.positionMax_m * 1e3) + " mm");
    }
    return l;
}

SafetySupervisor::SafetySupervisor(const SafetyLimits& limits) : limits_(limits) {
    if (limits_.commLossTransactions < 1) {
        throw std::invalid_argument("safety: comm_loss_transactions = " +
                                    std::to_string(limits_.commLossTransactions) + " must be >= 1");
    }
}

void SafetySupervisor::onStart(std::size_t laneCount, double) noexcept {
    laneCount_ = std::min(laneCount, kMaxLanes);
    for (auto& ls : lanes_) ls = LaneState{};
    haveExperimentTime_ = false;
    approach_ = false;
}

std::string SafetySupervisor::checkStart(std::size_t /*lane*/, const model::Measurement& y) const {
    // The runner names the backend (and so the lane) in front of it.
    if (!std::isfinite(y.position_m)) {
        return "the position is unknown (the sensor reads " + model::formatValue(y.position_m) + ")";
    }
    if (y.position_m < limits_.positionMin_m || y.position_m > limits_.positionMax_m) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "the position %.1f mm is outside the soft limits [%.1f, %.1f] mm",
                      y.position_m * 1e3, limits_.positionMin_m * 1e3, limits_.positionMax_m * 1e3);
        return buf;
    }
    return {};
}

void SafetySupervisor::onTick(double experimentTime_s, bool approach) noexcept {
    experimentTime_s_ = experimentTime_s;
    haveExperimentTime_ = true;
    if (approach != approach_) {
        for (auto& ls : lanes_) ls.following = false;
    }
    approach_ = approach;
}

void SafetySupervisor::onBackendError(std::size_t lane, const char* text) noexcept {
    copyText(lanes_[std::min(lane, kMaxLanes - 1)].error, text);
}

void SafetySupervisor::onLoopLoad(double t_s, std::uint64_t skipped, std::uint64_t scheduled, double window_s,
                                  const RecentReplies& replies, double period_s) noexcept {
    const double replyTime_s = replies.median_s;
    if (scheduled == 0 || tripped_.load(std::memory_order_acquire)) return;
    // A rig whose median reply takes longer than the control period cannot serve the rate at
    // all: judged once the counts cover 0.2 s, so it is named before its consequences (a
    // following error) trip. A late loop (stalls, machine load) is judged over the whole
    // window only: a hiccup is not an overload.
    const bool rigTooSlow = replyTime_s > period_s;
    const double needed = rigTooSlow ? std::min(kMinLoadWindow_s, limits_.overloadWindow_s) : limits_.overloadWindow_s;
    if (window_s < needed - 0.5 * period_s) return;
    const double fraction = static_cast<double>(skipped) / static_cast<double>(scheduled);
    if (fraction <= limits_.overloadFraction) return;
    tripReply_.store(replyTime_s, std::memory_order_relaxed);
    tripReplyMax_.store(replies.max_s, std::memory_order_relaxed);
    tripReplyCount_.store(replies.count, std::memory_order_relaxed);
    tripPeriod_.store(period_s, std::memory_order_relaxed);
    trip(TripCause::Overload, 0, t_s, -1, fraction, IoStatus::Ok, limits_.overloadFraction);
}

TripInfo SafetySupervisor::tripInfo() const noexcept {
    TripInfo t;
    t.cause = static_cast<TripCause>(cause_.load(std::memory_order_acquire));
    t.lane = lane_.load(std::memory_order_relaxed);
    t.t_s = tripTime_.load(std::memory_order_relaxed);
    t.signal = signal_.load(std::memory_order_relaxed);
    t.value = tripValue_.load(std::memory_order_relaxed);
    t.ioStatus = ioStatus_.load(std::memory_order_relaxed);
    t.experimentTime_s = tripExperimentTime_.load(std::memory_order_relaxed);
    t.limit = tripLimit_.load(std::memory_order_relaxed);
    t.replyTime_s = tripReply_.load(std::memory_order_relaxed);
    t.period_s = tripPeriod_.load(std::memory_order_relaxed);
    t.limitTime_s = tripLimitTime_.load(std::memory_order_relaxed);
    t.replyMax_s = tripReplyMax_.load(std::memory_order_relaxed);
    t.replyCount = tripReplyCount_.load(std::memory_order_relaxed);
    t.detail = tripDetail_;
    t.firstDetail = tripFirstDetail_;
    if (t.cause == TripCause::DeviceFault) t.deviceStatus = limits_.statusWord;
    return t;
}

void SafetySupervisor::trip(TripCause cause, std::size_t lane, double t_s, int signal, double value, IoStatus st,
                            double limit) noexcept {
    if (tripped_.load(std::memory_order_relaxed)) return;  // the first cause stays latched
    lane_.store(static_cast<int>(lane), std::memory_order_relaxed);
    tripExperimentTime_.store(haveExperimentTime_ ? experimentTime_s_ : t_s, std::memory_order_relaxed);
    tripLimit_.store(limit, std::memory_order_relaxed);
    tripLimitTime_.store(cause == TripCause::FollowingError ? limits_.followingErrorTime_s : 0.0,
                         std::memory_order_relaxed);
    if (cause != TripCause::Overload) {  // onLoopLoad() has stored them
        tripReply_.store(0.0, std::memory_order_relaxed);
        tripReplyMax_.store(0.0, std::memory_order_relaxed);
        tripReplyCount_.store(0, std::memory_order_relaxed);
        tripPeriod_.store(0.0, std::memory_order_relaxed);
    }
    const LaneState& from = lanes_[std::min(lane, kMaxLanes - 1)];
    copyText(tripDetail_, carriesDetail(cause) ? from.error.data() : "");
    copyText(tripFirstDetail_, cause == TripCause::CommLoss ? from.firstError.data() : "");
    tripTime_.store(t_s, std::memory_order_relaxed);
    signal_.store(signal, std::memory_order_relaxed);
    tripValue_.store(value, std::memory_order_relaxed);
    ioStatus_.store(static_cast<int>(st), std::memory_order_relaxed);
    cause_.store(static_cast<int>(cause), std::memory_order_release);
    tripCount_.fetch_add(1, std::memory_order_relaxed);
    for (std::size_t i = 0; i < lanes_.size(); ++i) {
        lanes_[i].blending = false;
        lanes_[i].lastFound = i == lane ? cause : TripCause::None;
    }
    tripped_.store(true, std::memory_order_release);
}

void SafetySupervisor::reportLater(TripCause cause, std::size_t lane, double t_s, int signal, double value,
                                   IoStatus st) noexcept {
    const std::size_t n = laterCount_.load(std::memory_order_relaxed);
    if (n >= kMaxLaterFaults) {
        laterDropped_.fetch_add(1, std::memory_order_relaxed);
        return;
    }
    TripInfo& t = later_[n];
    t = TripInfo{};
    t.cause = cause;
    t.lane = static_cast<int>(lane);
    t.t_s = t_s;
    t.signal = signal;
    t.value = value;
    t.ioStatus = static_cast<int>(st);
    t.experimentTime_s = haveExperimentTime_ ? experimentTime_s_ : t_s;
    const LaneState& from = lanes_[std::min(lane, kMaxLanes - 1)];
    copyText(t.detail, carriesDetail(cause) ? from.error.data() : "");
    copyText(t.firstDetail, cause == TripCause::CommLoss ? from.firstError.data() : "");
    if (cause == TripCause::DeviceFault) t.deviceStatus = limits_.statusWord;  // its bits by name, as a trip's
    laterCount_.store(n + 1, std::memory_order_release);
}

TripCause SafetySupervisor::check(LaneState& ls, IoStatus st, const model::Measurement& y, int& signal,
                                  double& value) noexcept {
    signal = -1;
    value = 0.0;
    if (isCommFailure(st)) {
        ++ls.failures;
        if (ls.failures == 1) ls.firstError = ls.error;  // what broke, before the reconnects
        if (!tripped_.load(std::memory_order_relaxed)) {  // the run of failures that tripped, not after
            maxFailures_.store(std::max(maxFailures_.load(std::memory_order_relaxed), ls.failures),
                               std::memory_order_relaxed);
        }
        value = ls.failures;
        return ls.failures >= limits_.commLossTransactions ? TripCause::CommLoss : TripCause::None;
    }
    ls.failures = 0;
    if (st == IoStatus::OtherMaster) return TripCause::OtherMaster;  // at once: someone else drives the valve
    if (st == IoStatus::DeviceFault) {
        value = y.deviceStatus;  // TripInfo::describe() names its bits
        return TripCause::DeviceFault;
    }
    if (st != IoStatus::Ok) return TripCause::BackendFault;
    bool allSame = ls.haveLast;
    for (int i = 0; i < kSensorCount; ++i) {
        const double v = sensorValue(y, i);
        if (!std::isfinite(v)) {
            signal = i;
            value = v;
            return TripCause::SensorNaN;
        }
        if (v < limits_.validMin[static_cast<std::size_t>(i)] || v > limits_.validMax[static_cast<std::size_t>(i)]) {
            signal = i;
            value = v;
            return TripCause::SensorRange;
        }
        allSame = allSame && v == ls.last[static_cast<std::size_t>(i)];
        ls.last[static_cast<std::size_t>(i)] = v;
    }
    ls.haveLast = true;
    ls.frozen = allSame ? ls.frozen + 1 : 0;
    if (limits_.frozenCycles > 0 && ls.frozen >= limits_.frozenCycles) {
        value = ls.frozen;
        return TripCause::SensorFrozen;
    }
    if (y.position_m < limits_.positionMin_m || y.position_m > limits_.positionMax_m) {
        signal = static_cast<int>(SignalId::Position);
        value = y.position_m;
        return TripCause::PositionLimit;
    }
    if (y.p1_Pa > limits_.p12Max_Pa || y.p2_Pa > limits_.p12Max_Pa || y.ps_Pa > limits_.psMax_Pa) {
        const int which = y.p1_Pa > limits_.p12Max_Pa ? 2 : y.p2_Pa > limits_.p12Max_Pa ? 3 : 4;
        signal = which;
        value = sensorValue(y, which);
        return TripCause::PressureLimit;
    }
    return TripCause::None;
}

void SafetySupervisor::blend(LaneState& ls, double t_s, const ReferenceOffset& r, ReferenceOffset& off) noexcept {
    off = ReferenceOffset{};
    if (!ls.blending) return;
    const double T = ls.blendDuration_s;
    const double s = (t_s - ls.blendStart_s) / T;
    if (s >= 1.0) {
        ls.blending = false;
        return;
    }
    // r_seen - r = (1 - q)(x0 - r), q the quintic of MODEL.md section 5, differentiated with
    // r's own derivatives.
    const model::Quintic qs = model::quintic(std::max(s, 0.0), T);
    const double q = qs.q, q1 = qs.dq, q2 = qs.ddq, q3 = qs.dddq;
    const double d = ls.blendFrom_m - r.position_m;
    off.position_m = (1.0 - q) * d;
    off.velocity_m_s = -q1 * d - (1.0 - q) * r.velocity_m_s;
    off.accel_m_s2 = -q2 * d + 2.0 * q1 * r.velocity_m_s - (1.0 - q) * r.accel_m_s2;
    off.jerk_m_s3 = -q3 * d + 3.0 * q2 * r.velocity_m_s + 3.0 * q1 * r.accel_m_s2 - (1.0 - q) * r.jerk_m_s3;
}

GuardVerdict SafetySupervisor::afterRead(std::size_t lane, double t_s, IoStatus st, const model::Measurement& y,
                                         const ReferenceOffset& nominal, ReferenceOffset& offset) noexcept {
    LaneState& ls = lanes_[std::min(lane, kMaxLanes - 1)];
    offset = ReferenceOffset{};
    if (estopRequested_.exchange(false, std::memory_order_acq_rel)) {
        trip(TripCause::EmergencyStop, lane, t_s, -1, 0.0, st);
    }
    if (recordingTripRequested_.exchange(false, std::memory_order_acq_rel)) {
        trip(TripCause::RecordingFailed, lane, t_s, -1, 0.0, st);
    }
    int signal = -1;
    double value = 0.0;
    const TripCause found = check(ls, st, y, signal, value);
    if (tripped_.load(std::memory_order_acquire)) {
        // A fault that appears while tripped (the rig lost, its watchdog) is reported once per
        // appearance; the latched cause seen again is not news.
        if (found != TripCause::None && found != ls.lastFound) reportLater(found, lane, t_s, signal, value, st);
        ls.lastFound = found;
        if (!resetRequested_.load(std::memory_order_acquire) || found != TripCause::None || st != IoStatus::Ok ||
            estopRequested_.load(std::memory_order_acquire)) {
            return GuardVerdict::Safe;
        }
        // Operator reset with a clean reading: re-arm every lane from its measured position.
        resetRequested_.store(false, std::memory_order_release);
        for (auto& other : lanes_) {
            other.failures = 0;
            other.frozen = 0;
            other.haveWrite = false;
            other.blending = false;
            other.following = false;
            other.blendDuration_s = -1.0;  // marks "re-arm pending" for the lane
        }
        rearms_.fetch_add(1, std::memory_order_relaxed);
        tripped_.store(false, std::memory_order_release);
    }
    if (found != TripCause::None) {
        trip(found, lane, t_s, signal, value, st);
        return GuardVerdict::Safe;
    }
    if (isCommFailure(st)) {
        held_.fetch_add(1, std::memory_order_relaxed);
        return GuardVerdict::Hold;
    }
    if (ls.blendDuration_s < 0.0) {
        // Quintic blend from the measured position; duration for the peak speed (1.875 o0 / T).
        const double o0 = y.position_m - nominal.position_m;
        ls.blendFrom_m = y.position_m;
        ls.blendStart_s = t_s;
        ls.blendDuration_s = std::max(0.5, 1.875 * std::fabs(o0) / limits_.rearmSpeed_m_s);
        ls.blending = true;
        blend(ls, t_s, nominal, offset);
        return GuardVerdict::Rearm;
    }
    blend(ls, t_s, nominal, offset);
    // Following error against the reference the controller sees (nominal + offset).
    const double err = std::fabs(y.position_m - (nominal.position_m + offset.position_m));
    if (approach_ || !(err > limits_.followingErrorMax_m)) {
        ls.following = false;
    } else if (!ls.following) {
        ls.following = true;
        ls.followingSince_s = t_s;
    } else if (t_s - ls.followingSince_s > limits_.followingErrorTime_s) {
        trip(TripCause::FollowingError, lane, t_s, static_cast<int>(SignalId::Position), err, IoStatus::Ok,
             limits_.followingErrorMax_m);
        return GuardVerdict::Safe;
    }
    return GuardVerdict::Proceed;
}

bool SafetySupervisor::beforeWrite(std::size_t lane, double t_s, const model::ActuatorCommands& cmd) noexcept {
    LaneState& ls = lanes_[std::min(lane, kMaxLanes - 1)];
    if (tripped_.load(std::memory_order_acquire)) return false;
    if (!std::isfinite(cmd.valve_V) || !std::isfinite(cmd.prv_V)) {
        const bool valve = !std::isfinite(cmd.valve_V);
        trip(TripCause::CommandNotFinite, lane, t_s, static_cast<int>(valve ? SignalId::Valve : SignalId::Prv),
             valve ? cmd.valve_V : cmd.prv_V, IoStatus::Ok);
        return false;
    }
    if (ls.haveWrite && t_s > ls.lastWrite_s) {
        const double rate = std::fabs(cmd.valve_V - ls.lastValve_V) / (t_s - ls.lastWrite_s);
        if (rate > limits_.valveRateMax_V_s) {
            trip(TripCause::ValveRate, lane, t_s, static_cast<int>(SignalId::Valve), rate, IoStatus::Ok,
                 limits_.valveRateMax_V_s);
            return false;
        }
    }
    ls.haveWrite = true;
    ls.lastValve_V = cmd.valve_V;
    ls.lastWrite_s = t_s;
    return true;
}

}  // namespace ehss::rig
