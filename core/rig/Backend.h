#pragma once
// One interface for the simulated plant and the hardware rig (ros2_control's split). The
// experiment runner, the controllers and the GUI never ask which one they drive.
//
// Lifecycle, as the backends implement it (ros2_control's states, without a separate
// configure step: construction is the configuration):
//
//   constructor ---------------> Inactive   validates the configuration, no I/O; throws on a
//                                           bad one (a backend never exists unconfigured)
//   Inactive --activate()------> Active     simulation: the plant at rest at the configured
//                                           position; rig: connect, safe output with the enable
//                                           off, wait for a clean status word. Throws (no
//                                           connection, device fault) and is then in Error.
//   Active --deactivate()------> Inactive   safe output, enable off, disconnect
//   Active --(fault)-----------> Error      solver failure (simulation); a rig stays Active
//                                           through link errors, which read()/write() report
//   Error --activate()---------> Active     the reset: activate() again from Error re-arms
//                                           from rest (there is no separate reset())
//
// The runner activates every lane at its start() and never deactivates; the destructor of a
// rig backend deactivates it. Unconfigured is in the enum for a future two-step backend only.
// activate()/deactivate() may allocate and throw; read()/write() are the fast path: they
// return a status, never throw, never allocate. A failed read or write forces the safe output
// where the backend can still reach it.
#include <cstdint>
#include <string>

#include "model/Parameters.h"
#include "model/Signals.h"
#include "sim/Integrator.h"

namespace ehss::rig {

enum class BackendState { Unconfigured, Inactive, Active, Error };
// OtherMaster: another client controls the rig (it refused a write with Modbus exception 06,
// server device busy, or its outputs read back other than this console wrote them).
enum class IoStatus { Ok, NotActive, Timeout, CommError, BadReply, DeviceFault, SolverFailure, OtherMaster };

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
    std::uint64_t transactions = 0;   // requests sent
    std::uint64_t failures = 0;       // timeouts + comm errors + bad replies
    std::uint64_t timeouts = 0;
    std::uint64_t commErrors = 0;
    std::uint64_t badReplies = 0;
    std::uint64_t staleReplies = 0;   // late replies skipped
    std::uint64_t sampleRereads = 0;  // reads repeated: reply older than the sample age limit
    std::uint64_t reconnects = 0;
    std::uint64_t deviceFaults = 0;   // cycles with a fault bit in the status word
    double roundTripP50_s = 0.0, roundTripP99_s = 0.0, roundTripP999_s = 0.0, roundTripMax_s = 0.0;
    double roundTripMean_s = 0.0;
    // The last kRecentRoundTrips exchanges (fewer at the start): what the link does now, not
    // over the whole run (a rig that slowed down mid-run).
    static constexpr int kRecentRoundTrips = 100;
    int recentRoundTrips = 0;
    double recentRoundTripP50_s = 0.0, recentRoundTripMax_s = 0.0;
};

// What a hardware backend drives, for reports (the run JSON): the register map by its name and
// source, and the device as it identifies itself (empty when it does not).
struct RigIdentity {
    std::string mapDevice;  // the map's "device" field
    std::string mapSource;  // its file, or the built-in map
    std::string device;     // the device's own identification (Modbus FC43/14), "" if none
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
    // out.t_s is the time the values describe: t_s (simulation); on hardware the time the
    // sample's request went out: just after t_s when the read itself asked the device (the
    // runner then works that lane's tick at out.t_s), before t_s for a sample read ahead by the
    // last write() (the runner books the row, i.e. the metrics, at out.t_s; the controller
    // works at t_s).
    virtual IoStatus read(double t_s, model::Measurement& out) noexcept = 0;
    virtual IoStatus write(const model::ActuatorCommands& cmd) noexcept = 0;

    // Human-readable cause of the last non-Ok status (fixed buffer, no allocation on set).
    virtual const char* lastError() const noexcept = 0;

    // A parameter snapshot at a tick boundary (the simulated plant follows it; hardware
    // backends ignore plant parameters). Must not allocate.
    virtual void setParameters(const model::ParameterSet& /*params*/) noexcept {}

    // Fieldbus figures (thread-safe); false for backends without a link (the simulation).
    virtual bool linkStats(LinkStats& /*out*/) const noexcept { return false; }

    // The rig's identity (hardware); false for the simulation.
    virtual bool identity(RigIdentity& /*out*/) const { return false; }

    // Exact energies where the backend knows them; nullptr otherwise.
    virtual const EnergyTruth* truth() const noexcept { return nullptr; }

    // Integrator statistics of a simulated plant; nullptr for hardware.
    virtual const sim::IntegratorStats* solverStats() const noexcept { return nullptr; }
};

}  // namespace ehss::rig
