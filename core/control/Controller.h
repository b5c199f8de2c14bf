#pragma once
// Discrete position controllers (MODEL.md section 4) behind one interface: step() runs once
// per control tick with the measured signals and the reference, and returns the valve
// command held (zero-order hold) until the next tick. step() never allocates or throws.
#include <memory>
#include <string>

#include "model/ReferenceSample.h"
#include "model/Parameters.h"
#include "model/PlantParams.h"
#include "model/Signals.h"

namespace ehss::control {

// What the controller sees: measured signals only, never the plant state.
using model::Measurement;

struct ControllerOutput {
    double valve_V = 0.0;      // saturated to +-u_max
    bool saturated = false;
    // Diagnostics (NaN where a controller has no such quantity).
    double theta1 = 0.0;       // ABSMC estimate of F_L/m, m/s^2
    double theta2 = 0.0;       // ABSMC estimate of Bc/m, 1/s
    double surface = 0.0;      // e3 (ABSMC) or s (SMC) or integral of error (PID)
};

enum class ControllerKind { Absmc, Smc, Pid };
const char* controllerName(ControllerKind kind);
ControllerKind parseControllerKind(const std::string& text);  // "absmc" | "smc" | "pid"

class Controller {
public:
    virtual ~Controller() = default;
    virtual ControllerKind kind() const = 0;
    // Picks up a new parameter snapshot (gains, model) without resetting its internal state.
    virtual void setParameters(const model::ParameterSet& params) = 0;
    // Bumpless start from the first measurement.
    virtual void reset(const Measurement& y, const model::ReferenceSample& r) = 0;
    virtual ControllerOutput step(const Measurement& y, const model::ReferenceSample& r,
                                  double dt_s) noexcept = 0;
};

std::unique_ptr<Controller> makeController(ControllerKind kind, const model::ParameterSet& params);

// f1..f4 of eq (8) from the controller's model and the measured pressures; shared by ABSMC
// and SMC. The root pair of f4 is picked by the sign of the numerator it will divide.
struct FlowModel {
    double f1 = 0.0, f2 = 0.0, f3 = 0.0;
    double h1 = 0.0, h2 = 0.0;
    // f4 for the direction of the requested u (numerator sign).
    double f4(const Measurement& y, double numerator) const noexcept;
    model::PlantParams plant;
    double rootFloor_Pa = 1e4;

    void update(const Measurement& y) noexcept;
};

}  // namespace ehss::control
