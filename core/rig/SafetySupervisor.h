#pragma once
// The safety supervisor (ros2_control's lesson: an error forces a safe output and latches
// until an operator resets it). It is a TickGuard: the runner consults it after every read and
// before every write, so it sits in the one tick path of every mode.
//
// Interlocks (any lane trips all lanes):
//   emergency stop     requestEmergencyStop() from any thread, effective at the next tick
//   other master       another client controls the rig (IoStatus::OtherMaster: the rig refused
//                      a write with exception 06, or the outputs read back as another wrote them)
//   comm loss          N consecutive failed or timed-out transactions (default 3); fewer are
//                      held over (the last command is repeated). Only failed transactions
//                      count: a late wake-up of the client is not a comm loss.
//   device fault       the device's status word reports a fault (its watchdog, ...)
//   backend fault      not active, solver failure
//   sensor NaN         a non-finite position, velocity or pressure
//   sensor range       a sensor outside its plausibility band (register map "valid")
//   sensor frozen      every sensor bit-identical for N successful cycles (a dead input image;
//                      real ADCs always show LSB noise)
//   position limit     outside the soft limits
//   pressure limit     p1 or p2 above p12_max, ps above ps_max
//   valve rate         |du/dt| of the command above valve_rate_max (true elapsed time)
//   command not finite a NaN or infinite valve or PRV command
//   following error    |x - x_d| (the reference the controller sees) above
//                      safety.following_error_max for longer than safety.following_error_time;
//                      not during the approach to x_d(0)
//   loop overload      more than safety.overload_fraction of the ticks of the last
//                      safety.overload_window skipped (the loop or the rig cannot keep the period)
//   recording failed   requestRecordingTrip() from any thread (the session, when the run's
//                      recording fails and its setup says stop), effective at the next tick
// A run may not start from a position that is unknown (not finite) or outside the soft
// limits (checkStart).
// A trip latches the cause; the safe output is written every tick until requestReset(). The
// reset takes effect at the next tick whose reading is clean; the runner then resets the
// controller from the measured state and the supervisor blends the reference from the
// measured position x0 onto the experiment's reference r(t) with a quintic q(s):
// r_seen = (1 - q) x0 + q r(t), s = (t - t0) / T, T = max(0.5 s, 1.875 |x0 - r(t0)| / rearm_speed).
// r_seen starts at the measured position with zero velocity and acceleration and always lies
// between x0 and r(t), so the actuator neither jumps nor leaves the stroke.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "model/Parameters.h"
#include "rig/RegisterMap.h"
#include "rig/TickGuard.h"

namespace ehss::rig {

struct SafetyLimits {
    double positionMin_m = 0.005;
    double positionMax_m = 0.395;
    double p12Max_Pa = 200e5;
    double psMax_Pa = 200e5;
    double valveRateMax_V_s = 1e4;   // 10 V per 1 ms tick
    int frozenCycles = 200;          // 0 = off
    int commLossTransactions = 3;
    double rearmSpeed_m_s = 0.02;
    double followingErrorMax_m = 0.02;   // safety.following_error_max
    double followingErrorTime_s = 0.1;   // safety.following_error_time
    double overloadFraction = 0.25;      // safety.overload_fraction
    double overloadWindow_s = 1.0;       // safety.overload_window
    // Plausibility bands per sensor (position, velocity, p1, p2, ps), SI; +-inf = unchecked.
    std::array<double, kSensorCount> validMin{};
    std::array<double, kSensorCount> validMax{};
    // The map's status word and its bits' names and remedies (fromMap; null without one):
    // what a device-fault trip's text names.
    std::shared_ptr<const StatusWordMeaning> statusWord;

