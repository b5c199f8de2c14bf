#pragma once
// The one place that turns a backend URL into the backends of a run (ehss-cli, ehss-lab, the
// tests and later the Python package), plus the safety limits that go with them. Qt-free.
//   "sim" (or "sim://")     one SimulatedBackend per requested supply (lockstep lanes)
//   "modbus://HOST:PORT"    one ModbusBackend driving ONE real supply (a rig has one pump)
// The factories sit in a registry by scheme: registerBackendScheme() replaces (or, with an empty
// factory, removes) one at run time, and BackendUrl::parse accepts every registered scheme
// ("SCHEME://ADDRESS", the factory reads the address); "modbus" without a factory means "not
// available in this build" (BackendUnavailable). Whether a backend string is the simulation
// is asked of the parsed URL (BackendUrl::namesSimulation), never by comparing it with "sim".
// Building a backend does no I/O: connecting is activate()'s.
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/Parameters.h"
#include "model/PlantParams.h"
#include "rig/Backend.h"
#include "rig/RegisterMap.h"
#include "rig/SafetySupervisor.h"
#include "sim/Integrator.h"

namespace ehss::session {

// The forms every parser message lists.
inline constexpr const char* kBackendUrlForms = "sim, modbus://HOST:PORT (PORT 1..65535)";

struct BackendUrl {
    std::string text;     // as given
    std::string scheme;   // "sim" | "modbus" | a scheme registered with registerBackendScheme
    std::string address;  // what follows "SCHEME://" ("" for sim); a registered scheme's factory parses it
    std::string host;     // modbus only
    int port = 0;         // modbus only
    bool simulated() const { return scheme == "sim"; }
    // Throws std::invalid_argument "backend 'TEXT': REASON; allowed: sim, modbus://HOST:PORT ..."
    // (and every other registered scheme as SCHEME://...). "sim" and "modbus" are always parsed
    // (a build without a Modbus factory refuses it in makeBackends, BackendUnavailable); any
    // other scheme parses while a factory is registered for it.
    static BackendUrl parse(const std::string& text);
    // True when text parses as the simulation ("sim", "sim://"); false for anything else,
    // including text that does not parse (a recording's or a history's backend string).
    static bool namesSimulation(const std::string& text) noexcept;
};

// Connection settings of a hardware rig besides host and port (GUI dialog, ehss-lab and
// ehss-cli options, setup files).
struct RigConnection {
    std::string registerMapFile;    // empty: the built-in virtual-rig map
    double replyTimeout_s = 0.020;  // [0.001, 1] s
    int unitId = -1;                // -1: the register map's; else [0, 255]
    bool operator==(const RigConnection&) const = default;
};
// Empty if usable; else the error naming the field, value, unit and allowed range, or the
// register map file's own error (the file is loaded).
std::string checkRigConnection(const RigConnection& connection);
// The register map a connection uses (its file, or the built-in map).
rig::RegisterMap registerMapFor(const RigConnection& connection);
// checkRigConnection and registerMapFor in one: the map read once, for the backend and the
// safety limits of a run (BackendRequest::registerMap). Throws std::invalid_argument with
// checkRigConnection's message.
std::shared_ptr<const rig::RegisterMap> loadRigConnection(const RigConnection& connection);

struct BackendRequest {
    BackendUrl url;
    RigConnection rig;           // modbus only
    // The register map of rig, read once (loadRigConnection); null: makeBackends and
    // safetyLimitsFor each read rig.registerMapFile.
    std::shared_ptr<const rig::RegisterMap> registerMap;
    model::ParameterSet params;  // effective parameters (experiment overrides applied)
    std::vector<model::SupplyKind> supplies = {model::SupplyKind::LoadSensing};
    sim::IntegratorConfig integrator = sim::defaultIntegratorConfig(sim::IntegratorKind::Rk4);
    double initialPosition_m = 0.05;  // simulation: rest position
};

// The scheme is valid but no backend for it is built in / registered.
class BackendUnavailable : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

using BackendListFactory =
    std::function<std::vector<std::unique_ptr<rig::Backend>>(const BackendRequest&)>;

void registerBackendScheme(const std::string& scheme, BackendListFactory factory);  // empty: remove
bool isBackendSchemeAvailable(const std::string& scheme);

// One backend per request.supplies entry, in lane order (modbus: exactly one supply, else
// std::invalid_argument). Throws BackendUnavailable (known scheme, nothing registered),
// std::invalid_argument (bad configuration) or whatever the factory throws.
std::vector<std::unique_ptr<rig::Backend>> makeBackends(const BackendRequest& request);

// Safety limits: SafetyLimits::fromMap for a rig; for the simulation SafetyLimits::defaults
// without the frozen-sensor check (a noiseless simulated plant at rest may repeat itself).
rig::SafetyLimits safetyLimitsFor(const BackendRequest& request);

}  // namespace ehss::session
