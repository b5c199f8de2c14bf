#pragma once
// Backend URL -> the list of backends for a run (one per supply lane, in lane order). Qt-free.
//   "sim"                  simulated plant + supply + integrator per lane (always available)
//   "modbus://HOST:PORT"   hardware rig: core/rig's Modbus backend (rig::makeBackends)
// registerBackendScheme() replaces (or, with an empty factory, removes) a scheme at run time
// (a scheme without a factory says the hardware backend is not available); nothing else in
// the GUI changes. A hardware rig has
// one real supply: LoopBridge runs a hardware backend with one lane at 1x.
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/Parameters.h"
#include "model/PlantParams.h"
#include "rig/Backend.h"
#include "sim/Integrator.h"

namespace ehss::ui {

struct BackendUrl {
    std::string text;    // as given
    std::string scheme;  // "sim" | "modbus" | ...
    std::string host;
    int port = 0;
    // Throws std::invalid_argument naming the text and the accepted forms.
    static BackendUrl parse(const std::string& text);
};

// Connection settings of a hardware rig besides host and port (GUI dialog, ehss-lab options).
struct RigConnection {
    std::string registerMapFile;    // empty: the built-in virtual-rig map
    double replyTimeout_s = 0.020;  // [0.001, 1] s
    int unitId = -1;                // -1: the register map's; else [0, 255]
    bool operator==(const RigConnection&) const = default;
};
// Empty if usable; else the error naming the field, value, unit and allowed range, or the
// register map file's own error (loads the file when the hardware backend is built in).
std::string checkRigConnection(const RigConnection& connection);

struct BackendRequest {
    BackendUrl url;
    RigConnection rig;           // modbus only
    model::ParameterSet params;  // effective parameters (experiment overrides applied)
    std::vector<model::SupplyKind> supplies;
    sim::IntegratorConfig integrator;
    double initialPosition_m = 0.05;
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

// Throws BackendUnavailable (known scheme, nothing registered), std::invalid_argument (bad
// URL) or whatever the factory throws (connection refused, bad configuration).
std::vector<std::unique_ptr<rig::Backend>> makeBackends(const BackendRequest& request);

}  // namespace ehss::ui
