#pragma once
// The plain signal structs that cross the backend boundary: what the sensors report and
// what the actuators are told. Shared by controllers, backends and the runner.
#include <cstdint>

namespace ehss::model {

// Measured signals at one control tick (the controller never sees the plant state).
struct Measurement {
    double t_s = 0.0;
    double position_m = 0.0;
    double velocity_m_s = 0.0;
    double p1_Pa = 0.0;
    double p2_Pa = 0.0;
    double ps_Pa = 0.0;
    // The device's raw status word with this reading (a rig whose register map has one; 0
    // otherwise): what a device-fault trip names, bit by bit.
    std::uint16_t deviceStatus = 0;
};

// Commands held until the next tick.
struct ActuatorCommands {
    double valve_V = 0.0;  // PDV input u_d
    double prv_V = 0.0;    // PRV input u_rv
    bool enable = true;    // hardware enable; a disabled rig centres its valve
};

}  // namespace ehss::model
