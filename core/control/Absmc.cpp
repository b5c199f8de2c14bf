#include "control/Absmc.h"

#include <algorithm>
#include <cmath>

namespace ehss::control {

double projectRate(double estimate, double rate, double lo, double hi) noexcept {
    if (estimate >= hi && rate > 0.0) return 0.0;
    if (estimate <= lo && rate < 0.0) return 0.0;
    return rate;
}

Absmc::Absmc(const model::ParameterSet& params) { setParameters(params); }

void Absmc::setParameters(const model::ParameterSet& s) {
    model_.plant = model::PlantParams::fromSet(s);
    model_.rootFloor_Pa = s.get("absmc.root_floor");
    g_.k1 = s.get("absmc.k1");
    g_.k2 = s.get("absmc.k2");
    g_.k3 = s.get("absmc.k3");
    g_.delta1 = s.get("absmc.delta1");
    g_.delta2 = s.get("absmc.delta2");
    g_.eps1 = s.get("absmc.eps1");
    g_.eps2 = s.get("absmc.eps2");
    g_.rho1 = s.get("absmc.rho1");
    g_.rho2 = s.get("absmc.rho2");
    g_.th1Min = s.get("absmc.theta1_min");
    g_.th1Max = s.get("absmc.theta1_max");
    g_.th2Min = s.get("absmc.theta2_min");
    g_.th2Max = s.get("absmc.theta2_max");
    g_.th2Init = s.get("absmc.theta2_init");
    theta1_ = std::clamp(theta1_, g_.th1Min, g_.th1Max);
    theta2_ = std::clamp(theta2_, g_.th2Min, g_.th2Max);
}

void Absmc::reset(const Measurement& y, const model::ReferenceSample&) {
    const auto& p = model_.plant;
    // Bumpless start: theta1 = (A1 (p1 - a p2) - Bc v) / m balances the measured state.
    theta1_ = std::clamp((p.A1 * (y.p1_Pa - p.a * y.p2_Pa) - p.Bc * y.velocity_m_s) / p.mass,
                         g_.th1Min, g_.th1Max);
    theta2_ = g_.th2Init;
}

ControllerOutput Absmc::step(const Measurement& y, const model::ReferenceSample& r,
                             double dt) noexcept {
    const auto& p = model_.plant;
    model_.update(y);
    const double x1 = y.position_m, x2 = y.velocity_m_s, x3 = y.p1_Pa, x4 = y.p2_Pa;
    const double x3bar = x3 - p.a * x4;
    const double mA = p.mass / p.A1;

    // Step 1 (18)-(20)
    const double e1 = x1 - r.position_m;
    const double e1dot = x2 - r.velocity_m_s;
    const double x2d = r.velocity_m_s - g_.k1 * e1;
    const double x2dDot = r.accel_m_s2 - g_.k1 * e1dot;
    const double e2 = x2 - x2d;

    // Adaptation rates (30) with projection (31)
    const double th1Dot = projectRate(theta1_, -e2 / g_.rho1, g_.th1Min, g_.th1Max);
    const double th2Dot = projectRate(theta2_, -e2 * x2 / g_.rho2, g_.th2Min, g_.th2Max);

    // Step 2 (24)
    const double t2 = std::tanh(e2 / g_.eps1);
    const double x3d = mA * (-e1 + theta2_ * x2 + theta1_ + x2dDot - g_.k2 * e2 - g_.delta1 * t2);
    const double e3 = x3bar - x3d;

    // x3d' analytically, x2' from the model
    const double x2DotModel = x3bar / mA - theta2_ * x2 - theta1_;
    const double x2dDDot = r.jerk_m_s3 - g_.k1 * (x2DotModel - r.accel_m_s2);
    const double e2dot = x2DotModel - x2dDot;
    const double sech2 = 1.0 - t2 * t2;
    const double x3dDot = mA * (-e1dot + th2Dot * x2 + theta2_ * x2DotModel + th1Dot + x2dDDot -
                                g_.k2 * e2dot - g_.delta1 * sech2 * e2dot / g_.eps1);

    // Step 3 (29)
    const double num = model_.f1 * x2 + model_.f2 * x3 - model_.f3 * x4 + x3dDot - g_.k3 * e3 -
                       g_.delta2 * std::tanh(e3 / g_.eps2) - e2 / mA;
    const double f4 = model_.f4(y, num);
    double u = num / f4;
    ControllerOutput out;
    if (!std::isfinite(u)) u = 0.0;
    out.saturated = std::abs(u) >= p.uMax;
    out.valve_V = std::clamp(u, -p.uMax, p.uMax);

    // Integrate the adaptation once per tick and keep it inside the bounds.
    theta1_ = std::clamp(theta1_ + dt * th1Dot, g_.th1Min, g_.th1Max);
    theta2_ = std::clamp(theta2_ + dt * th2Dot, g_.th2Min, g_.th2Max);
    out.theta1 = theta1_;
    out.theta2 = theta2_;
    out.surface = e3;
    return out;
}

}  // namespace ehss::control
