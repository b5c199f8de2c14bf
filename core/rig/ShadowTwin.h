#pragma once
// The shadow twin of a rig lane: the plant and supply model (HydraulicSystem, the supply model,
// the valve command chain and the integrator of the simulated backend) driven tick by tick by
// the commands written to the rig, beside it, and compared with what the rig measures.
//
// Anchoring (documented choice): at every tick the twin takes the measured velocity as its own
// (the mechanics cannot drift: the cylinder integrates flow, and friction and load act on the
// measured motion), while its position and its chamber and supply pressures are its own, pulled
// toward the measured ones by first-order corrections of gain L = Ts / positionCorrection_s and
// Ts / pressureCorrection_s per tick (Luenberger corrections: the twin neither drifts with the
// noise a closed valve integrates nor copies the measurement; a fault faster than the
// correction shows in full: a transmitter offset is a residual that decays with that time
// constant). The twin's position is thus the integral of the measured velocity, held to the
// measured position over positionCorrection_s (the trapezoidal rule over the measured velocities
// of the interval: a model with other friction or a spool lag does not shift it; observe()): a position transmitter offset or gain error
// shows, while the rig's sampling-time jitter (a reply sampled a few milliseconds from its
// time stamp) costs only v times the jitter, once, instead of accumulating. From that state it
// integrates to the next measurement's time with the commands in effect, and the residuals are
// r = measured - predicted for x, v, p1, p2 and ps.
//
// On a rig lane a tick's command reaches the plant with the next tick's read (ehss-lab's Modbus
// cycle sends it in the same function-23 transaction), whenever that read comes: the twin holds
// the previous command until the next measurement's time. On a simulated lane the command acts
// at once.
//
// Real time: construction allocates; reset(), observe() and command() do not (RK4 only: the
// twin refuses CVODE, whose re-initialisation may allocate).
#include <array>
#include <memory>
#include <vector>

#include "model/HydraulicSystem.h"
#include "model/Parameters.h"
#include "model/SensorModel.h"
#include "model/Signals.h"
#include "sim/Integrator.h"

namespace ehss::rig {

// x, v, p1, p2, ps.
inline constexpr std::size_t kTwinSignals = 5;
enum class TwinSignal : int { Position, Velocity, P1, P2, Ps };
const char* twinSignalName(TwinSignal s);  // "x", "v", "p1", "p2", "ps"

struct TwinConfig {
    model::ParameterSet params;  // the calibrated model (a parameter file), else the defaults
    model::SupplyKind supply = model::SupplyKind::LoadSensing;
    bool hardware = true;  // commands act from the next read (see above); false: at once
    double pressureCorrection_s = 2.0;  // time constant of the pressure correction
    double positionCorrection_s = 1.0;  // time constant of the position correction
    int rk4Substeps = 5;
};

struct TwinSample {
    // false: no residual at this tick: the twin was (re-)anchored (reanchored), or the tick
    // was irregular (see ShadowTwin::observe).
    bool valid = false;
    bool reanchored = false;
    std::array<double, kTwinSignals> predicted{}, residual{};  // residual = measured - predicted
};

class ShadowTwin {
public:
    explicit ShadowTwin(const TwinConfig& config);  // throws on a bad configuration

    // Anchors the twin at a measurement (the lane's first, or after a re-arm).
    void reset(const model::Measurement& y) noexcept;
    // The measurement of this tick (at y.t_s): the twin integrates from its last anchor to y.t_s
    // with the commands in effect, the residuals are taken, then it anchors at y. A solver
    // failure re-anchors without residuals. Irregular ticks give no residual (valid = false)
    // but anchor as usual: a measurement taken more than half a sample time off the nominal
    // period after the previous one, and the one after it. A loop that stalled reads a sample
    // the rig took before the stall, stamped with the time after it: its position is then off
    // by v times the stall, which is timing, not a plant mismatch.
    // After a gap of more than 20 sample times without a reading (a communication loss) the
    // twin re-anchors at y (reanchored; the monitor settles again).
    // Anchoring takes a window, not one sample: after reset() the twin is set to every
    // measurement (reanchored, no residual) until 10 consecutive ticks were regular. The sample
    // that ends a gap is the one whose age is least known: a rig (or a loop) stalled between
    // sampling and replying hands over values older than their time stamp, and a twin anchored
    // on them would carry v times that age as a position offset for its correction time (a
    // false position alarm, seen under heavy load with a 22 ms stall).
    TwinSample observe(const model::Measurement& y) noexcept;
    // The command written this tick.
    void command(const model::ActuatorCommands& cmd) noexcept;

    const TwinConfig& config() const { return config_; }
    // Nominal delay from a measurement to its command acting: one sample time on a rig lane.
    double commandDelay_s() const { return config_.hardware ? config_.params.get("control.sample_time") : 0.0; }

private:
    void setInputs(const model::ActuatorCommands& c) noexcept;

    TwinConfig config_;
    double correctionGain_ = 0.0;  // per tick: sample time / pressureCorrection_s, at most 1
    double positionGain_ = 0.0;    // per tick: sample time / positionCorrection_s, at most 1
    std::unique_ptr<model::HydraulicSystem> system_;
    std::unique_ptr<sim::Integrator> integrator_;
    model::ValveActuator valve_;
    std::vector<double> state_, quad_;
    model::ActuatorCommands inEffect_{0.0, 0.0, false}, pending_{0.0, 0.0, false};
    bool anchored_ = false, havePending_ = false;
    double sampleTime_s_ = 1e-3, lastSeen_s_ = 0.0;
    double anchorX_m_ = 0.0, anchorV_m_s_ = 0.0;  // the position and measured velocity anchored last
    bool lastRegular_ = false;  // the previous interval was regular
    int anchorTicksLeft_ = 0;   // > 0: anchoring (see observe); regular ticks still to see
};

}  // namespace ehss::rig
