#include "model/PhysicalLoadSensingPump.h"

#include <algorithm>
#include <cmath>

#include "model/Orifice.h"

namespace ehss::model {
namespace {

constexpr double kThrottleEps_Pa = 1e3;  // laminar region of the throttle's signed root
constexpr double kPrvSmooth_Pa = 1e3;    // PRV cracking smoothed over 1 kPa

class PhysicalLoadSensingPump final : public SupplyModel {
public:
    explicit PhysicalLoadSensingPump(const SupplyParams& p) : p_(p) {}

    SupplyKind kind() const override { return SupplyKind::LoadSensing; }
    int stateSize() const override { return kPumpStates; }
    int pressureIndex() const override { return kPumpPs; }
    void setParams(const SupplyParams& params) override { p_ = params; }

    // At rest with the valve closed and u_rv = 0: p_LS = ps0 - p_m, spool centred, swash
    // angle supplying the throttle flow.
    void initialState(double ps0, std::span<double> s) const override {
        s[kPumpPs] = ps0;
        s[kPumpPls] = std::max(ps0 - margin(), 0.0);
        s[kPumpSpool] = ps0 - s[kPumpPls] - margin();
        s[kPumpSwash] = std::clamp(throttleFlow(s[kPumpPs] - s[kPumpPls]) / p_.lsQMax, 0.0, 1.0);
    }

    void stateScales(std::span<double> scale) const override {
        scale[kPumpPs] = 1e5;
        scale[kPumpPls] = 1e5;
        scale[kPumpSpool] = 1e5;
        scale[kPumpSwash] = 1e-2;
    }

    double commandedPressure(double uRv) const override {
        return margin() + p_.kRv * std::clamp(uRv, 0.0, p_.uRvMax);  // eq 13, Remark 1
    }

    SupplyPower calcDerivatives(std::span<const double> s, double q, double uRv,
                                std::span<double> ds) const override {
        const double ps = s[kPumpPs], pls = s[kPumpPls], y = s[kPumpSpool], eps = s[kPumpSwash];
        const double qTh = throttleFlow(ps - pls);
        const double d = pls - prvSetting(uRv);
        const double qPrv = p_.lsPrvGain * 0.5 * (d + std::sqrt(d * d + kPrvSmooth_Pa * kPrvSmooth_Pa));
        const double qPump = std::clamp(eps, 0.0, 1.0) * p_.lsQMax;
        ds[kPumpPs] = p_.lsBeta / p_.lsHoseVolume * (qPump - q - qTh);
        ds[kPumpPls] = p_.lsBeta / p_.lsLineVolume * (qTh - qPrv);
        const double yDot = (ps - pls - margin() - y) / p_.lsSpoolTau;
        ds[kPumpSpool] = yDot;
        ds[kPumpSwash] = swashRate(eps, -p_.lsSwashGain * (y + p_.lsDampingTime * yDot));

        SupplyPower out;
        out.pumpFlow_m3_s = qPump;
        out.supply_W = ps * qPump;
        out.pilot_W = (ps - pls) * qTh + pls * qPrv;
        out.stored_W = ps * (p_.lsHoseVolume / p_.lsBeta) * ds[kPumpPs] +
                       pls * (p_.lsLineVolume / p_.lsBeta) * ds[kPumpPls];
        return out;
    }

    bool calcJacobian(std::span<const double> s, double q, double uRv, std::span<double> J,
                      std::span<double> dq) const override {
        const int n = kPumpStates;
        std::fill(J.begin(), J.end(), 0.0);
        auto at = [&](int r, int c) -> double& { return J[c * n + r]; };
        const double ps = s[kPumpPs], pls = s[kPumpPls], eps = s[kPumpSwash];
        const double g = p_.lsThrottleCoeff * signedRootSlope(ps - pls, kThrottleEps_Pa);
        const double d = pls - prvSetting(uRv);
        const double gPrv = p_.lsPrvGain * 0.5 * (1.0 + d / std::sqrt(d * d + kPrvSmooth_Pa * kPrvSmooth_Pa));
        const double bh = p_.lsBeta / p_.lsHoseVolume, bl = p_.lsBeta / p_.lsLineVolume;
        at(kPumpPs, kPumpPs) = -bh * g;
        at(kPumpPs, kPumpPls) = bh * g;
        if (eps > 0.0 && eps < 1.0) at(kPumpPs, kPumpSwash) = bh * p_.lsQMax;
        at(kPumpPls, kPumpPs) = bl * g;
        at(kPumpPls, kPumpPls) = -bl * (g + gPrv);
        const double tc = p_.lsSpoolTau;
        at(kPumpSpool, kPumpPs) = 1.0 / tc;
        at(kPumpSpool, kPumpPls) = -1.0 / tc;
        at(kPumpSpool, kPumpSpool) = -1.0 / tc;
        // eps' = -K_sw (y (1 - tau_d/tau_c) + tau_d/tau_c (p_s - p_LS - p_m)) unless at a stop.
        const double y = s[kPumpSpool];
        const double yDot = (ps - pls - margin() - y) / tc;
        const double rate = -p_.lsSwashGain * (y + p_.lsDampingTime * yDot);
        if (swashRate(eps, rate) != 0.0) {
            const double k = p_.lsSwashGain * p_.lsDampingTime / tc;
            at(kPumpSwash, kPumpPs) = -k;
            at(kPumpSwash, kPumpPls) = k;
            at(kPumpSwash, kPumpSpool) = -p_.lsSwashGain * (1.0 - p_.lsDampingTime / tc);
        }
        (void)q;
        std::fill(dq.begin(), dq.end(), 0.0);
        dq[kPumpPs] = -bh;
        return true;
    }

private:
    // A pressure deficit (supply.pressure_deficit, a pump fault) is a compensator spring that
    // lost preload: the spool regulates p_s - p_LS to p_m - deficit, never below zero.
    double margin() const { return std::max(p_.pMargin - p_.pressureDeficit, 0.0); }

    double throttleFlow(double dp) const noexcept {
        return p_.lsThrottleCoeff * signedRoot(dp, kThrottleEps_Pa);
    }
    double prvSetting(double uRv) const noexcept {
        return p_.kRv * std::clamp(uRv, 0.0, p_.uRvMax);  // eq 13: p_Ls = k_rv u_rv
    }
    // The swash plate stops at zero and full angle.
    static double swashRate(double eps, double rate) noexcept {
        if ((eps <= 0.0 && rate < 0.0) || (eps >= 1.0 && rate > 0.0)) return 0.0;
        return rate;
    }

    SupplyParams p_;
};

}  // namespace

std::unique_ptr<SupplyModel> makePhysicalLoadSensingPump(const SupplyParams& params) {
    return std::make_unique<PhysicalLoadSensingPump>(params);
}

std::unique_ptr<SupplyModel> makeSupply(SupplyKind kind, const SupplyParams& params) {
    if (kind == SupplyKind::LoadSensing && params.physical) return makePhysicalLoadSensingPump(params);
    return makeLumpedSupply(kind, params);
}

}  // namespace ehss::model
