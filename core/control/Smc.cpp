#include "control/Smc.h"

#include <algorithm>
#include <cmath>

namespace ehss::control {

Smc::Smc(const model::ParameterSet& params) { setParameters(params); }

void Smc::setParameters(const model::ParameterSet& s) {
    model_.plant = model::PlantParams::fromSet(s);
    model_.rootFloor_Pa = s.get("absmc.root_floor");
    lambda_ = s.get("smc.lambda");
    eta_ = s.get("smc.eta");
    phi_ = s.get("smc.phi");
}

void Smc::reset(const Measurement&, const model::ReferenceSample&) { integral_ = 0.0; }

ControllerOutput Smc::step(const Measurement& y, const model::ReferenceSample& r,
                           double dt) noexcept {
    model_.update(y);
    const double e = y.position_m - r.position_m;
    const double s = e + lambda_ * integral_;
    const double vCmd = r.velocity_m_s - lambda_ * e - eta_ * std::tanh(s / phi_);
    const double num = model_.f1 * vCmd + model_.f2 * y.p1_Pa - model_.f3 * y.p2_Pa;
    double u = num / model_.f4(y, num);
    if (!std::isfinite(u)) u = 0.0;
    const double uMax = model_.plant.uMax;
    ControllerOutput out;
    out.saturated = std::abs(u) >= uMax;
    out.valve_V = std::clamp(u, -uMax, uMax);
    // e > 0 asks for negative u; freeze while saturated in that direction.
    const bool windup = (out.valve_V <= -uMax && e > 0.0) || (out.valve_V >= uMax && e < 0.0);
    if (!windup) integral_ += e * dt;
    out.theta1 = std::nan("");
    out.theta2 = std::nan("");
    out.surface = s;
    return out;
}

}  // namespace ehss::control
