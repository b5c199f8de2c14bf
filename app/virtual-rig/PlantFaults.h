#pragma once
// Plant faults of ehss-virtual-rig (issue 12): what a fault-detection method must find, as
// opposed to the communication faults (drop, latency, freeze, disconnect) of VirtualRig.h.
//
//   leakage:N            internal leakage plant.leakage_internal x N (worn piston seal)
//   flow_gain:F          valve flow gain valve.flow_gain x F (worn spool)
//   supply_deficit:DP    supply DP pascal below what the pump should give: supply.pressure_deficit
//                        (a pump losing margin, a mis-set relief valve)
//   load:DF              load step: plant.load_force + DF newton
//   offset:SIGNAL:V      transmitter offset on x, p1, p2 or ps (SI: m, Pa)
//   gain:SIGNAL:F        transmitter gain error on x, p1, p2 or ps
//
// The first four change the plant's parameters (relative to the rig's configured set, so a
// later fault of the same kind replaces an earlier one: leakage:1 heals); the transmitter
// errors act on the measurement the rig encodes, y' = F y + V, after the sensor model, and
// leave the plant alone (the velocity register is its own signal and is not affected).
#include <array>
#include <string>

#include "model/Parameters.h"
#include "rig/RegisterMap.h"

namespace ehss::vrig {

struct PlantFault {
    rig::PlantFaultKind kind = rig::PlantFaultKind::None;
    int signal = 0;      // offset, gain: 0 x, 1 p1, 2 p2, 3 ps
    double value = 0.0;  // factor, Pa, N or the signal's SI unit
    double at_s = 0.0;   // start, from the first enable of the rig (command line only)
};

const char* plantFaultKindName(rig::PlantFaultKind kind);

// Parses "KIND:VALUE@T_S" (or "KIND:SIGNAL:VALUE@T_S"); throws std::invalid_argument naming
// the option, the value, its unit and the allowed range, or listing the allowed kinds/signals.
// map: the rig's register map (an offset must stay within the signal's sensor range).
PlantFault parsePlantFault(const std::string& text, const rig::RegisterMap& map);

// "" when the fault's value is in its allowed range (see parsePlantFault), else the message.
std::string plantFaultProblem(const PlantFault& fault, const rig::RegisterMap& map);

// "leakage x20", "offset p1 +200000 Pa", "load +2000 N" (for the rig's log line).
std::string describePlantFault(const PlantFault& fault);

// The faults in effect.
struct ActivePlantFaults {
    double leakageFactor = 1.0;
    double flowGainFactor = 1.0;
    double supplyDeficit_Pa = 0.0;
    double loadStep_N = 0.0;
    std::array<double, rig::kPlantFaultSignalCount> offset{0.0, 0.0, 0.0, 0.0};
    std::array<double, rig::kPlantFaultSignalCount> gain{1.0, 1.0, 1.0, 1.0};

    void apply(const PlantFault& fault);
    bool changesPlant(const PlantFault& fault) const;  // leakage, flow_gain, supply_deficit, load
    // The rig's configured parameters with the plant faults in effect; throws
    // model::ParameterError when a faulted parameter leaves its range (e.g. leakage x1000 of
    // a leaky plant).
    model::ParameterSet plantParams(const model::ParameterSet& base) const;
    // A transmitter reading after the faults: gain * y + offset (signal 0 x .. 3 ps).
    double measured(int signal, double y) const { return gain[signal] * y + offset[signal]; }
};

}  // namespace ehss::vrig
