#pragma once
// PID on the position error xd - x (MODEL.md section 4, the comparison):
//   u = Kp (xd - x) + Ki integral(xd - x) + Kd (xd' - v)
// Conditional-integration anti-windup: the integral is frozen while u is saturated in the
// direction the error pushes it.
#include "control/Controller.h"

namespace ehss::control {

class Pid final : public Controller {
public:
    explicit Pid(const model::ParameterSet& params);
    ControllerKind kind() const override { return ControllerKind::Pid; }
    void setParameters(const model::ParameterSet& params) override;
    void reset(const Measurement& y, const model::ReferenceSample& r) override;
    ControllerOutput step(const Measurement& y, const model::ReferenceSample& r,
                          double dt_s) noexcept override;

private:
    double kp_ = 0.0, ki_ = 0.0, kd_ = 0.0, uMax_ = 10.0;
    double integral_ = 0.0;
};

}  // namespace ehss::control
