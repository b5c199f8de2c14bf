#pragma once
// Flow-matching sliding-mode controller (MODEL.md section 4, the comparison):
//   s = e + lam * integral(e),  v_cmd = xd' - lam e - eta tanh(s / phi)
//   u = (f1 v_cmd + f2 p1 - f3 p2) / f4   (root pair of f4 picked by the numerator's sign)
// Conditional-integration anti-windup: the integral is frozen while u is saturated in the
// direction the error pushes it.
#include "control/Controller.h"

namespace ehss::control {

class Smc final : public Controller {
public:
    explicit Smc(const model::ParameterSet& params);
    ControllerKind kind() const override { return ControllerKind::Smc; }
    void setParameters(const model::ParameterSet& params) override;
    void reset(const Measurement& y, const model::ReferenceSample& r) override;
    ControllerOutput step(const Measurement& y, const model::ReferenceSample& r,
                          double dt_s) noexcept override;

private:
    FlowModel model_;
    double lambda_ = 0.0, eta_ = 0.0, phi_ = 0.0;
    double integral_ = 0.0;
};

}  // namespace ehss::control
