#include "model/PlantProfile.h"

#include <cmath>
#include <numbers>

namespace ehss::model {

namespace {

struct ProfileValue {
    const char* key;
    double nonideal;
};

// MODEL.md section 7. Keys not listed keep their values in both profiles.
constexpr ProfileValue kNonideal[] = {
    {"profile.bulk_modulus_factor", 0.8},       // beta_e 0.8e9 Pa
    {"profile.flow_gain_factor", 0.95},         // kq kx 5 % low
    {"profile.coulomb_friction_factor", 3.0},   // F_c 150 N
    {"profile.spool_time_constant", 4e-3},      // valve spool lag 4 ms
    {"sensor.velocity_from_position", 1.0},     // backward difference ...
    {"sensor.velocity_filter_tau", 2e-3},       // ... and a 2 ms first-order filter
};

}  // namespace

const char* profileName(PlantProfile profile) {
    return profile == PlantProfile::Nonideal ? "nonideal" : "reference";
}

PlantProfile parsePlantProfile(const std::string& text) {
    if (text == "reference") return PlantProfile::Reference;
    if (text == "nonideal") return PlantProfile::Nonideal;
    throw ParameterError("unknown profile '" + text + "'; allowed: reference, nonideal");
}

void applyProfile(ParameterSet& set, PlantProfile profile) {
    const auto& reg = ParameterRegistry::instance();
    for (const auto& v : kNonideal) {
        set.set(v.key, profile == PlantProfile::Nonideal ? v.nonideal : reg.spec(v.key).defaultValue);
    }
}

namespace {
// Plant-side deviations that neither profile sets: both have them at their defaults.
constexpr const char* kOtherDeviations[] = {"profile.valve_deadband",     "profile.valve_hysteresis",
                                            "sensor.position_noise",      "sensor.pressure_noise",
                                            "sensor.position_resolution", "sensor.pressure_resolution",
                                            "load.profile"};
}  // namespace

std::string describeProfile(const ParameterSet& set) {
    const auto& reg = ParameterRegistry::instance();
    bool reference = true, nonideal = true;
    for (const auto& v : kNonideal) {
        const double x = set.get(v.key);
        reference = reference && x == reg.spec(v.key).defaultValue;
        nonideal = nonideal && x == v.nonideal;
    }
    for (const char* key : kOtherDeviations) {
        if (set.get(key) != reg.spec(key).defaultValue) reference = nonideal = false;
    }
    if (reference) return "reference";
    if (nonideal) return "nonideal";
    return "custom";
}

const std::vector<std::string>& profileKeys() {
    static const std::vector<std::string> keys = [] {
        std::vector<std::string> k;
        for (const auto& v : kNonideal) k.emplace_back(v.key);
        for (const char* key : kOtherDeviations) k.emplace_back(key);
        return k;
    }();
    return keys;
}

bool isProfileKey(const std::string& key) {
    for (const auto& k : profileKeys()) {
        if (k == key) return true;
    }
    return false;
}

double LoadProfile::extraForce(double t) const noexcept {
    switch (kind) {
        case 1: return t >= stepTime_s ? amplitude_N : 0.0;
        case 2: return amplitude_N * std::sin(2.0 * std::numbers::pi * frequency_Hz * t);
        default: return 0.0;
    }
}

double FrictionLaw::force(double v, double vs) const noexcept {
    const double r = v / stribeckVelocity_m_s;
    return (coulomb_N + (static_N - coulomb_N) * std::exp(-r * r)) * std::tanh(v / vs) + viscous_N_s_m * v;
}

double FrictionLaw::slope(double v, double vs) const noexcept {
    const double r = v / stribeckVelocity_m_s;
    const double e = std::exp(-r * r);
    const double g = coulomb_N + (static_N - coulomb_N) * e;
    const double dg = (static_N - coulomb_N) * e * (-2.0 * r / stribeckVelocity_m_s);
    const double sech = 1.0 / std::cosh(v / vs);
    return dg * std::tanh(v / vs) + g * sech * sech / vs + viscous_N_s_m;
}

PlantOptions PlantOptions::fromSet(const ParameterSet& s) {
    PlantOptions o;
    o.spoolTimeConstant_s = s.get("profile.spool_time_constant");
    o.load.kind = static_cast<int>(s.get("load.profile"));
    o.load.amplitude_N = s.get("load.amplitude");
    o.load.frequency_Hz = s.get("load.frequency");
    o.load.stepTime_s = s.get("load.step_time");
    return o;
}

PlantParams truePlantParams(const ParameterSet& s) {
    PlantParams p = PlantParams::fromSet(s);
    p.beta *= s.get("profile.bulk_modulus_factor");
    p.kqkx *= s.get("profile.flow_gain_factor");
    p.c = p.kqkx * std::sqrt(2.0 / p.rho);
    p.coulombForce *= s.get("profile.coulomb_friction_factor");
    return p;
}

}  // namespace ehss::model
