#pragma once
// Single-rod cylinder driven by a proportional directional valve from a supply
// (MODEL.md section 1, eqs 1-4), as one ODE:
//
//   x'  = v
//   m v' = p1 A1 - p2 A2 - Bc v - F_L - F_c tanh(v / v_s) + F_stop(x, v)        (4)
//   p1' = beta/V1 (Q1 - A1 v - Ct p1 + Ci p2)                                    (3)
//   p2' = beta/V2 (-Q2 + A2 v - Ct p2 + Ci p1)                                   (3)
//   u >= 0: Q1 = c u r(ps - p1), Q2 = c u r(p2 - pt), Q_P = Q1                  (1)
//   u <  0: Q1 = c u r(p1 - pt), Q2 = c u r(ps - p2), Q_P = -Q2                 (1)
//   supply states (SupplyModel), one of which is ps.
//   optional spool state (PlantOptions::spoolTimeConstant_s > 0 at construction, MODEL.md
//   section 7): u_s' = (u - u_s) / tau_v, and the flows use u_s instead of u. It sits after
//   the supply states, so the layout [x, v, p1, p2, supply...] is unchanged.
//   F_L(t) = plant.load_force + LoadProfile (step or sine), plant side only.
//   PlantOptions::friction may replace F_c tanh(v / v_s) by a Stribeck + viscous law (plant
//   side only: the virtual rig's plant that is not the model).
//
// c = kq kx sqrt(2/rho), r = signedRoot (Orifice.h); a check valve keeps Q_P >= 0.
// End stops at 0 and L are a stiff spring-damper contact that only pushes.
//
// Quadratures (energies in J, volumes in m^3) close the energy balance:
//   supply = useful + metering + relief + leakage + friction + compression + pilot
//            + change of kinetic energy + change of end-stop spring energy.
#include <array>
#include <memory>
#include <span>

#include "model/PlantParams.h"
#include "model/PlantProfile.h"
#include "model/SupplyModel.h"
#include "sim/OdeSystem.h"

namespace ehss::model {

enum PlantState : int { kX = 0, kV = 1, kP1 = 2, kP2 = 3, kSupplyStates = 4 };

enum Quadrature : int {
    kQSupply = 0,      // integral(p_pump Q_pump)           J
    kQUseful,          // integral(F_L v)                   J
    kQMetering,        // losses across the valve edges     J
    kQRelief,          // relief / overflow losses          J
    kQLeakage,         // internal + external leakage       J
    kQFriction,        // viscous + Coulomb + stop damping  J
    kQCompression,     // integral(V/beta p p') both sides  J
    kQPilot,           // throttle / pilot line             J
    kQPumpVolume,      // integral(Q_pump)                  m^3
    kQPsIntegral,      // integral(p_s) dt                  Pa*s (paper-style VSPC energy)
    kQDeficitVolume,   // integral(max(Q_P - Q_fix, 0))     m^3
    kQuadratureCount
};

struct ValveFlows {
    double Q1 = 0.0;  // into chamber 1 (negative: out of it)
    double Q2 = 0.0;  // out of chamber 2 (negative: into it)
    double QP = 0.0;  // into the valve's P port
};

// Partial derivatives of one valve flow (m^3/s) with respect to p1, p2, p_s (per Pa) and the
// valve opening (per V); zero where the check valve clips the flow.
struct FlowSlopes {
    double dp1 = 0.0, dp2 = 0.0, dps = 0.0, du = 0.0;
};
struct ValveFlowSlopes {
    FlowSlopes Q1, Q2, QP;
};

class HydraulicSystem final : public sim::OdeSystem {
public:
    HydraulicSystem(const PlantParams& plant, std::unique_ptr<SupplyModel> supply,
                    const PlantOptions& options = {});

    // Zero-order-hold inputs for the next interval. u is clamped to +-u_max.
    void setInputs(double valve_V, double prv_V) noexcept;
    double valveInput() const noexcept { return u_; }
    double prvInput() const noexcept { return uRv_; }
    void setPlantParams(const PlantParams& plant) noexcept { p_ = plant; }
    void setSupplyParams(const SupplyParams& supply) { supply_->setParams(supply); }
    const PlantParams& plantParams() const noexcept { return p_; }
    const SupplyModel& supply() const noexcept { return *supply_; }
    // Spool lag and load profile; the spool state exists only if it did at construction
    // (then tau is floored at 0.1 ms). Does not allocate.
    void setOptions(const PlantOptions& options) noexcept;
    const PlantOptions& options() const noexcept { return options_; }
    bool hasSpoolState() const noexcept { return hasSpool_; }
    int spoolIndex() const noexcept { return kSupplyStates + supply_->stateSize(); }
    // Valve opening in V the flows see: the spool state clamped to +-u_max, or the held
    // command. The one place that decides it, for calcDerivatives and calcJacobian alike.
    double valveOpening(std::span<const double> x) const noexcept { return opening(x).u_V; }
    double loadForce(double t_s) const noexcept { return p_.loadForce + options_.load.extraForce(t_s); }

    int stateSize() const override { return kSupplyStates + supply_->stateSize() + (hasSpool_ ? 1 : 0); }
    int quadratureSize() const override { return kQuadratureCount; }
    int calcDerivatives(double t, std::span<const double> x, std::span<double> dxdt,
                        std::span<double> dqdt) const override;
    void stateScales(std::span<double> scale) const override;
    bool hasJacobian() const override { return true; }
    int calcJacobian(double t, std::span<const double> x, std::span<double> jac) const override;

    // Rest equilibrium at position x0 with supply pressure ps0 (MODEL.md section 1):
    // v = 0, p1 + p2 = ps0, p1 - a p2 = F_L / A1.
    void restState(double x0_m, double ps0_Pa, std::span<double> x) const;

    double supplyPressure(std::span<const double> x) const noexcept {
        return x[kSupplyStates + supply_->pressureIndex()];
    }
    ValveFlows valveFlows(std::span<const double> x) const noexcept;
    // Flows of eq (1) at a given opening; with slopes, also their partial derivatives, from
    // the same branch (direction of the opening, check valve) that gives the flows.
    ValveFlows valveFlows(std::span<const double> x, double opening_V,
                          ValveFlowSlopes* slopes = nullptr) const noexcept;
    SupplyPower supplyPower(std::span<const double> x) const noexcept;
    double kineticEnergy(std::span<const double> x) const noexcept;
    double stopSpringEnergy(std::span<const double> x) const noexcept;
    double endStopForce(double x, double v) const noexcept;

private:
    struct Opening {
        double u_V = 0.0;
        double dU_dSpool = 0.0;  // d opening / d spool state: 0 without it or while clamped
    };
    Opening opening(std::span<const double> x) const noexcept;

    PlantParams p_;
    std::unique_ptr<SupplyModel> supply_;
    PlantOptions options_;
    bool hasSpool_ = false;
    double u_ = 0.0;
    double uRv_ = 0.0;
};

}  // namespace ehss::model
