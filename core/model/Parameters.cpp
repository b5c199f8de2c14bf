#include "model/Parameters.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "model/JsonFile.h"
#include "model/Number.h"

namespace ehss::model {

namespace {

constexpr double kBar = 1e5;
constexpr double kLitrePerMinute = 1e-3 / 60.0;

// One row of the table: key, unit, default, min, max, display unit, display scale, text.
ParameterSpec row(std::string key, std::string unit, double def, double lo, double hi,
                  std::string displayUnit, double displayScale, std::string text,
                  bool integer = false) {
    ParameterSpec s;
    s.key = std::move(key);
    s.unit = std::move(unit);
    s.defaultValue = def;
    s.min = lo;
    s.max = hi;
    s.displayUnit = displayUnit.empty() ? s.unit : std::move(displayUnit);
    s.displayScale = displayScale;
    s.description = std::move(text);
    s.integer = integer;
    return s;
}

ParameterSpec withChoices(ParameterSpec s, std::vector<std::string> names) {
    s.choices = std::move(names);
    return s;
}

// A parameter read only when a run starts (see ParameterSpec::liveTunable).
ParameterSpec structural(ParameterSpec s) {
    s.liveTunable = false;
    return s;
}

std::vector<ParameterSpec> buildTable() {
    const double bar = 1.0 / kBar;
    const double lpm = 1.0 / kLitrePerMinute;
    return {
        // --- plant (MODEL.md section 1, eqs 1-4)
        row("plant.piston_diameter", "m", 0.040, 0.005, 0.5, "mm", 1e3, "Piston diameter; A1 = pi/4 D^2."),
        row("plant.rod_diameter", "m", 0.030, 0.0, 0.5, "mm", 1e3, "Rod diameter; A2 = pi/4 (D^2 - d^2); must be smaller than the piston."),
        row("plant.stroke", "m", 0.40, 0.01, 5.0, "mm", 1e3, "Cylinder stroke L; end stops at 0 and L."),
        row("plant.dead_volume_1", "m^3", 6e-5, 1e-7, 1e-2, "cm^3", 1e6, "Dead volume of chamber 1 incl. hose, V01 (V1 = V01 + A1 x)."),
        row("plant.dead_volume_2", "m^3", 6e-5, 1e-7, 1e-2, "cm^3", 1e6, "Dead volume of chamber 2 incl. hose, V02 (V2 = V02 + A2 (L - x))."),
        row("plant.bulk_modulus", "Pa", 1e9, 1e7, 3e9, "bar", bar, "Effective bulk modulus beta_e (eq 3: h_i = beta_e / V_i)."),
        row("plant.oil_density", "kg/m^3", 890.0, 600.0, 1200.0, "kg/m^3", 1.0, "Oil density rho (eq 1)."),
        row("plant.mass", "kg", 15.0, 0.1, 1e4, "kg", 1.0, "Equivalent moving mass m (eq 4)."),
        row("plant.viscous_damping", "N*s/m", 800.0, 0.0, 1e6, "N*s/m", 1.0, "Viscous damping coefficient Bc (eq 4)."),
        row("plant.load_force", "N", 1000.0, -1e6, 1e6, "N", 1.0, "External load force F_L, positive opposing extension (eq 4)."),
        row("plant.coulomb_friction", "N", 50.0, 0.0, 1e5, "N", 1.0, "Coulomb friction F_c; F_f = F_c tanh(v / v_s) (eq 4)."),
        row("plant.friction_velocity", "m/s", 5e-3, 1e-5, 1.0, "mm/s", 1e3, "Velocity scale v_s of the smoothed Coulomb friction."),
        row("plant.leakage_internal", "m^3/(s*Pa)", 3e-11, 0.0, 1e-8, "m^3/(s*Pa)", 1.0, "Internal (cross-piston) leakage coefficient Ci (eq 3)."),
        row("plant.leakage_external", "m^3/(s*Pa)", 0.0, 0.0, 1e-8, "m^3/(s*Pa)", 1.0, "External leakage coefficient Ce; Ct = Ci + Ce (eq 3)."),
        row("plant.tank_pressure", "Pa", 0.0, 0.0, 10 * kBar, "bar", bar, "Tank (return) pressure p_t, gauge."),
        row("plant.end_stop_stiffness", "N/m", 1e8, 1e5, 1e10, "N/m", 1.0, "Contact stiffness of the end stops at 0 and L."),
        row("plant.end_stop_damping", "N*s/m", 5e4, 0.0, 1e7, "N*s/m", 1.0, "Contact damping of the end stops (acts only while penetrating)."),
        // --- valve (eqs 1-2)
        row("valve.flow_gain", "m^2/V", 8.8e-7, 1e-9, 1e-4, "m^2/V", 1.0, "Valve flow gain kq*kx (eq 1); Q = kq kx sqrt(2/rho) u sqrt(dp)."),
        row("valve.u_max", "V", 10.0, 0.1, 24.0, "V", 1.0, "Valve input saturation u_max (eqs 9-14)."),
        row("valve.p_eps", "Pa", 1e3, 1.0, 1e5, "bar", bar, "Regularisation pressure of the signed root near dp = 0."),
        row("valve.check_valve", "1", 1.0, 0.0, 1.0, "", 1.0, "Check valve in the pump line (1 = on): no flow back into the pump.", true),
        // --- supplies (MODEL.md section 2)
        row("supply.p_fix", "Pa", 50 * kBar, 1 * kBar, 350 * kBar, "bar", bar, "Relief setting p_fix of the fixed-displacement supply."),
        row("supply.q_fix", "m^3/s", 16 * kLitrePerMinute, 1e-6, 1e-2, "L/min", lpm, "Flow Q_fix of the fixed-displacement pump (fixed and vspc)."),
        row("supply.p_floor", "Pa", 14 * kBar, 0.0, 100 * kBar, "bar", bar, "Lowest supply pressure the VSPC relief valve is commanded to (vspc)."),
        row("supply.p_margin", "Pa", 14 * kBar, 1 * kBar, 100 * kBar, "bar", bar, "Load-sensing spring margin p_m (eqs 13, 15; Remark 1)."),
        row("supply.tau_prv", "s", 0.010, 1e-4, 1.0, "ms", 1e3, "Time constant of the proportional relief valve (vspc)."),
        row("supply.tau_pump", "s", 0.020, 1e-4, 1.0, "ms", 1e3, "Time constant of the load-sensing pump pressure (load_sensing)."),
        row("supply.k_rv", "Pa/V", 5e5, 1e3, 1e7, "bar/V", bar, "PRV gain k_rv: p_Ls = k_rv u_rv (eq 13); 10 V -> 50 bar."),
        row("supply.u_rv_max", "V", 10.0, 0.1, 24.0, "V", 1.0, "PRV command saturation."),
        row("supply.pressure_deficit", "Pa", 0.0, 0.0, 1e7, "bar", bar, "Supply fault: the pump (fixed, vspc, load_sensing; lumped or physical) delivers this much below its commanded pressure (a worn pump, a mis-set relief valve). 0 = healthy."),
        // --- VSPC (eqs 9-15)
        row("vspc.alpha", "1", 0.86, 0.05, 1.0, "", 1.0, "Desired normalised valve opening alpha (eqs 9-14): higher saves energy, leaves less reserve."),
        row("vspc.sigma1", "1", 0.2, 0.0, 2.0, "", 1.0, "Safety factor sigma1 on p1 for extension (eq 12)."),
        row("vspc.sigma2", "1", 0.05, 0.0, 2.0, "", 1.0, "Safety factor sigma2 on p2 for retraction (eq 14)."),
        row("vspc.pipe_friction", "1", 0.04, 0.0, 1.0, "", 1.0, "Pipe friction factor lambda (eq 11)."),
        row("vspc.pipe_length", "m", 2.0, 0.0, 100.0, "m", 1.0, "Pipe length l (eq 11)."),
        row("vspc.pipe_diameter", "m", 0.010, 1e-3, 0.2, "mm", 1e3, "Pipe diameter d (eq 11)."),
        row("vspc.feed_guard", "1", 1.0, 0.0, 1.0, "", 1.0, "Keep p_sd >= (1 + sigma1) p1 whenever the valve feeds chamber 1 (1 = on).", true),
        // --- control
        structural(row("control.sample_time", "s", 1e-3, 1e-4, 1e-2, "ms", 1e3, "Control period Ts (zero-order hold on u and the supply command).")),
        // --- ABSMC (eqs 18-31)
        row("absmc.k1", "1/s", 100.0, 0.0, 1e4, "1/s", 1.0, "Position error gain k1 (x2d = xd' - k1 e1)."),
        row("absmc.k2", "1/s", 200.0, 0.0, 1e4, "1/s", 1.0, "Velocity error gain k2 (eq 24)."),
        row("absmc.k3", "1/s", 135.0, 0.0, 1e4, "1/s", 1.0, "Pressure error gain k3 (eq 29)."),
        row("absmc.delta1", "m/s^2", 0.005, 0.0, 100.0, "m/s^2", 1.0, "Robust gain delta1 on tanh(e2 / eps1) (eq 24)."),
        row("absmc.delta2", "Pa/s", 1.0, 0.0, 1e9, "Pa/s", 1.0, "Robust gain delta2 on tanh(e3 / eps2) (eq 29)."),
        row("absmc.eps1", "m/s", 0.01, 1e-6, 10.0, "mm/s", 1e3, "Boundary-layer width eps1 of tanh(e2 / eps1) (eq 24)."),
        row("absmc.eps2", "Pa", 1e5, 1.0, 1e8, "bar", bar, "Boundary-layer width eps2 of tanh(e3 / eps2) (eq 29)."),
        row("absmc.rho1", "s^2", 1e-3, 1e-9, 1e3, "s^2", 1.0, "Adaptation coefficient rho1: theta1' = -e2 / rho1 (eq 30)."),
        row("absmc.rho2", "m^2", 1e-4, 1e-12, 1e3, "m^2", 1.0, "Adaptation coefficient rho2: theta2' = -e2 x2 / rho2 (eq 30)."),
        row("absmc.theta1_min", "m/s^2", -300.0, -1e5, 1e5, "m/s^2", 1.0, "Projection lower bound of theta1 (F_L/m) (eq 31)."),
        row("absmc.theta1_max", "m/s^2", 300.0, -1e5, 1e5, "m/s^2", 1.0, "Projection upper bound of theta1 (eq 31)."),
        row("absmc.theta2_min", "1/s", 0.0, -1e4, 1e4, "1/s", 1.0, "Projection lower bound of theta2 (Bc/m) (eq 31)."),
        row("absmc.theta2_max", "1/s", 200.0, -1e4, 1e4, "1/s", 1.0, "Projection upper bound of theta2 (eq 31)."),
        row("absmc.theta2_init", "1/s", 30.0, -1e4, 1e4, "1/s", 1.0, "Initial estimate of theta2; theta1(0) comes from the measured state."),
        row("absmc.root_floor", "Pa", 1e4, 1.0, 1e6, "bar", bar, "Floor of the root arguments in f4 (eq 8)."),
        // --- SMC (MODEL.md section 4)
        row("smc.lambda", "1/s", 30.0, 0.0, 1e4, "1/s", 1.0, "Sliding surface s = e + lambda * integral(e)."),
        row("smc.eta", "m/s", 0.02, 0.0, 10.0, "mm/s", 1e3, "Switching gain eta of v_cmd = xd' - lambda e - eta tanh(s / phi)."),
        row("smc.phi", "m", 1e-3, 1e-7, 1.0, "mm", 1e3, "Boundary layer phi of tanh(s / phi)."),
        // --- PID
        row("pid.kp", "V/m", 3000.0, 0.0, 1e7, "V/mm", 1e-3, "Proportional gain on xd - x."),
        row("pid.ki", "V/(m*s)", 2e4, 0.0, 1e9, "V/(mm*s)", 1e-3, "Integral gain (conditional integration anti-windup)."),
        row("pid.kd", "V*s/m", 0.0, 0.0, 1e5, "V*s/mm", 1e-3, "Derivative gain on the measured velocity error."),
        // --- physical load-sensing pump (MODEL.md section 2, paper Fig. 2), supply.model = 1.
        // Defaults reproduce the lumped model's steady state p_s = p_m + k_rv u_rv to within the
        // PRV override Q_th / K_prv = 0.17 bar (PhysicalLoadSensingPump.h).
        structural(withChoices(row("supply.model", "1", 0.0, 0.0, 1.0, "", 1.0, "Load-sensing pump model: 0 = lumped first-order lag (reference), 1 = physical (compensator spool, swash plate, throttle, PRV, outlet hose).", true),
                    {"lumped", "physical"})),
        row("supply.ls_q_max", "m^3/s", 25 * kLitrePerMinute, 1e-6, 1e-2, "L/min", lpm, "Physical LS pump: flow at full swash angle (displacement x shaft speed)."),
        row("supply.ls_hose_volume", "m^3", 2e-4, 1e-7, 1e-2, "cm^3", 1e6, "Physical LS pump: pump-outlet hose volume V_h; its pressure is p_s at the valve's P port."),
        row("supply.ls_line_volume", "m^3", 5e-5, 1e-8, 1e-2, "cm^3", 1e6, "Physical LS pump: LS line volume between the throttle and the PRV."),
        row("supply.ls_bulk_modulus", "Pa", 1e9, 1e7, 3e9, "bar", bar, "Physical LS pump: bulk modulus of the oil in the outlet hose and the LS line."),
        row("supply.ls_throttle_coeff", "m^3/(s*Pa^0.5)", 2.8e-9, 1e-12, 1e-6, "m^3/(s*Pa^0.5)", 1.0, "Physical LS pump: throttle from pump outlet to LS line, Q_th = C_th r(p_s - p_LS) (0.2 L/min at 14 bar)."),
        row("supply.ls_prv_gain", "m^3/(s*Pa)", 2e-10, 1e-14, 1e-6, "m^3/(s*Pa)", 1.0, "Physical LS pump: PRV flow per pressure above its setting k_rv u_rv (eq 13), Q_prv = K_prv (p_LS - k_rv u_rv)+."),
        row("supply.ls_spool_tau", "s", 5e-4, 1e-5, 1.0, "ms", 1e3, "Physical LS pump: compensator spool time constant (spool follows p_s - p_LS - p_m)."),
        row("supply.ls_swash_gain", "1/(Pa*s)", 1.44e-5, 1e-12, 1e-3, "1/(Pa*s)", 1.0, "Physical LS pump: swash-plate rate per compensator error, eps' = -K_sw (y + tau_d y')."),
        row("supply.ls_damping_time", "s", 0.01, 0.0, 10.0, "ms", 1e3, "Physical LS pump: lead time tau_d of the compensator's damping orifice."),
        // --- realistic plant profile (MODEL.md section 7): the plant deviates from the
        // controller's model (plant.*, valve.*), which keeps the Table 1 values.
        row("profile.bulk_modulus_factor", "1", 1.0, 0.1, 10.0, "", 1.0, "Plant bulk modulus / plant.bulk_modulus (non-ideal 0.8: 0.8e9 Pa); the controller keeps plant.bulk_modulus."),
        row("profile.flow_gain_factor", "1", 1.0, 0.1, 10.0, "", 1.0, "Plant valve flow gain / valve.flow_gain (non-ideal 0.95: kq kx 5 % low)."),
        row("profile.coulomb_friction_factor", "1", 1.0, 0.0, 100.0, "", 1.0, "Plant Coulomb friction / plant.coulomb_friction (non-ideal 3: F_c = 150 N)."),
        structural(row("profile.spool_time_constant", "s", 0.0, 0.0, 0.1, "ms", 1e3, "Valve spool first-order lag in the plant (0 = ideal valve; non-ideal 4 ms); a plant state.")),
        row("profile.valve_deadband", "V", 0.0, 0.0, 5.0, "V", 1.0, "Valve deadband: |u| below it opens nothing; above, the opening is u - sgn(u) db."),
        row("profile.valve_hysteresis", "V", 0.0, 0.0, 5.0, "V", 1.0, "Valve hysteresis: width of the play between command and spool (backlash operator)."),
        row("sensor.velocity_from_position", "1", 0.0, 0.0, 1.0, "", 1.0, "Velocity signal from the position signal by backward difference and a first-order filter (1, non-ideal) instead of an exact sensor (0).", true),
        row("sensor.velocity_filter_tau", "s", 2e-3, 1e-5, 1.0, "ms", 1e3, "Time constant of the first-order velocity filter (non-ideal 2 ms)."),
        row("sensor.position_noise", "m", 0.0, 0.0, 1e-2, "mm", 1e3, "Standard deviation of Gaussian noise on the position signal (seeded)."),
        row("sensor.pressure_noise", "Pa", 0.0, 0.0, 1e6, "bar", bar, "Standard deviation of Gaussian noise on each pressure signal p1, p2, p_s (independent seeded streams)."),
        row("sensor.position_resolution", "m", 0.0, 0.0, 1e-2, "mm", 1e3, "ADC quantisation step of the position signal (0 = none)."),
        row("sensor.pressure_resolution", "Pa", 0.0, 0.0, 1e6, "bar", bar, "ADC quantisation step of the pressure signals (0 = none)."),
        structural(row("sensor.noise_seed", "1", 1.0, 0.0, 2147483647.0, "", 1.0, "Seed of the sensor noise; each sensor draws from its own stream.", true)),
        row("load.profile", "1", 0.0, 0.0, 2.0, "", 1.0, "Load-force profile added to plant.load_force in the plant: 0 = constant, 1 = step, 2 = sine.", true),
        row("load.amplitude", "N", 0.0, -1e6, 1e6, "N", 1.0, "Load profile amplitude (step height or sine amplitude), positive opposing extension (eq 4)."),
        row("load.frequency", "Hz", 1.0, 0.0, 1e3, "Hz", 1.0, "Frequency of the sinusoidal load profile."),
        row("load.step_time", "s", 5.0, 0.0, 86400.0, "s", 1.0, "Time of the load step."),
        // --- safety of hardware runs (rig::SafetySupervisor, ExperimentRunner's approach), read
        // when a run starts.
        structural(row("safety.approach_speed", "m/s", 0.05, 1e-3, 1.0, "mm/s", 1e3, "Approach before the experiment clock starts: peak speed of the quintic move from the rest position to x_d(0).")),
        structural(row("safety.approach_accel", "m/s^2", 0.5, 0.01, 10.0, "mm/s^2", 1e3, "Approach: peak acceleration of the move to x_d(0).")),
        structural(row("safety.approach_tolerance", "m", 1e-3, 1e-5, 0.05, "mm", 1e3, "Approach: a rest position closer than this to x_d(0) starts the experiment at once.")),
        structural(row("safety.approach_settle", "s", 0.3, 0.0, 10.0, "s", 1.0, "Approach: time held at x_d(0) after the move, before the experiment clock starts.")),
        structural(row("safety.hold_ramp", "s", 0.1, 1e-3, 5.0, "ms", 1e3, "Pause on hardware: the experiment clock slows to a stop over this time (and speeds up again on resume), so the reference stops on its own path.")),
        structural(row("safety.following_error_max", "m", 0.02, 1e-4, 1.0, "mm", 1e3, "Following-error interlock: |x - x_d| above this for longer than safety.following_error_time trips (not during the approach).")),
        structural(row("safety.following_error_time", "s", 0.1, 1e-3, 10.0, "ms", 1e3, "Following-error interlock: how long |x - x_d| may stay above safety.following_error_max.")),
        structural(row("safety.overload_fraction", "1", 0.25, 0.01, 1.0, "", 1.0, "Loop-overload interlock: fraction of the control ticks in safety.overload_window that may be skipped (late loop or slow rig) before it trips.")),
        structural(row("safety.overload_window", "s", 1.0, 0.05, 60.0, "s", 1.0, "Loop-overload interlock: the sliding window over which skipped ticks are counted.")),
    };
}

bool isIntegral(double v) { return std::floor(v) == v; }

}  // namespace

std::string formatValue(double value) {
    if (std::isnan(value)) return "NaN";
    if (std::isinf(value)) return value > 0 ? "Inf" : "-Inf";
    std::ostringstream os;
    os.precision(6);
    os << value;
    return os.str();
}

std::string ParameterSpec::unitSuffix() const { return unit == "1" ? std::string() : " " + unit; }

std::string ParameterSpec::rangeText() const {
    // A dimensionless value has no unit to print (never "[0.05, 1] 1").
    std::string t = "[" + formatValue(min) + ", " + formatValue(max) + "]" + unitSuffix();
    if (!choices.empty()) t += " (" + choicesText() + ")";
    return t;
}

int ParameterSpec::choiceIndex(std::string_view name) const {
    for (std::size_t i = 0; i < choices.size(); ++i) {
        if (choices[i] == name) return static_cast<int>(i);
    }
    return -1;
}

std::string ParameterSpec::choicesText() const {
    std::string t;
    for (std::size_t i = 0; i < choices.size(); ++i) {
        if (i) t += ", ";
        t += std::to_string(i) + " = " + choices[i];
    }
    return t;
}

ParameterRegistry::ParameterRegistry() : specs_(buildTable()) {}

const ParameterRegistry& ParameterRegistry::instance() {
    static const ParameterRegistry registry;
    return registry;
}

std::optional<std::size_t> ParameterRegistry::find(std::string_view key) const {
    for (std::size_t i = 0; i < specs_.size(); ++i) {
        if (specs_[i].key == key) return i;
    }
    return std::nullopt;
}

std::size_t ParameterRegistry::indexOf(std::string_view key) const {
    if (auto i = find(key)) return *i;
    // Suggest a key that shares the part after the dot, or the same group.
    std::string hint;
    const auto dot = key.find('.');
    const std::string_view tail = dot == std::string_view::npos ? key : key.substr(dot + 1);
    for (const auto& s : specs_) {
        if (s.key.substr(s.key.find('.') + 1) == tail) {
            hint = " (did you mean '" + s.key + "'?)";
            break;
        }
    }
    throw ParameterError("unknown parameter '" + quoteCapped(key) + "'" + hint +
                         "; 'ehss-cli list' prints every parameter");
}

ParameterSet::ParameterSet() {
    const auto& specs = ParameterRegistry::instance().specs();
    values_.reserve(specs.size());
    for (const auto& s : specs) values_.push_back(s.defaultValue);
}

double ParameterSet::get(std::string_view key) const {
    return values_[ParameterRegistry::instance().indexOf(key)];
}

void ParameterSet::set(std::string_view key, double value) {
    const auto& reg = ParameterRegistry::instance();
    const std::size_t i = reg.indexOf(key);
    const ParameterSpec& s = reg.specs()[i];
    const char* problem = nullptr;
    if (!std::isfinite(value)) problem = " is not a finite number; allowed range ";
    else if (value < s.min || value > s.max) problem = " is out of range; allowed range ";
    else if (s.integer && !isIntegral(value)) problem = " must be a whole number in ";
    if (problem) {
        throw ParameterError("parameter '" + s.key + "' = " + formatValue(value) + s.unitSuffix() + problem +
                             s.rangeText());
    }
    values_[i] = value;
}

void ParameterSet::assign(std::string_view assignment) {
    const auto eq = assignment.find('=');
    if (eq == std::string_view::npos || eq == 0) {
        throw ParameterError("expected KEY=VALUE, got '" + quoteCapped(assignment) + "'");
    }
    const std::string key(assignment.substr(0, eq));
    const std::string text(assignment.substr(eq + 1));
    const auto& s = ParameterRegistry::instance().spec(key);
    double value = 0.0;
    const NumberStatus st = toNumber(text, value);
    if (st != NumberStatus::Ok) {
        if (const int c = s.choiceIndex(text); c >= 0) {
            set(key, c);
            return;
        }
        // "1e999" and "inf" are numbers, just not finite doubles: out of range, like 2 for alpha.
        throw ParameterError("parameter '" + key + "' = '" + quoteCapped(text) + "' " +
                             (st == NumberStatus::OutOfRange ? std::string("is out of range")
                                                             : std::string("is not a number") +
                                                                   (s.choices.empty() ? "" : " or a choice name")) +
                             "; expected " + (s.unit == "1" ? std::string("a number") : s.unit) + " in " +
                             s.rangeText());
    }
    set(key, value);
}

void ParameterSet::validate() const {
    auto need = [&](bool ok, const std::string& what) {
        if (!ok) throw ParameterError(what);
    };
    const double D = get("plant.piston_diameter");
    const double d = get("plant.rod_diameter");
    need(d < D, "parameter 'plant.rod_diameter' = " + formatValue(d) +
                    " m must be smaller than 'plant.piston_diameter' = " + formatValue(D) + " m");
    for (const char* name : {"theta1", "theta2"}) {
        const std::string lo = std::string("absmc.") + name + "_min";
        const std::string hi = std::string("absmc.") + name + "_max";
        need(get(lo) < get(hi), "parameter '" + lo + "' = " + formatValue(get(lo)) +
                                    " must be smaller than '" + hi + "' = " + formatValue(get(hi)));
    }
    const double t2 = get("absmc.theta2_init");
    need(t2 >= get("absmc.theta2_min") && t2 <= get("absmc.theta2_max"),
         "parameter 'absmc.theta2_init' = " + formatValue(t2) + " 1/s must lie within [absmc.theta2_min, absmc.theta2_max] = [" +
             formatValue(get("absmc.theta2_min")) + ", " + formatValue(get("absmc.theta2_max")) + "] 1/s");
    const double pLsMax = get("supply.k_rv") * get("supply.u_rv_max");
    need(pLsMax > 0.0, "supply.k_rv * supply.u_rv_max must be positive");
}

std::vector<std::string> ParameterSet::changedKeys() const {
    std::vector<std::string> keys;
    const auto& specs = ParameterRegistry::instance().specs();
    for (std::size_t i = 0; i < specs.size(); ++i) {
        if (values_[i] != specs[i].defaultValue) keys.push_back(specs[i].key);
    }
    return keys;
}

nlohmann::json ParameterSet::toJson() const {
    nlohmann::json j = nlohmann::json::object();
    const auto& specs = ParameterRegistry::instance().specs();
    for (std::size_t i = 0; i < specs.size(); ++i) j[specs[i].key] = values_[i];
    return j;
}

namespace {
// Parameter keys are "group.name": {"plant": {"mass": 15}} nests two levels. Deeper nesting is
// refused before it is walked, so no file can exhaust the stack here.
constexpr int kMaxParameterNesting = 4;

void flatten(const nlohmann::json& j, const std::string& prefix, int depth,
             std::vector<std::pair<std::string, const nlohmann::json*>>& out,
             const std::string& sourceName) {
    if (depth > kMaxParameterNesting) {
        throw ParameterError(sourceName + ": parameter object '" + quoteCapped(prefix) + "' is nested " +
                             std::to_string(depth) + " levels deep; at most " +
                             std::to_string(kMaxParameterNesting) + " are allowed (keys are group.name)");
    }
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
        if (it->is_object()) {
            flatten(*it, key, depth + 1, out, sourceName);
        } else {
            out.emplace_back(key, &*it);
        }
    }
}
}  // namespace

