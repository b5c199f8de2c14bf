#include "model/PlantParams.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ehss::model {

PlantParams PlantParams::fromSet(const ParameterSet& s) {
    PlantParams p;
    const double D = s.get("plant.piston_diameter");
    const double d = s.get("plant.rod_diameter");
    p.A1 = std::numbers::pi / 4.0 * D * D;
    p.A2 = std::numbers::pi / 4.0 * (D * D - d * d);
    p.a = p.A2 / p.A1;
    p.stroke = s.get("plant.stroke");
    p.V01 = s.get("plant.dead_volume_1");
    p.V02 = s.get("plant.dead_volume_2");
    p.beta = s.get("plant.bulk_modulus");
    p.rho = s.get("plant.oil_density");
    p.mass = s.get("plant.mass");
    p.Bc = s.get("plant.viscous_damping");
    p.loadForce = s.get("plant.load_force");
    p.coulombForce = s.get("plant.coulomb_friction");
    p.frictionVelocity = s.get("plant.friction_velocity");
    p.Ci = s.get("plant.leakage_internal");
    p.Ce = s.get("plant.leakage_external");
    p.Ct = p.Ci + p.Ce;
    p.pt = s.get("plant.tank_pressure");
    p.stopStiffness = s.get("plant.end_stop_stiffness");
    p.stopDamping = s.get("plant.end_stop_damping");
    p.kqkx = s.get("valve.flow_gain");
    p.c = p.kqkx * std::sqrt(2.0 / p.rho);
    p.uMax = s.get("valve.u_max");
    p.pEps = s.get("valve.p_eps");
    p.checkValve = s.get("valve.check_valve") != 0.0;
    return p;
}

double PlantParams::volume1(double x) const {
    // Penetration into the end stop is tiny with a stiff contact; the floor only keeps the
    // volume positive if a user makes the stop soft.
    return std::max(V01 + A1 * x, 0.05 * V01);
}

double PlantParams::volume2(double x) const {
    return std::max(V02 + A2 * (stroke - x), 0.05 * V02);
}

const char* supplyName(SupplyKind kind) {
    switch (kind) {
        case SupplyKind::Fixed: return "fixed";
        case SupplyKind::Vspc: return "vspc";
        case SupplyKind::LoadSensing: return "load_sensing";
    }
    return "?";
}

const char* supplyTitle(SupplyKind kind) {
    switch (kind) {
        case SupplyKind::Fixed: return "fixed pump";
        case SupplyKind::Vspc: return "VSPC";
        case SupplyKind::LoadSensing: return "load sensing";
    }
    return "?";
}

SupplyKind parseSupplyKind(const std::string& text) {
    if (text == "fixed") return SupplyKind::Fixed;
    if (text == "vspc") return SupplyKind::Vspc;
    if (text == "load_sensing") return SupplyKind::LoadSensing;
    throw ParameterError("unknown supply '" + text + "'; allowed: fixed, vspc, load_sensing");
}

SupplyParams SupplyParams::fromSet(const ParameterSet& s) {
    SupplyParams p;
    p.pFix = s.get("supply.p_fix");
    p.qFix = s.get("supply.q_fix");
    p.pFloor = s.get("supply.p_floor");
    p.pMargin = s.get("supply.p_margin");
    p.tauPrv = s.get("supply.tau_prv");
    p.tauPump = s.get("supply.tau_pump");
    p.kRv = s.get("supply.k_rv");
    p.uRvMax = s.get("supply.u_rv_max");
    p.pressureDeficit = s.get("supply.pressure_deficit");
    p.physical = s.get("supply.model") != 0.0;
    p.lsQMax = s.get("supply.ls_q_max");
    p.lsHoseVolume = s.get("supply.ls_hose_volume");
    p.lsLineVolume = s.get("supply.ls_line_volume");
    p.lsBeta = s.get("supply.ls_bulk_modulus");
    p.lsThrottleCoeff = s.get("supply.ls_throttle_coeff");
    p.lsPrvGain = s.get("supply.ls_prv_gain");
    p.lsSpoolTau = s.get("supply.ls_spool_tau");
    p.lsSwashGain = s.get("supply.ls_swash_gain");
    p.lsDampingTime = s.get("supply.ls_damping_time");
    return p;
}

}  // namespace ehss::model
