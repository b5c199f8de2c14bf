#pragma once
// One control tick of one lane, as handed to metrics, recorders and the GUI ring.
// Plain data: trivially copyable, no allocation.
#include <cstdint>

namespace ehss::experiment {

struct Sample {
    std::uint64_t tick = 0;
    std::int32_t lane = 0;       // index into the runner's lanes (one per supply)
    std::int32_t supply = 0;     // model::SupplyKind as int
    double t_s = 0.0;
    double xd_m = 0.0, xdDot_m_s = 0.0;
    double x_m = 0.0, v_m_s = 0.0;
    double p1_Pa = 0.0, p2_Pa = 0.0, ps_Pa = 0.0;
    double psd_Pa = 0.0;         // VSPC desired pressure p_sd
    double psCmd_Pa = 0.0;       // what the supply is told to hold
    double u_V = 0.0;            // valve command computed at this tick
    double urv_V = 0.0;          // PRV command
    double pumpFlow_m3_s = 0.0;  // exact (simulated) or estimated (hardware)
    double margin_Pa = 0.0;      // ps - p1 (valve feeding chamber 1) or ps - p2
    // Energy ledger so far (J); exact for a simulated backend.
    double supply_J = 0.0, useful_J = 0.0, metering_J = 0.0, relief_J = 0.0;
    double leakage_J = 0.0, friction_J = 0.0, stored_J = 0.0;
    double pilot_J = 0.0;        // throttle / pilot-line loss (physical load-sensing pump)
    double theta1 = 0.0, theta2 = 0.0;
    std::uint32_t flags = 0;     // kSampleSaturated, ...
    // The shadow twin's residuals r = measured - twin (rig/ShadowTwin.h) of a run with a twin;
    // valid when flags has kSampleTwin (0 otherwise).
    double rx_m = 0.0, rv_m_s = 0.0, rp1_Pa = 0.0, rp2_Pa = 0.0, rps_Pa = 0.0;
};

inline constexpr std::uint32_t kSampleSaturated = 1u << 0;
inline constexpr std::uint32_t kSampleParamsApplied = 1u << 1;
// Run phases other than the experiment (hardware runs). Such samples are recorded and drawn
// but not counted in the experiment's metrics or energies.
//   approach: before the experiment clock starts (t_s < 0), the actuator moves from where it
//             rests to x_d(0) on a limited-speed trajectory (xd_m is that trajectory);
//   hold:     paused on hardware, the loop keeps running and holds the reference frozen
//             (t_s is the experiment time at which it was paused);
//   tripped:  the safety supervisor forces the safe output (u_V, urv_V are what was written).
inline constexpr std::uint32_t kSampleApproach = 1u << 2;
inline constexpr std::uint32_t kSampleHold = 1u << 3;
inline constexpr std::uint32_t kSampleTripped = 1u << 4;
// The command written differs from the controller's (vetoed by the supervisor).
inline constexpr std::uint32_t kSampleVetoed = 1u << 5;
// The shadow twin predicted this tick: the residuals are valid.
inline constexpr std::uint32_t kSampleTwin = 1u << 6;
inline constexpr std::uint32_t kSampleNotExperiment = kSampleApproach | kSampleHold;

class SampleSink {
public:
    virtual ~SampleSink() = default;
    // Called on the loop thread; must not block.
    virtual void onSample(const Sample& s) noexcept = 0;
    // A parameter snapshot took effect at this tick (version counts snapshots).
    virtual void onParametersApplied(std::uint64_t /*tick*/, double /*t_s*/,
                                     std::uint64_t /*version*/) noexcept {}
};

}  // namespace ehss::experiment
