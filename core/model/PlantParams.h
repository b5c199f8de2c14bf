#pragma once
// Typed views of the parameter set for the fast path (built once per snapshot, no lookups
// at 1 kHz). Every field is SI.
#include "model/Parameters.h"

namespace ehss::model {

struct PlantParams {
    double A1 = 0.0, A2 = 0.0, a = 0.0;  // piston and annulus areas, a = A2/A1
    double stroke = 0.0;
    double V01 = 0.0, V02 = 0.0;
    double beta = 0.0;
    double rho = 0.0;
    double mass = 0.0;
    double Bc = 0.0;
    double loadForce = 0.0;
    double coulombForce = 0.0;
    double frictionVelocity = 0.0;
    double Ci = 0.0, Ce = 0.0, Ct = 0.0;
    double pt = 0.0;
    double stopStiffness = 0.0, stopDamping = 0.0;
    // valve
    double kqkx = 0.0;
    double c = 0.0;  // kq kx sqrt(2/rho)
    double uMax = 0.0;
    double pEps = 0.0;
    bool checkValve = true;

    static PlantParams fromSet(const ParameterSet& set);

    double volume1(double x) const;  // V1 = V01 + A1 x, kept positive
    double volume2(double x) const;  // V2 = V02 + A2 (L - x), kept positive
};

enum class SupplyKind { Fixed = 0, Vspc = 1, LoadSensing = 2 };
inline constexpr int kSupplyCount = 3;
const char* supplyName(SupplyKind kind);
// In words, for operators: "fixed pump", "VSPC", "load sensing".
const char* supplyTitle(SupplyKind kind);
SupplyKind parseSupplyKind(const std::string& text);  // "fixed" | "vspc" | "load_sensing"

struct SupplyParams {
    double pFix = 0.0, qFix = 0.0, pFloor = 0.0, pMargin = 0.0;
    double tauPrv = 0.0, tauPump = 0.0, kRv = 0.0, uRvMax = 0.0;
    double pressureDeficit = 0.0;  // supply fault: commanded pressure minus this (Pa)
    // Physical load-sensing pump (supply.model = 1; PhysicalLoadSensingPump.h).
    bool physical = false;
    double lsQMax = 0.0, lsHoseVolume = 0.0, lsLineVolume = 0.0, lsBeta = 0.0;
    double lsThrottleCoeff = 0.0, lsPrvGain = 0.0, lsSpoolTau = 0.0, lsSwashGain = 0.0;
    double lsDampingTime = 0.0;
    static SupplyParams fromSet(const ParameterSet& set);
};

}  // namespace ehss::model
