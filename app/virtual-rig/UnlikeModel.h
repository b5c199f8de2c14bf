#pragma once
// What makes ehss-virtual-rig unlike the model the console's twin and fit assume (issue 20):
// the rig's plant is the simulated backend, i.e. the nominal model itself, unless it is told
// otherwise. Options that act in the plant (a spool lag, a friction law) are set on the
// simulated backend; these act on the rig's transmitters and on its command path:
//
//   transmitter noise and ADC quantisation, per sensor (x, p1, p2, ps): after the plant and
//   after a transmitter fault (PlantFaults.h), before the register encoding,
//       y_noisy = y + sigma n,  n ~ N(0, 1) seeded (model::NoiseStream, one stream per sensor),
//       y_adc   = q round(y_noisy / q)   (q = 0: no quantisation beyond the register's LSB);
//   a command delay: a command the rig receives at t acts on the plant at t + D exactly (the
//   plant is integrated up to that instant, so D may be a fraction of the 1 ms step).
#include <array>
#include <cstdint>
#include <deque>
#include <string>

#include "model/PlantProfile.h"
#include "model/SensorModel.h"
#include "model/Signals.h"

namespace ehss::vrig {

inline constexpr int kTransmitterCount = 4;  // x, p1, p2, ps (as PlantFault::signal)

struct TransmitterDeviations {
    std::array<double, kTransmitterCount> noise{};  // standard deviation, SI (m, Pa)
    std::array<double, kTransmitterCount> step{};   // quantisation step, SI; 0: none
    bool any() const;
};

class Transmitters {
public:
    void configure(const TransmitterDeviations& d, std::uint32_t seed) noexcept;
    // The reading of sensor `signal` (0 x .. 3 ps) for the value y. Does not allocate.
    double read(int signal, double y) noexcept;

private:
    TransmitterDeviations d_;
    std::array<model::NoiseStream, kTransmitterCount> streams_{};
};

// Commands waiting for their instant (due time in the rig's simulation time).
class CommandDelay {
public:
    explicit CommandDelay(double delay_s = 0.0) : delay_s_(delay_s) {}
    double delay_s() const { return delay_s_; }
    // A command received at t_s; a repeat of the last one queued adds nothing.
    void push(double t_s, const model::ActuatorCommands& cmd);
    bool empty() const { return queue_.empty(); }
    double nextDue_s() const { return queue_.front().due_s; }
    model::ActuatorCommands pop();
    void clear() { queue_.clear(); }

private:
    struct Pending {
        double due_s;
        model::ActuatorCommands cmd;
    };
    double delay_s_;
    std::deque<Pending> queue_;
};

// "model", "coulomb-viscous" or "stribeck" with the coefficients given (SI, each already in
// its option's range); throws std::invalid_argument for an unknown law or a static friction
// below the Coulomb friction.
model::FrictionLaw makeFrictionLaw(const std::string& kind, double coulomb_N, double static_N,
                                   double stribeckVelocity_m_s, double viscous_N_s_m);
// "stribeck: F_C 60 N, F_S 200 N, v_St 10 mm/s, B_f 300 N s/m" (the rig's start line).
std::string describeFrictionLaw(const model::FrictionLaw& law);

}  // namespace ehss::vrig
