#pragma once
// The shadow twin of a rig lane: the plant and supply model (HydraulicSystem, the supply model,
// the valve command chain and the integrator of the simulated backend) driven tick by tick by
// the commands written to the rig, beside it, and compared with what the rig measures.
//
// Anchoring (documented choice): at every tick the twin takes the measured position and
// velocity as its own (the mechanics cannot drift: the cylinder integrates flow), while its
// chamber and supply pressures are its own, pulled toward the measured ones by a first-order
// correction of gain L = 1 / pressureCorrection_s (a Luenberger correction on the pressures
// only: the twin neither drifts with the noise a closed valve integrates nor copies the
// measurement; a fault faster than pressureCorrection_s shows in full). From that state it
// integrates one tick with the command in effect, and the next tick's residuals are
// r = measured - predicted for x, v, p1, p2 and ps.
//
// A rig lane's command acts one sample time after its measurement (ehss-lab's Modbus cycle sends
// a tick's command with the next tick's read); commandDelay_s says so (NaN: that default for a
// hardware lane, 0 for a simulated one).
//
// Real time: construction allocates; reset(), observe() and command() do not (RK4 only: the
// twin refuses CVODE, whose re-initialisation may allocate).
#include <array>
#include <limits>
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
    bool hardware = true;
    double commandDelay_s = std::numeric_limits<double>::quiet_NaN();
    double pressureCorrection_s = 2.0;  // time constant of the pressure correction
    int rk4Substeps = 5;
};

struct TwinSample {
    bool valid = false;  // false before the first prediction
    std::array<double, kTwinSignals> predicted{}, residual{};  // residual = measured - predicted
};

class ShadowTwin {
public:
    explicit ShadowTwin(const TwinConfig& config);  // throws on a bad configuration

    // Anchors the twin at a measurement (the lane's first, or after a re-arm).
    void reset(const model::Measurement& y) noexcept;
    // The measurement of this tick: its residuals against the prediction of the last tick, then
    // the twin anchors at it.
    TwinSample observe(const model::Measurement& y) noexcept;
    // The command written this tick; the twin integrates to the next tick (dt) with the command
    // in effect. False on a solver failure (the twin then re-anchors at the next observe()).
    bool command(const model::ActuatorCommands& cmd, double dt_s) noexcept;

    const TwinConfig& config() const { return config_; }
    double commandDelay_s() const { return delay_; }

private:
    void setInputs(const model::ActuatorCommands& c) noexcept;

    TwinConfig config_;
    double delay_ = 0.0;
    std::unique_ptr<model::HydraulicSystem> system_;
    std::unique_ptr<sim::Integrator> integrator_;
    model::ValveActuator valve_;
    std::vector<double> state_, quad_;
    model::ActuatorCommands inEffect_{0.0, 0.0, false};
    double t_ = 0.0;
    bool anchored_ = false, predicted_ = false;
    std::array<double, kTwinSignals> prediction_{};
};

}  // namespace ehss::rig
