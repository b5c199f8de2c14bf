#pragma once
// One interface for the simulated plant and the hardware rig (ros2_control's split). The
// experiment runner, the controllers and the GUI never ask which one they drive.
//
// Lifecycle:   Unconfigured --configure()--> Inactive --activate()--> Active
//              Active --deactivate()--> Inactive;  any --(fault)--> Error --reset()--> Inactive
// configure/activate/deactivate may allocate and throw (bad configuration, no connection);
// read()/write() are the fast path: they return a status, never throw, never allocate.
// A failed read or write forces the safe output where the backend can still reach it.
#include <cstdint>
#include <string>

#include "model/Parameters.h"
#include "model/Signals.h"
#include "sim/Integrator.h"

namespace ehss::rig {

enum class BackendState { Unconfigured, Inactive, Active, Error };
enum class IoStatus { Ok, NotActive, Timeout, CommError, BadReply, DeviceFault, SolverFailure };

const char* stateText(BackendState state);
const char* statusText(IoStatus status);

// Energies known exactly by a simulated backend (quadratures of the ODE); hardware has none
// and the runner falls back to paper-style accounting from the recorded signals.
struct EnergyTruth {
    double supply_J = 0.0;
    double useful_J = 0.0;
    double metering_J = 0.0;
    double relief_J = 0.0;
    double leakage_J = 0.0;
    double friction_J = 0.0;
    double compression_J = 0.0;
    double pilot_J = 0.0;
    double kinetic_J = 0.0;      // state function, current value
    double stopSpring_J = 0.0;   // state function, current value
    double pumpVolume_m3 = 0.0;
    double psIntegral_Pa_s = 0.0;
    double deficitVolume_m3 = 0.0;
    double pumpFlow_m3_s = 0.0;  // instantaneous
};

// Fieldbus figures of a hardware backend, for status displays (any thread).
struct LinkStats {
    std::uint64_t transactions = 0;
    std::uint64_t failures = 0;
    std::uint64_t sampleRereads = 0;
    double roundTripP50_s = 0.0, roundTripP99_s = 0.0, roundTripMax_s = 0.0;
};

class Backend {
public:
    virtual ~Backend() = default;
    virtual std::string name() const = 0;
    virtual bool isSimulated() const = 0;
    virtual BackendState state() const = 0;

    // Activate with the actuator at rest; the first read() reports the rest state.
    virtual void activate() = 0;
    virtual void deactivate() = 0;

    // Sensors at time t_s (the simulated plant integrates up to t_s with the commands held).
    // out.t_s is the time the values describe: t_s, or later when the read itself had to wait
    // for the device (hardware); the runner then works that lane's tick at out.t_s.
    virtual IoStatus read(double t_s, model::Measurement& out) noexcept = 0;
    virtual IoStatus write(const model::ActuatorCommands& cmd) noexcept = 0;

    // Human-readable cause of the last non-Ok status (fixed buffer, no allocation on set).
    virtual const char* lastError() const noexcept = 0;

    // A parameter snapshot at a tick boundary (the simulated plant follows it; hardware
    // backends ignore plant parameters). Must not allocate.
    virtual void setParameters(const model::ParameterSet& /*params*/) noexcept {}

    // Fieldbus figures (thread-safe); false for backends without a link (the simulation).
    virtual bool linkStats(LinkStats& /*out*/) const noexcept { return false; }

    // Exact energies where the backend knows them; nullptr otherwise.
    virtual const EnergyTruth* truth() const noexcept { return nullptr; }

    // Integrator statistics of a simulated plant; nullptr for hardware.
    virtual const sim::IntegratorStats* solverStats() const noexcept { return nullptr; }
};

}  // namespace ehss::rig
