#pragma once
// Supply architectures of MODEL.md section 2 behind one interface, so the plant (eqs 1-4) is
// the same for all three and a richer pump model can replace the lumped one.
//
// The supply owns a few states; one of them is the pressure at the valve's P port (p_s).
// It receives the flow the valve draws from the P port and the PRV command u_rv, and reports
// pump flow and the power it delivers and loses (integrated as quadratures by the system).
#include <memory>
#include <span>

#include "model/PlantParams.h"

namespace ehss::model {

struct SupplyPower {
    double pumpFlow_m3_s = 0.0;  // flow delivered by the pump
    double supply_W = 0.0;       // hydraulic power delivered by the pump, p * Q_pump
    double relief_W = 0.0;       // power thrown away over the relief valve (overflow)
    double pilot_W = 0.0;        // throttle / pilot-line losses (physical pump)
    double deficit_m3_s = 0.0;   // valve demand the pump could not deliver (lumped fixed pump)
    double stored_W = 0.0;       // rate of energy stored by compressing the supply's own volumes
};

class SupplyModel {
public:
    virtual ~SupplyModel() = default;
    virtual SupplyKind kind() const = 0;
    virtual int stateSize() const = 0;
    // Index (within the supply's states) of the valve-port pressure p_s.
    virtual int pressureIndex() const = 0;
    // States at rest with the valve closed and the supply at ps0.
    virtual void initialState(double ps0_Pa, std::span<double> s) const = 0;
    virtual void stateScales(std::span<double> scale) const = 0;
    // Steady supply pressure the command would give with the valve closed (Remark 1).
    virtual double commandedPressure(double uRv_V) const = 0;

    // ds/dt and power terms. qValve_m3_s: flow into the valve's P port.
    virtual SupplyPower calcDerivatives(std::span<const double> s, double qValve_m3_s,
                                        double uRv_V, std::span<double> ds) const = 0;

    // Jacobian: dds/ds (n x n column-major) and dds/dqValve (n); false = use finite differences.
    virtual bool calcJacobian(std::span<const double> s, double qValve_m3_s, double uRv_V,
                              std::span<double> dds_ds, std::span<double> dds_dq) const = 0;

    virtual void setParams(const SupplyParams& params) = 0;
};

// MODEL.md section 2, the reference (lumped) models:
//  fixed:        p_s = p_fix, Q_pump = Q_fix, overflow (Q_fix - Q_P) over the relief valve;
//  vspc:         p_s' = (k_rv u_rv - p_s) / tau_prv, Q_pump = Q_fix;
//  load_sensing: p_s' = (p_m + k_rv u_rv - p_s) / tau_pump, Q_pump = max(Q_P, 0).
// A supply fault supply.pressure_deficit (Pa, default 0) lowers each commanded pressure by that
// much (floored at 0); the fixed supply then relaxes to p_fix - deficit with tau_prv (healthy,
// p_s' = (p_fix - p_s) / tau_prv = 0 from p_s = p_fix: p_s = p_fix exactly).
std::unique_ptr<SupplyModel> makeLumpedSupply(SupplyKind kind, const SupplyParams& params);

}  // namespace ehss::model
