#pragma once
// Adaptive backstepping sliding-mode controller, eqs (18)-(31) with MODEL.md's typo fixes:
//   e1 = x1 - xd,  x2d = xd' - k1 e1,  e2 = x2 - x2d
//   x3d = m/A1 (-e1 + th2 x2 + th1 + x2d' - k2 e2 - delta1 tanh(e2/eps1))         (24)
//   e3 = (p1 - a p2) - x3d
//   u = (f1 x2 + f2 x3 - f3 x4 + x3d' - k3 e3 - delta2 tanh(e3/eps2) - A1/m e2) / f4 (29)
//   th1' = -e2 / rho1,  th2' = -e2 x2 / rho2, projected onto [min, max]            (30)-(31)
// x3d' is analytic, with the unmeasured x2' replaced by (A1/m) x3bar - th2 x2 - th1.
// The adaptation is integrated once per tick (explicit Euler) after u is computed.
#include "control/Controller.h"

namespace ehss::control {

class Absmc final : public Controller {
public:
    explicit Absmc(const model::ParameterSet& params);
    ControllerKind kind() const override { return ControllerKind::Absmc; }
    void setParameters(const model::ParameterSet& params) override;
    void reset(const Measurement& y, const model::ReferenceSample& r) override;
    ControllerOutput step(const Measurement& y, const model::ReferenceSample& r,
                          double dt_s) noexcept override;

    double theta1() const { return theta1_; }
    double theta2() const { return theta2_; }

private:
    struct Gains {
        double k1, k2, k3, delta1, delta2, eps1, eps2, rho1, rho2;
        double th1Min, th1Max, th2Min, th2Max, th2Init;
    };
    FlowModel model_;
    Gains g_{};
    double theta1_ = 0.0;
    double theta2_ = 0.0;
};

// (31): zero the rate that would push an estimate past its bound.
double projectRate(double estimate, double rate, double lo, double hi) noexcept;

}  // namespace ehss::control
