#include "rig/SimulatedBackend.h"

#include <cmath>
#include <cstring>

#include "model/PhysicalLoadSensingPump.h"
#include "model/PlantProfile.h"

namespace ehss::rig {

const char* stateText(BackendState s) {
    switch (s) {
        case BackendState::Unconfigured: return "unconfigured";
        case BackendState::Inactive: return "inactive";
        case BackendState::Active: return "active";
        case BackendState::Error: return "error";
    }
    return "?";
}

const char* statusText(IoStatus s) {
    switch (s) {
        case IoStatus::Ok: return "ok";
        case IoStatus::NotActive: return "not active";
        case IoStatus::Timeout: return "timeout";
        case IoStatus::CommError: return "communication error";
        case IoStatus::BadReply: return "bad reply";
        case IoStatus::DeviceFault: return "device fault";
        case IoStatus::SolverFailure: return "solver failure";
        case IoStatus::OtherMaster: return "rig in use by another master";
    }
    return "?";
}

SimulatedBackend::SimulatedBackend(const SimulatedBackendConfig& config) : config_(config) {
    config_.params.validate();
    // The plant integrates the true parameters (profile factors applied, MODEL.md section 7).
    const auto plant = model::truePlantParams(config_.params);
    const auto supply = model::SupplyParams::fromSet(config_.params);
    if (!(config_.initialPosition_m >= 0.0 && config_.initialPosition_m <= plant.stroke)) {
        throw model::ParameterError("initial position = " + model::formatValue(config_.initialPosition_m) +
                                    " m is outside the stroke [0, " + model::formatValue(plant.stroke) + "] m");
    }
    system_ = std::make_unique<model::HydraulicSystem>(plant, model::makeSupply(config_.supply, supply),
                                                      plantOptions(config_.params));
    sensors_.setParams(model::SensorParams::fromSet(config_.params));
    valve_.set(config_.params.get("profile.valve_deadband"), config_.params.get("profile.valve_hysteresis"));
    integrator_ = sim::makeIntegrator(config_.integrator);
    activate();
    state_ = BackendState::Inactive;
}

std::string SimulatedBackend::name() const {
    const bool physical = config_.supply == model::SupplyKind::LoadSensing && config_.params.get("supply.model") != 0.0;
    return std::string("simulated (") + model::supplyName(config_.supply) + (physical ? " physical pump" : "") + ", " +
           integrator_->name() + ")";
}

void SimulatedBackend::activate() {
    double ps0 = config_.initialSupplyPressure_Pa;
    if (std::isnan(ps0)) {
        ps0 = config_.supply == model::SupplyKind::Fixed ? config_.params.get("supply.p_fix")
                                                         : config_.params.get("supply.p_margin");
    }
    std::vector<double> x0(system_->stateSize());
    std::vector<double> q0(system_->quadratureSize(), 0.0);
    system_->restState(config_.initialPosition_m, ps0, x0);
    system_->setInputs(0.0, 0.0);
    integrator_->initialize(*system_, 0.0, x0, q0);
    exact_ = model::Measurement{0.0, x0[model::kX], x0[model::kV], x0[model::kP1], x0[model::kP2],
                                system_->supplyPressure(x0)};
    sensors_.reset(exact_);
    valve_.reset();
    error_[0] = '\0';
    updateTruth();
    state_ = BackendState::Active;
}

void SimulatedBackend::deactivate() {
    system_->setInputs(0.0, 0.0);
    state_ = BackendState::Inactive;
}

void SimulatedBackend::setParameters(const model::ParameterSet& params) noexcept {
    system_->setPlantParams(model::truePlantParams(params));
    system_->setSupplyParams(model::SupplyParams::fromSet(params));  // supply.model: fixed at construction
    system_->setOptions(plantOptions(params));
    sensors_.setParams(model::SensorParams::fromSet(params));
    valve_.set(params.get("profile.valve_deadband"), params.get("profile.valve_hysteresis"));
    integrator_->notifyInputJump();
}

model::PlantOptions SimulatedBackend::plantOptions(const model::ParameterSet& params) const noexcept {
    model::PlantOptions o = model::PlantOptions::fromSet(params);
    o.friction = config_.friction;
    return o;
}

void SimulatedBackend::setError(const char* text) noexcept {
    std::strncpy(error_.data(), text, error_.size() - 1);
    error_[error_.size() - 1] = '\0';
}

IoStatus SimulatedBackend::read(double t_s, model::Measurement& out) noexcept {
    if (state_ != BackendState::Active) return state_ == BackendState::Error
                                                   ? IoStatus::SolverFailure
                                                   : IoStatus::NotActive;
    if (t_s > integrator_->time()) {
        const sim::AdvanceResult r = integrator_->advanceTo(t_s);
        if (!r.ok) {
            setError(r.error.c_str());
            state_ = BackendState::Error;
            return IoStatus::SolverFailure;
        }
    }
    const auto x = integrator_->state();
    exact_.t_s = integrator_->time();
    exact_.position_m = x[model::kX];
    exact_.velocity_m_s = x[model::kV];
    exact_.p1_Pa = x[model::kP1];
    exact_.p2_Pa = x[model::kP2];
    exact_.ps_Pa = system_->supplyPressure(x);
    sensors_.measure(exact_, out);
    updateTruth();
    return IoStatus::Ok;
}

IoStatus SimulatedBackend::write(const model::ActuatorCommands& cmd) noexcept {
    if (state_ != BackendState::Active) return IoStatus::NotActive;
    const double uCmd = cmd.enable && std::isfinite(cmd.valve_V) ? cmd.valve_V : 0.0;
    const double u = valve_.active() ? valve_.apply(uCmd) : uCmd;
    const double urv = cmd.enable && std::isfinite(cmd.prv_V) ? cmd.prv_V : 0.0;
    if (u != system_->valveInput() || urv != system_->prvInput()) {
        system_->setInputs(u, urv);
        integrator_->notifyInputJump();
    }
    return IoStatus::Ok;
}

void SimulatedBackend::updateTruth() noexcept {
    const auto q = integrator_->quadratures();
    const auto x = integrator_->state();
    truth_.supply_J = q[model::kQSupply];
    truth_.useful_J = q[model::kQUseful];
    truth_.metering_J = q[model::kQMetering];
    truth_.relief_J = q[model::kQRelief];
    truth_.leakage_J = q[model::kQLeakage];
    truth_.friction_J = q[model::kQFriction];
    truth_.compression_J = q[model::kQCompression];
    truth_.pilot_J = q[model::kQPilot];
    truth_.pumpVolume_m3 = q[model::kQPumpVolume];
    truth_.psIntegral_Pa_s = q[model::kQPsIntegral];
    truth_.deficitVolume_m3 = q[model::kQDeficitVolume];
    truth_.kinetic_J = system_->kineticEnergy(x);
    truth_.stopSpring_J = system_->stopSpringEnergy(x);
    truth_.pumpFlow_m3_s = system_->supplyPower(x).pumpFlow_m3_s;
}

}  // namespace ehss::rig
