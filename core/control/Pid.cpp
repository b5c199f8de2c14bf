#include "control/Pid.h"

#include <algorithm>
#include <cmath>

namespace ehss::control {

Pid::Pid(const model::ParameterSet& params) { setParameters(params); }

void Pid::setParameters(const model::ParameterSet& s) {
    kp_ = s.get("pid.kp");
    ki_ = s.get("pid.ki");
    kd_ = s.get("pid.kd");
    uMax_ = s.get("valve.u_max");
}

void Pid::reset(const Measurement&, const model::ReferenceSample&) { integral_ = 0.0; }

ControllerOutput Pid::step(const Measurement& y, const model::ReferenceSample& r,
                           double dt) noexcept {
    const double err = r.position_m - y.position_m;
    const double u = kp_ * err + ki_ * integral_ + kd_ * (r.velocity_m_s - y.velocity_m_s);
    ControllerOutput out;
    out.saturated = std::abs(u) >= uMax_;
    out.valve_V = std::isfinite(u) ? std::clamp(u, -uMax_, uMax_) : 0.0;
    const bool windup = (out.valve_V >= uMax_ && err > 0.0) || (out.valve_V <= -uMax_ && err < 0.0);
    if (!windup) integral_ += err * dt;
    out.theta1 = std::nan("");
    out.theta2 = std::nan("");
    out.surface = integral_;
    return out;
}

}  // namespace ehss::control
