#pragma once
// The hook by which a safety supervisor sits in the one tick path (ExperimentRunner::tick):
// consulted after every backend read() and before every backend write(), on the loop thread.
// Both calls are noexcept, allocation-free and lock-free.
#include <cstddef>
#include <cstdint>
#include <string>

#include "model/Signals.h"
#include "rig/Backend.h"

namespace ehss::rig {

enum class GuardVerdict {
    Proceed,  // control as usual
    Hold,     // transient failure: skip control this tick, repeat the last command
    Safe,     // tripped: write safeOutput(), skip control
    Rearm,    // the operator reset took effect: reset the controller from y (bumpless), proceed
};

// A reference point with its derivatives; also what a guard adds to the reference the
// controller sees (a re-arm blends from the measured position onto the experiment).
struct ReferenceOffset {
    double position_m = 0.0;
    double velocity_m_s = 0.0;
    double accel_m_s2 = 0.0;
    double jerk_m_s3 = 0.0;
};

// A backend's recent replies (the last LinkStats::kRecentRoundTrips exchanges), for a
// loop-overload verdict: what the link does now, not over the run. Zero without a link.
struct RecentReplies {
    double median_s = 0.0;
    double max_s = 0.0;
    int count = 0;
};

class TickGuard {
public:
    virtual ~TickGuard() = default;
    // A run starts (runner.start(), after the first reads): clears per-run history.
    virtual void onStart(std::size_t laneCount, double t_s) noexcept = 0;
    // After lane's read() at t_s with its status and values; nominal is the experiment's
    // reference at t_s; offset (zero unless re-arming) is added to it for the controller.
    virtual GuardVerdict afterRead(std::size_t lane, double t_s, IoStatus status,
                                   const model::Measurement& y, const ReferenceOffset& nominal,
                                   ReferenceOffset& offset) noexcept = 0;
    // Before lane's write(); returns false to veto (the runner writes safeOutput() instead and
    // the guard has latched a trip).
    virtual bool beforeWrite(std::size_t lane, double t_s, const model::ActuatorCommands& cmd) noexcept = 0;
    // Valve centred, PRV to its minimum, enable off.
    virtual model::ActuatorCommands safeOutput() const noexcept { return {0.0, 0.0, false}; }

    // runner.start(), after a lane's first read: empty if the run may start from y, else the
    // reason it must not (position unknown or outside the soft limits). May allocate.
    virtual std::string checkStart(std::size_t /*lane*/, const model::Measurement& /*y*/) const { return {}; }
    // Before each tick's reads: the experiment clock of this tick (negative during the approach,
    // frozen while holding a pause) and whether the actuator is approaching x_d(0), when
    // motion interlocks that compare with the experiment (following error) do not apply.
    virtual void onTick(double /*experimentTime_s*/, bool /*approach*/) noexcept {}
    // From the paced loop (LiveRun), a few times per overload window: of the `scheduled` ticks
    // of the last window_s (at most the window; less at the start of a run), `skipped` were
    // skipped; replies are the backend's recent transaction times and period_s the control period.
    virtual void onLoopLoad(double /*t_s*/, std::uint64_t /*skipped*/, std::uint64_t /*scheduled*/,
                            double /*window_s*/, const RecentReplies& /*replies*/, double /*period_s*/) noexcept {}
    // After a lane's read() that failed, before afterRead(): the backend's own words for it
    // (lastError(); a fixed buffer the guard copies, never keeps).
    virtual void onBackendError(std::size_t /*lane*/, const char* /*text*/) noexcept {}
    // A trip is latched: the runner stops the experiment clock and pushes no samples (the run
    // has ended; the loop only holds the safe output) until the guard re-arms.
    virtual bool latched() const noexcept { return false; }
};

}  // namespace ehss::rig