    // Soft limits from the stroke (1.25 % in from each end), bands unchecked; following error
    // and overload from the safety.* parameters.
    static SafetyLimits defaults(const model::ParameterSet& params);
    // defaults(), then the map's plausibility bands and its "safety" object. Keys:
    // position_min_mm, position_max_mm, p12_max_bar, ps_max_bar, valve_rate_max_V_per_s,
    // frozen_cycles, comm_loss_transactions, rearm_speed_mm_per_s. Throws RegisterMapError
    // naming the key, value, unit and allowed range.
    static SafetyLimits fromMap(const RegisterMap& map, const model::ParameterSet& params);
};

enum class TripCause {
    None = 0, EmergencyStop, CommLoss, DeviceFault, BackendFault, SensorNaN, SensorRange,
    SensorFrozen, PositionLimit, PressureLimit, ValveRate, CommandNotFinite, FollowingError, Overload, OtherMaster,
    RecordingFailed
};
const char* tripCauseName(TripCause cause);

struct TripInfo {
    TripCause cause = TripCause::None;
    int lane = -1;
    double t_s = 0.0;
    int signal = -1;           // SignalId of the sensor, -1 if none
    double value = 0.0;        // the offending value (SI), the failed-transaction count, or the
                               // device fault's raw status word
    int ioStatus = 0;          // IoStatus of the read that tripped
    // The experiment clock at the trip (what the charts show; t_s is the loop's own clock,
    // which also runs through the approach and paused holds).
    double experimentTime_s = 0.0;
    double limit = 0.0;        // the limit it crossed (SI), where there is one
    double limitTime_s = 0.0;  // following error: how long the error may stay above the limit
    double replyTime_s = 0.0;  // overload: the rig's median transaction time, recent exchanges
    double replyMax_s = 0.0;   // overload: the longest of them
    int replyCount = 0;        // overload: how many (the last LinkStats::kRecentRoundTrips)
    double period_s = 0.0;     // overload: the control period
    // The backend's own words (lastError()) for the failure that tripped (communication loss:
    // the last of the run of failures; another master; backend fault), "" where none; and the
    // first failure of that run (communication loss: the socket's error before the reconnects).
    static constexpr std::size_t kDetailSize = 320;
    std::array<char, kDetailSize> detail{};
    std::array<char, kDetailSize> firstDetail{};
    // Device fault: the map's status word (value holds its raw value); null without one.
    std::shared_ptr<const StatusWordMeaning> deviceStatus;
    // Plain words, the values in mm, mm/s or bar; laneNames (the supplies, in lane order) name
    // the lane where a run drives several. Allocates: call off the loop thread.
    std::string describe(const std::vector<std::string>& laneNames = {}) const;
};

class SafetySupervisor final : public TickGuard {
public:
    explicit SafetySupervisor(const SafetyLimits& limits);

    void onStart(std::size_t laneCount, double t_s) noexcept override;
    GuardVerdict afterRead(std::size_t lane, double t_s, IoStatus status, const model::Measurement& y,
                           const ReferenceOffset& nominal, ReferenceOffset& offset) noexcept override;
    bool beforeWrite(std::size_t lane, double t_s, const model::ActuatorCommands& cmd) noexcept override;
    std::string checkStart(std::size_t lane, const model::Measurement& y) const override;
    void onTick(double experimentTime_s, bool approach) noexcept override;
    void onLoopLoad(double t_s, std::uint64_t skipped, std::uint64_t scheduled, double window_s,
                    const RecentReplies& replies, double period_s) noexcept override;
    void onBackendError(std::size_t lane, const char* text) noexcept override;
    bool latched() const noexcept override { return tripped(); }

    // Any thread; effective within one cycle.
    void requestEmergencyStop() noexcept { estopRequested_.store(true, std::memory_order_release); }
    // Any thread; effective within one cycle: the run's recording failed (the session words it).
    void requestRecordingTrip() noexcept { recordingTripRequested_.store(true, std::memory_order_release); }
    // Any thread: the operator's reset; effective at the next clean reading.
    void requestReset() noexcept { resetRequested_.store(true, std::memory_order_release); }

