#pragma once
// Plant profiles (MODEL.md section 7). The reference plant equals the controller's model; the
// non-ideal profile makes the simulated plant deviate from it the way a rig does, while the
// controller keeps the Table 1 values:
//   plant beta_e = 0.8 * plant.bulk_modulus (0.8e9 Pa), kq kx 5 % low, F_c = 3 * 50 N = 150 N,
//   valve spool as a 4 ms first-order lag (a plant state in HydraulicSystem),
//   velocity signal from the position signal: backward difference + 2 ms first-order filter.
// The deviations live in their own parameters (profile.*, sensor.*, load.*) that only the
// simulated backend reads; controllers and the VSPC read plant.* and valve.* as before.
#include <string>
#include <vector>

#include "model/Parameters.h"
#include "model/PlantParams.h"

namespace ehss::model {

enum class PlantProfile { Reference = 0, Nonideal = 1 };
const char* profileName(PlantProfile profile);
PlantProfile parsePlantProfile(const std::string& text);  // "reference" | "nonideal"; throws

// Sets the profile's parameters (profile.*, sensor.velocity_*) in set; other keys unchanged.
void applyProfile(ParameterSet& set, PlantProfile profile);
// Reference if every profile key has its default, Nonideal if it matches the profile, else
// "custom" (for reports).
std::string describeProfile(const ParameterSet& set);
// The keys describeProfile reads: the profile's own (profile.*, sensor.velocity_*) and the
// other plant-side deviations (valve deadband and hysteresis, sensor noise and resolution,
// load profile). Reports and the GUI name these as one "profile" value.
const std::vector<std::string>& profileKeys();
bool isProfileKey(const std::string& key);

// External load added to plant.load_force (eq 4): 0 constant, 1 step at stepTime, 2 sine.
struct LoadProfile {
    int kind = 0;
    double amplitude_N = 0.0;
    double frequency_Hz = 0.0;
    double stepTime_s = 0.0;
    double extraForce(double t_s) const noexcept;  // N, positive opposing extension
};

// A friction law of the plant other than eq (4)'s F_c tanh(v / v_s) (ehss-virtual-rig
// --friction, issue 20: a plant that is not the model the twin and the fit assume). Stribeck
// plus viscous friction, with the sign smoothed as in eq (4) (v_s = plant.friction_velocity):
//   F_f = (F_C + (F_S - F_C) exp(-(v / v_St)^2)) tanh(v / v_s) + B_f v
// F_S = F_C is Coulomb + viscous friction. B_f adds to plant.viscous_damping (Bc).
struct FrictionLaw {
    bool replacesModel = false;  // false: eq (4)'s F_c tanh(v / v_s)
    double coulomb_N = 0.0;
    double static_N = 0.0;
    double stribeckVelocity_m_s = 0.01;
    double viscous_N_s_m = 0.0;
    double force(double v_m_s, double smoothing_m_s) const noexcept;
    double slope(double v_m_s, double smoothing_m_s) const noexcept;  // dF_f/dv, N s/m
};

// Plant-side options that are not part of the controller's model.
struct PlantOptions {
    double spoolTimeConstant_s = 0.0;  // 0: ideal valve (no spool state)
    LoadProfile load;
    FrictionLaw friction;  // not in the parameter set: set by the simulated backend's owner
    static PlantOptions fromSet(const ParameterSet& set);
};

// The plant the simulated backend integrates: PlantParams::fromSet with the profile factors
// (bulk modulus, flow gain, Coulomb friction) applied. Does not allocate.
PlantParams truePlantParams(const ParameterSet& set);

}  // namespace ehss::model
