#include "rig/ShadowTwin.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "model/PhysicalLoadSensingPump.h"
#include "model/PlantProfile.h"

namespace ehss::rig {

namespace {
// Readings missing for longer than this many sample times: the twin re-anchors rather than
// integrate across the gap on the last command.
constexpr double kGapSamples = 20.0;
// Consecutive regular ticks that end an anchoring window.
constexpr int kAnchorTicks = 10;
}  // namespace

const char* twinSignalName(TwinSignal s) {
    static constexpr const char* kNames[kTwinSignals] = {"x", "v", "p1", "p2", "ps"};
    return kNames[static_cast<std::size_t>(s)];
}

ShadowTwin::ShadowTwin(const TwinConfig& config) : config_(config) {
    config_.params.validate();
    for (const auto& [name, value] : {std::pair{"pressure", config_.pressureCorrection_s},
                                      std::pair{"position", config_.positionCorrection_s}}) {
        if (!(value > 0.0) || !std::isfinite(value)) {
            throw std::invalid_argument(std::string("twin ") + name + " correction = " + model::formatValue(value) +
                                        " s is out of range; allowed (0, inf) s");
        }
    }
    const double ts = config_.params.get("control.sample_time");
    sampleTime_s_ = ts;
    correctionGain_ = std::min(1.0, ts / config_.pressureCorrection_s);
    positionGain_ = std::min(1.0, ts / config_.positionCorrection_s);
    system_ = std::make_unique<model::HydraulicSystem>(
        model::truePlantParams(config_.params),
        model::makeSupply(config_.supply, model::SupplyParams::fromSet(config_.params)),
        model::PlantOptions::fromSet(config_.params));
    valve_.set(config_.params.get("profile.valve_deadband"), config_.params.get("profile.valve_hysteresis"));
    sim::IntegratorConfig ic;
    ic.kind = sim::IntegratorKind::Rk4;
    ic.rk4Substeps = std::max(1, config_.rk4Substeps);
    ic.nominalInterval_s = ts;
    integrator_ = sim::makeIntegrator(ic);
    state_.assign(static_cast<std::size_t>(system_->stateSize()), 0.0);
    quad_.assign(static_cast<std::size_t>(system_->quadratureSize()), 0.0);
    system_->restState(0.05, config_.params.get("supply.p_margin"), state_);
    integrator_->initialize(*system_, 0.0, state_, quad_);
}

void ShadowTwin::setInputs(const model::ActuatorCommands& c) noexcept {
    const double cmd = c.enable && std::isfinite(c.valve_V) ? c.valve_V : 0.0;
    const double u = valve_.active() ? valve_.apply(cmd) : cmd;
    const double urv = c.enable && std::isfinite(c.prv_V) ? c.prv_V : 0.0;
    system_->setInputs(u, urv);
    integrator_->notifyInputJump();
}

void ShadowTwin::reset(const model::Measurement& y) noexcept {
    const double stroke = system_->plantParams().stroke;
    system_->restState(std::clamp(y.position_m, 0.0, stroke), std::max(y.ps_Pa, 0.0), state_);
    state_[model::kV] = y.velocity_m_s;
    state_[model::kP1] = std::max(y.p1_Pa, 0.0);
    state_[model::kP2] = std::max(y.p2_Pa, 0.0);
    std::fill(quad_.begin(), quad_.end(), 0.0);
    integrator_->initialize(*system_, y.t_s, state_, quad_);  // same sizes: no allocation for RK4
    valve_.reset();
    inEffect_ = {0.0, 0.0, false};
    havePending_ = false;
    setInputs(inEffect_);
    anchored_ = true;
    anchorX_m_ = state_[model::kX];
    anchorV_m_s_ = state_[model::kV];
    lastSeen_s_ = y.t_s;
    lastRegular_ = false;
    anchorTicksLeft_ = kAnchorTicks;
}

void ShadowTwin::command(const model::ActuatorCommands& cmd) noexcept {
    if (config_.hardware) {  // acts from the next read
        pending_ = cmd;
        havePending_ = true;
    } else {
        inEffect_ = cmd;
        setInputs(inEffect_);
    }
}

TwinSample ShadowTwin::observe(const model::Measurement& y) noexcept {
    TwinSample out;
    if (!anchored_) {
        reset(y);
        out.reanchored = true;
        return out;
    }
    const double interval = y.t_s - lastSeen_s_;
    if (interval > kGapSamples * sampleTime_s_) {  // a gap (communication loss): start afresh
        reset(y);
        out.reanchored = true;
        return out;
    }
    const bool regular = std::abs(interval - sampleTime_s_) <= 0.5 * sampleTime_s_;
    const bool residuals = regular && lastRegular_;
    lastSeen_s_ = y.t_s;
    lastRegular_ = regular;
    bool ok = true;
    if (y.t_s > integrator_->time()) ok = integrator_->advanceTo(y.t_s).ok;
    const auto x = integrator_->state();
    // The position is the integral of the measured velocity (trapezoidal over the interval
    // from the anchor), not of the model's: a model whose acceleration differs from the rig's
    // (other friction, a spool lag) would shift it by that difference times dt^2 / 2 every tick,
    // a steady offset of that over the position gain (about 2 mm for a 100 N friction mismatch
    // at 15 kg), which is not a position transmitter fault (the velocity residual shows it).
    // A model's velocity is no straight line within a tick (friction flips within
    // plant.friction_velocity at a reversal), so it is not used to correct this either. For a
    // perfect model the residual is the trapezoidal rule's error, jerk dt^3 / 12 a tick, held
    // by the position correction: about 0.1 um on the paper's harmonic.
    const double stroke = system_->plantParams().stroke;
    const double xPredicted = std::clamp(anchorX_m_ + 0.5 * (anchorV_m_s_ + y.velocity_m_s) * interval, 0.0, stroke);
    const std::array<double, kTwinSignals> predicted{xPredicted, x[model::kV], x[model::kP1], x[model::kP2],
                                                     system_->supplyPressure(x)};
    ok = ok && std::all_of(predicted.begin(), predicted.end(), [](double v) { return std::isfinite(v); });
    if (!ok) {
        reset(y);
        out.reanchored = true;
        return out;
    }
    const std::array<double, kTwinSignals> measured{y.position_m, y.velocity_m_s, y.p1_Pa, y.p2_Pa, y.ps_Pa};
    // Anchoring window: set to the measurement until kAnchorTicks regular ticks in a row.
    const bool anchoring = anchorTicksLeft_ > 0;
    if (anchoring) anchorTicksLeft_ = residuals ? anchorTicksLeft_ - 1 : kAnchorTicks;
    out.valid = residuals && !anchoring;
    out.reanchored = anchoring;
    out.predicted = predicted;
    for (std::size_t i = 0; i < kTwinSignals; ++i) out.residual[i] = out.valid ? measured[i] - predicted[i] : 0.0;
    // Anchor: the velocity from the rig, position and pressures the twin's own, corrected slowly
    // (in full while anchoring).
    std::copy(x.begin(), x.end(), state_.begin());
    const double xGain = anchoring ? 1.0 : positionGain_;
    state_[model::kX] = std::clamp(xPredicted + xGain * (y.position_m - xPredicted), 0.0, stroke);
    state_[model::kV] = y.velocity_m_s;
    anchorX_m_ = state_[model::kX];
    anchorV_m_s_ = y.velocity_m_s;
    const double gain = anchoring ? 1.0 : correctionGain_;  // looked up once: observe() runs every tick
    const auto ps = static_cast<std::size_t>(model::kSupplyStates + system_->supply().pressureIndex());
    for (const auto& [i, measuredPa] : {std::pair{static_cast<std::size_t>(model::kP1), y.p1_Pa},
                                        std::pair{static_cast<std::size_t>(model::kP2), y.p2_Pa}, std::pair{ps, y.ps_Pa}}) {
        state_[i] = std::max(0.0, state_[i] + gain * (measuredPa - state_[i]));  // a noisy 0 bar stays >= 0
    }
    integrator_->resetState(state_);
    if (havePending_) {  // the command sent with this read acts from now
        inEffect_ = pending_;
        havePending_ = false;
        setInputs(inEffect_);
    }
    return out;
}

}  // namespace ehss::rig
