#include "model/HydraulicSystem.h"

#include <algorithm>
#include <cmath>

#include "model/Orifice.h"

namespace ehss::model {

namespace {
constexpr int kMaxSupplyStates = 8;
}

HydraulicSystem::HydraulicSystem(const PlantParams& plant, std::unique_ptr<SupplyModel> supply,
                                 const PlantOptions& options)
    : p_(plant), supply_(std::move(supply)), hasSpool_(options.spoolTimeConstant_s > 0.0) {
    setOptions(options);
}

void HydraulicSystem::setOptions(const PlantOptions& options) noexcept {
    options_ = options;
    if (hasSpool_) options_.spoolTimeConstant_s = std::max(options_.spoolTimeConstant_s, 1e-4);
}

HydraulicSystem::Opening HydraulicSystem::opening(std::span<const double> x) const noexcept {
    if (!hasSpool_) return {u_, 0.0};
    const double xs = x[spoolIndex()];
    if (xs <= -p_.uMax) return {-p_.uMax, 0.0};
    if (xs >= p_.uMax) return {p_.uMax, 0.0};
    return {xs, 1.0};
}

void HydraulicSystem::setInputs(double valve_V, double prv_V) noexcept {
    u_ = std::clamp(valve_V, -p_.uMax, p_.uMax);
    uRv_ = prv_V;
}

double HydraulicSystem::endStopForce(double x, double v) const noexcept {
    // Stiff contact that only pushes (no adhesion): Hunt-Crossley-like clip at zero.
    if (x < 0.0) {
        return std::max(0.0, -p_.stopStiffness * x - p_.stopDamping * v);
    }
    if (x > p_.stroke) {
        return std::min(0.0, -p_.stopStiffness * (x - p_.stroke) - p_.stopDamping * v);
    }
    return 0.0;
}

ValveFlows HydraulicSystem::valveFlows(std::span<const double> x) const noexcept {
    return valveFlows(x, valveOpening(x));
}

ValveFlows HydraulicSystem::valveFlows(std::span<const double> x, double u,
                                       ValveFlowSlopes* slopes) const noexcept {
    const double p1 = x[kP1], p2 = x[kP2], ps = supplyPressure(x);
    // One metering edge of eq (1), q = c u r(dp), with dq/d(dp) and dq/du when asked for.
    struct Edge {
        double q = 0.0, dq_ddp = 0.0, dq_du = 0.0;
    };
    auto edge = [&](double dp) {
        const double r = signedRoot(dp, p_.pEps);
        Edge e{p_.c * u * r};
        if (slopes) {
            e.dq_ddp = p_.c * u * signedRootSlope(dp, p_.pEps);
            e.dq_du = p_.c * r;
        }
        return e;
    };
    ValveFlows f;
    ValveFlowSlopes d;
    if (u >= 0.0) {  // P->A, B->T
        const Edge in = edge(ps - p1), out = edge(p2 - p_.pt);
        if (!(p_.checkValve && in.q < 0.0)) {
            f.Q1 = in.q;
            d.Q1 = {.dp1 = -in.dq_ddp, .dp2 = 0.0, .dps = in.dq_ddp, .du = in.dq_du};
        }
        f.Q2 = out.q;
        d.Q2 = {.dp1 = 0.0, .dp2 = out.dq_ddp, .dps = 0.0, .du = out.dq_du};
        f.QP = f.Q1;
        d.QP = d.Q1;
    } else {  // P->B, A->T
        const Edge out = edge(p1 - p_.pt), in = edge(ps - p2);
        f.Q1 = out.q;
        d.Q1 = {.dp1 = out.dq_ddp, .dp2 = 0.0, .dps = 0.0, .du = out.dq_du};
        if (!(p_.checkValve && in.q > 0.0)) {
            f.Q2 = in.q;
            d.Q2 = {.dp1 = 0.0, .dp2 = -in.dq_ddp, .dps = in.dq_ddp, .du = in.dq_du};
        }
        f.QP = -f.Q2;
        d.QP = {.dp1 = -d.Q2.dp1, .dp2 = -d.Q2.dp2, .dps = -d.Q2.dps, .du = -d.Q2.du};
    }
    if (slopes) *slopes = d;
    return f;
}

SupplyPower HydraulicSystem::supplyPower(std::span<const double> x) const noexcept {
    double ds[kMaxSupplyStates];
    return supply_->calcDerivatives(x.subspan(kSupplyStates), valveFlows(x).QP, uRv_,
                                    std::span<double>(ds, supply_->stateSize()));
}

double HydraulicSystem::kineticEnergy(std::span<const double> x) const noexcept {
    return 0.5 * p_.mass * x[kV] * x[kV];
}

double HydraulicSystem::stopSpringEnergy(std::span<const double> x) const noexcept {
    const double pen = x[kX] < 0.0 ? -x[kX] : (x[kX] > p_.stroke ? x[kX] - p_.stroke : 0.0);
    return 0.5 * p_.stopStiffness * pen * pen;
}

int HydraulicSystem::calcDerivatives(double t, std::span<const double> x,
                                     std::span<double> dx, std::span<double> dq) const {
    const double pos = x[kX], v = x[kV], p1 = x[kP1], p2 = x[kP2];
    const double ps = supplyPressure(x);
    if (!std::isfinite(pos) || !std::isfinite(v) || !std::isfinite(p1) || !std::isfinite(p2) ||
        !std::isfinite(ps)) {
        return 1;  // recoverable: let the integrator retry with a smaller step
    }
    const ValveFlows f = valveFlows(x);
    const double V1 = p_.volume1(pos), V2 = p_.volume2(pos);
    const double h1 = p_.beta / V1, h2 = p_.beta / V2;
    const double load = loadForce(t);

    const double friction = options_.friction.replacesModel ? options_.friction.force(v, p_.frictionVelocity)
                                                            : p_.coulombForce * std::tanh(v / p_.frictionVelocity);
    const double stop = endStopForce(pos, v);
    const double leak1 = p_.Ct * p1 - p_.Ci * p2;  // flow lost from chamber 1
    const double leak2 = p_.Ct * p2 - p_.Ci * p1;

    dx[kX] = v;
    dx[kV] = (p1 * p_.A1 - p2 * p_.A2 - p_.Bc * v - load - friction + stop) / p_.mass;
    dx[kP1] = h1 * (f.Q1 - p_.A1 * v - leak1);
    dx[kP2] = h2 * (-f.Q2 + p_.A2 * v - leak2);
    const SupplyPower sp = supply_->calcDerivatives(x.subspan(kSupplyStates), f.QP, uRv_,
                                                    dx.subspan(kSupplyStates, supply_->stateSize()));
    // Valve spool lag (MODEL.md section 7): u_s' = (u - u_s) / tau_v.
    if (hasSpool_) dx[spoolIndex()] = (u_ - x[spoolIndex()]) / options_.spoolTimeConstant_s;

    // Energy ledger. Hydraulic power into the cylinder p1 Q1 - p2 Q2 splits into mechanical
    // power (p1 A1 - p2 A2) v, leakage Ci (p1-p2)^2 + Ce (p1^2 + p2^2) and compression.
    const double stopSpringPower = (pos < 0.0 || pos > p_.stroke)
                                       ? p_.stopStiffness * (pos < 0.0 ? pos : pos - p_.stroke) * v
                                       : 0.0;
    dq[kQSupply] = sp.supply_W;
    dq[kQUseful] = load * v;
    // Metering: from p_s down to gauge zero, so flow returned at p_t counts here too.
    dq[kQMetering] = ps * f.QP - (p1 * f.Q1 - p2 * f.Q2);
    dq[kQRelief] = sp.relief_W;
    dq[kQLeakage] = p1 * leak1 + p2 * leak2;
    dq[kQFriction] = p_.Bc * v * v + friction * v - (stop * v + stopSpringPower);
    dq[kQCompression] = p1 * (V1 / p_.beta) * dx[kP1] + p2 * (V2 / p_.beta) * dx[kP2] + sp.stored_W;
    dq[kQPilot] = sp.pilot_W;
    dq[kQPumpVolume] = sp.pumpFlow_m3_s;
    dq[kQPsIntegral] = ps;
    dq[kQDeficitVolume] = sp.deficit_m3_s;
    return 0;
}

void HydraulicSystem::stateScales(std::span<double> scale) const {
    scale[kX] = 1e-3;   // mm
    scale[kV] = 1e-3;   // mm/s
    scale[kP1] = 1e5;   // bar
    scale[kP2] = 1e5;
    supply_->stateScales(scale.subspan(kSupplyStates, supply_->stateSize()));
    if (hasSpool_) scale[spoolIndex()] = 1.0;  // V
}

int HydraulicSystem::calcJacobian(double /*t*/, std::span<const double> x,
                                  std::span<double> J) const {
    const int n = stateSize();
    const int ns = supply_->stateSize();
    const int ips = kSupplyStates + supply_->pressureIndex();
    std::fill(J.begin(), J.end(), 0.0);
    auto at = [&](int row, int col) -> double& { return J[col * n + row]; };

    const double pos = x[kX], v = x[kV], p1 = x[kP1], p2 = x[kP2];
    // Flows and their slopes from the one opening and the one branch calcDerivatives uses.
    const Opening o = opening(x);
    ValveFlowSlopes d;
    const ValveFlows f = valveFlows(x, o.u_V, &d);
    const double V1 = p_.volume1(pos), V2 = p_.volume2(pos);
    const double h1 = p_.beta / V1, h2 = p_.beta / V2;

    // x' = v
    at(kX, kV) = 1.0;
    // v'
    const double sech = 1.0 / std::cosh(v / p_.frictionVelocity);
    const double dFriction_dv = options_.friction.replacesModel ? options_.friction.slope(v, p_.frictionVelocity)
                                                                : p_.coulombForce * sech * sech / p_.frictionVelocity;
    double dStop_dx = 0.0, dStop_dv = 0.0;
    if (endStopForce(pos, v) != 0.0) {
        dStop_dx = -p_.stopStiffness;
        dStop_dv = -p_.stopDamping;
    }
    at(kV, kX) = dStop_dx / p_.mass;
    at(kV, kV) = (-p_.Bc - dFriction_dv + dStop_dv) / p_.mass;
    at(kV, kP1) = p_.A1 / p_.mass;
    at(kV, kP2) = -p_.A2 / p_.mass;
    // p1'
    const double F1 = f.Q1 - p_.A1 * v - (p_.Ct * p1 - p_.Ci * p2);
    const double dV1_dx = (p_.V01 + p_.A1 * pos > 0.05 * p_.V01) ? p_.A1 : 0.0;
    at(kP1, kX) = -h1 / V1 * dV1_dx * F1;
    at(kP1, kV) = -h1 * p_.A1;
    at(kP1, kP1) = h1 * (d.Q1.dp1 - p_.Ct);
    at(kP1, kP2) = h1 * (d.Q1.dp2 + p_.Ci);
    at(kP1, ips) = h1 * d.Q1.dps;
    // p2'
    const double F2 = -f.Q2 + p_.A2 * v - (p_.Ct * p2 - p_.Ci * p1);
    const double dV2_dx = (p_.V02 + p_.A2 * (p_.stroke - pos) > 0.05 * p_.V02) ? -p_.A2 : 0.0;
    at(kP2, kX) = -h2 / V2 * dV2_dx * F2;
    at(kP2, kV) = h2 * p_.A2;
    at(kP2, kP2) = h2 * (-d.Q2.dp2 - p_.Ct);
    at(kP2, kP1) = h2 * (-d.Q2.dp1 + p_.Ci);
    at(kP2, ips) = -h2 * d.Q2.dps;

    // Supply block, plus its coupling through the valve flow Q_P.
    double dds_ds[kMaxSupplyStates * kMaxSupplyStates];
    double dds_dq[kMaxSupplyStates];
    if (!supply_->calcJacobian(x.subspan(kSupplyStates, ns), f.QP, uRv_,
                               std::span<double>(dds_ds, ns * ns), std::span<double>(dds_dq, ns))) {
        return -1;
    }
    for (int r = 0; r < ns; ++r) {
        for (int c = 0; c < ns; ++c) at(kSupplyStates + r, kSupplyStates + c) = dds_ds[c * ns + r];
        at(kSupplyStates + r, kP1) += dds_dq[r] * d.QP.dp1;
        at(kSupplyStates + r, kP2) += dds_dq[r] * d.QP.dp2;
        at(kSupplyStates + r, ips) += dds_dq[r] * d.QP.dps;
    }
    // Spool state: its own lag row, and the flows' dependence on the opening (zero while the
    // spool is beyond +-u_max, where the opening is clamped).
    if (hasSpool_) {
        const int is = spoolIndex();
        at(is, is) = -1.0 / options_.spoolTimeConstant_s;
        at(kP1, is) = h1 * d.Q1.du * o.dU_dSpool;
        at(kP2, is) = -h2 * d.Q2.du * o.dU_dSpool;
        for (int r = 0; r < ns; ++r) at(kSupplyStates + r, is) += dds_dq[r] * d.QP.du * o.dU_dSpool;
    }
    return 0;
}

void HydraulicSystem::restState(double x0, double ps0, std::span<double> x) const {
    x[kX] = x0;
    x[kV] = 0.0;
    // p1 + p2 = ps0 and p1 - a p2 = F_L / A1
    const double load = p_.loadForce / p_.A1;
    x[kP2] = (ps0 - load) / (1.0 + p_.a);
    x[kP1] = ps0 - x[kP2];
    supply_->initialState(ps0, x.subspan(kSupplyStates, supply_->stateSize()));
    if (hasSpool_) x[spoolIndex()] = 0.0;  // valve centred at rest
}

}  // namespace ehss::model
