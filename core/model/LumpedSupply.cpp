#include <algorithm>

#include "model/SupplyModel.h"

namespace ehss::model {
namespace {

// Lumped supply: one state, the valve-port pressure p_s, following its command with a
// first-order lag (MODEL.md section 2, "Reference (lumped) pump model").
class LumpedSupply final : public SupplyModel {
public:
    LumpedSupply(SupplyKind kind, const SupplyParams& p) : kind_(kind), p_(p) {}

    SupplyKind kind() const override { return kind_; }
    int stateSize() const override { return 1; }
    int pressureIndex() const override { return 0; }
    void initialState(double ps0, std::span<double> s) const override { s[0] = ps0; }
    void stateScales(std::span<double> scale) const override { scale[0] = 1e5; }
    void setParams(const SupplyParams& params) override { p_ = params; }

    double commandedPressure(double uRv) const override {
        const double u = std::clamp(uRv, 0.0, p_.uRvMax);
        double p = 0.0;
        switch (kind_) {
            case SupplyKind::Fixed: p = p_.pFix; break;
            case SupplyKind::Vspc: p = p_.kRv * u; break;                   // relief setting
            case SupplyKind::LoadSensing: p = p_.pMargin + p_.kRv * u; break;  // eq 13: p_m + p_Ls
        }
        // A supply fault (supply.pressure_deficit): the pump or its relief valve delivers less
        // than commanded; a pressure is never negative.
        return std::max(p - p_.pressureDeficit, 0.0);
    }

    // The fixed supply's relief valve relaxes p_s to p_fix (less a deficit) like the vspc one
    // (tau_prv); healthy, p_s starts at p_fix and stays there exactly.
    double timeConstant() const {
        return kind_ == SupplyKind::LoadSensing ? p_.tauPump : p_.tauPrv;
    }

    SupplyPower calcDerivatives(std::span<const double> s, double q, double uRv,
                                std::span<double> ds) const override {
        const double ps = s[0];
        SupplyPower out;
        ds[0] = (commandedPressure(uRv) - ps) / timeConstant();
        if (kind_ == SupplyKind::LoadSensing) {
            out.pumpFlow_m3_s = std::max(q, 0.0);
            out.supply_W = ps * out.pumpFlow_m3_s;
            // With the check valve off, reverse flow q < 0 returns to tank through the pump
            // line: it is throttled from p_s to tank, counted as relief loss.
            out.relief_W = ps * (out.pumpFlow_m3_s - q);
        } else {
            // Fixed displacement: Q_fix is delivered at p_s; what the valve does not take
            // overflows the relief valve. Demand above Q_fix is reported as a deficit.
            out.pumpFlow_m3_s = p_.qFix;
            out.supply_W = ps * p_.qFix;
            out.relief_W = ps * (p_.qFix - q);
            out.deficit_m3_s = std::max(q - p_.qFix, 0.0);
        }
        return out;
    }

    bool calcJacobian(std::span<const double>, double, double, std::span<double> dds_ds,
                      std::span<double> dds_dq) const override {
        dds_ds[0] = -1.0 / timeConstant();
        dds_dq[0] = 0.0;
        return true;
    }

private:
    SupplyKind kind_;
    SupplyParams p_;
};

}  // namespace

std::unique_ptr<SupplyModel> makeLumpedSupply(SupplyKind kind, const SupplyParams& params) {
    return std::make_unique<LumpedSupply>(kind, params);
}

}  // namespace ehss::model