    bool tripped() const noexcept { return tripped_.load(std::memory_order_acquire); }
    TripInfo tripInfo() const noexcept;     // the latched (or last) trip
    std::uint64_t tripCount() const noexcept { return tripCount_.load(std::memory_order_relaxed); }
    // Transient failures held over without a trip (stalls, single lost replies).
    std::uint64_t heldTicks() const noexcept { return held_.load(std::memory_order_relaxed); }
    std::uint64_t rearmCount() const noexcept { return rearms_.load(std::memory_order_relaxed); }
    // Faults found while tripped (a later communication loss, device fault, ...): each time a
    // cause other than the one before it appears, the first kMaxLaterFaults are kept. Written
    // in full before counted: readable from any thread while the loop runs.
    static constexpr std::size_t kMaxLaterFaults = 32;
    std::size_t laterFaultCount() const noexcept { return laterCount_.load(std::memory_order_acquire); }
    const TripInfo& laterFault(std::size_t i) const noexcept { return later_[i]; }
    std::uint64_t laterFaultsDropped() const noexcept { return laterDropped_.load(std::memory_order_relaxed); }
    // Longest run of consecutive failed transactions seen while armed.
    int maxConsecutiveFailures() const noexcept { return maxFailures_.load(std::memory_order_relaxed); }
    const SafetyLimits& limits() const { return limits_; }

private:
    static constexpr std::size_t kMaxLanes = 8;
    struct LaneState {
        int failures = 0;
        int frozen = 0;
        bool haveLast = false;
        std::array<double, kSensorCount> last{};
        bool haveWrite = false;
        double lastValve_V = 0.0;
        double lastWrite_s = 0.0;
        // Following error: since when |x - x_d| has been above the limit (NaN: it is not).
        double followingSince_s = 0.0;
        bool following = false;
        // Re-arm blend.
        bool blending = false;
        double blendStart_s = 0.0, blendDuration_s = 0.0, blendFrom_m = 0.0;
        // While tripped: the cause found in this lane's last reading (the latched one at first).
        TripCause lastFound = TripCause::None;
        // The backend's words for this reading's failure and for the first of the current run.
        std::array<char, TripInfo::kDetailSize> error{};
        std::array<char, TripInfo::kDetailSize> firstError{};
    };
    void trip(TripCause cause, std::size_t lane, double t_s, int signal, double value, IoStatus st,
              double limit = 0.0) noexcept;
    // Cause found in this reading, or None (does not latch).
    TripCause check(LaneState& ls, IoStatus st, const model::Measurement& y, int& signal, double& value) noexcept;
    void blend(LaneState& ls, double t_s, const ReferenceOffset& nominal, ReferenceOffset& off) noexcept;

    SafetyLimits limits_;
    std::array<LaneState, kMaxLanes> lanes_{};
    std::atomic<bool> tripped_{false};
    std::atomic<bool> estopRequested_{false};
    std::atomic<bool> recordingTripRequested_{false};
    std::atomic<bool> resetRequested_{false};
    std::atomic<int> cause_{0}, lane_{-1}, signal_{-1}, ioStatus_{0};
    std::atomic<double> tripTime_{0.0}, tripValue_{0.0};
    std::atomic<std::uint64_t> tripCount_{0}, held_{0}, rearms_{0};
    std::atomic<int> maxFailures_{0};
    std::atomic<double> tripExperimentTime_{0.0}, tripLimit_{0.0}, tripReply_{0.0}, tripPeriod_{0.0};
    std::atomic<double> tripLimitTime_{0.0}, tripReplyMax_{0.0};
    std::atomic<int> tripReplyCount_{0};
    // Written before cause_ is released (trip()), read after it is acquired (tripInfo()).
    std::array<char, TripInfo::kDetailSize> tripDetail_{}, tripFirstDetail_{};
    std::size_t laneCount_ = 1;
    std::array<TripInfo, kMaxLaterFaults> later_{};
    std::atomic<std::size_t> laterCount_{0};
    std::atomic<std::uint64_t> laterDropped_{0};
    void reportLater(TripCause cause, std::size_t lane, double t_s, int signal, double value, IoStatus st) noexcept;
    // Loop thread only: this tick's experiment clock and phase (onTick).
    double experimentTime_s_ = 0.0;
    bool haveExperimentTime_ = false;
    bool approach_ = false;
};

}  // namespace ehss::rig
