#pragma once
// The simulated rig: plant (eqs 1-4) + supply + integrator behind the Backend interface.
// Production code, tested like the hardware backend. read(t) integrates from the previous
// read to t with the commands of the last write() held (zero-order hold).
#include <array>
#include <limits>
#include <memory>
#include <vector>

#include "model/HydraulicSystem.h"
#include "model/Parameters.h"
#include "model/SensorModel.h"
#include "rig/Backend.h"
#include "sim/Integrator.h"

namespace ehss::rig {

struct SimulatedBackendConfig {
    model::ParameterSet params;  // plant, valve and supply parameters
    model::SupplyKind supply = model::SupplyKind::LoadSensing;
    sim::IntegratorConfig integrator;
    double initialPosition_m = 0.05;
    // Supply pressure at rest; NaN = p_fix for fixed, p_m for vspc and load_sensing.
    double initialSupplyPressure_Pa = std::numeric_limits<double>::quiet_NaN();
    // A friction law other than eq (4)'s (the virtual rig's --friction); kept over every
    // parameter snapshot. Default: the model's.
    model::FrictionLaw friction;
};

class SimulatedBackend final : public Backend {
public:
    explicit SimulatedBackend(const SimulatedBackendConfig& config);  // throws on bad config

    std::string name() const override;
    bool isSimulated() const override { return true; }
    BackendState state() const override { return state_; }
    void activate() override;
    void deactivate() override;
    IoStatus read(double t_s, model::Measurement& out) noexcept override;
    IoStatus write(const model::ActuatorCommands& cmd) noexcept override;
    const char* lastError() const noexcept override { return error_.data(); }
    const EnergyTruth* truth() const noexcept override { return &truth_; }

    // Takes effect from the current time on (parameter snapshot at a tick boundary).
    void setParameters(const model::ParameterSet& params) noexcept override;

    const model::HydraulicSystem& system() const { return *system_; }
    std::span<const double> plantState() const { return integrator_->state(); }
    const sim::IntegratorStats& integratorStats() const { return integrator_->stats(); }
    const sim::IntegratorStats* solverStats() const noexcept override { return &integrator_->stats(); }
    double time() const { return integrator_->time(); }
    model::SupplyKind supplyKind() const { return config_.supply; }
    // The exact plant signals at the last read (the controllers see read()'s measured ones).
    const model::Measurement& exactSignals() const { return exact_; }

private:
    void setError(const char* text) noexcept;
    model::PlantOptions plantOptions(const model::ParameterSet& params) const noexcept;
    void updateTruth() noexcept;

    SimulatedBackendConfig config_;
    std::unique_ptr<model::HydraulicSystem> system_;
    std::unique_ptr<sim::Integrator> integrator_;
    BackendState state_ = BackendState::Inactive;
    EnergyTruth truth_;
    // Measured-signal processing (MODEL.md section 7): noise, quantisation, velocity from
    // position; and the valve command chain (deadband, hysteresis).
    model::SensorModel sensors_;
    model::ValveActuator valve_;
    model::Measurement exact_;
    std::array<char, 512> error_{};
};

}  // namespace ehss::rig