void ParameterSet::mergeJson(const nlohmann::json& json, const std::string& sourceName) {
    if (!json.is_object()) {
        throw ParameterError(sourceName + ": expected a JSON object of parameters, got " +
                             std::string(json.type_name()));
    }
    std::vector<std::pair<std::string, const nlohmann::json*>> entries;
    flatten(json, "", 1, entries, sourceName);
    ParameterSet next = *this;  // all-or-nothing
    for (const auto& [key, value] : entries) {
        const auto& reg = ParameterRegistry::instance();
        if (!reg.find(key)) {
            try {
                reg.indexOf(key);
            } catch (const ParameterError& e) {
                throw ParameterError(sourceName + ": " + e.what());
            }
        }
        const auto& s = reg.spec(key);
        double v = 0.0;
        if (value->is_number()) {
            v = value->get<double>();
        } else if (value->is_boolean() && s.integer) {
            v = value->get<bool>() ? 1.0 : 0.0;
        } else if (value->is_string() && s.choiceIndex(value->get<std::string>()) >= 0) {
            v = s.choiceIndex(value->get<std::string>());
        } else {
            throw ParameterError(sourceName + ": parameter '" + key + "' must be a number in " +
                                 s.unit + ", got " + std::string(value->type_name()) + " " +
                                 quoteJson(*value) + "; allowed range " + s.rangeText());
        }
        try {
            next.set(key, v);
        } catch (const ParameterError& e) {
            throw ParameterError(sourceName + ": " + e.what());
        }
    }
    try {
        next.validate();
    } catch (const ParameterError& e) {
        throw ParameterError(sourceName + ": " + e.what());
    }
    *this = std::move(next);
}

void ParameterSet::loadFile(const std::string& path) {
    nlohmann::json j;
    try {
        j = readJsonFile(path, "parameter file");
    } catch (const JsonError& e) {
        throw ParameterError(e.what());
    }
    mergeJson(j, path);
}

void ParameterSet::saveFile(const std::string& path) const {
    std::ofstream out(path);
    if (!out) throw ParameterError(path + ": cannot open parameter file for writing");
    out << toJson().dump(2) << '\n';
    if (!out) throw ParameterError(path + ": write failed");
}

}  // namespace ehss::model
