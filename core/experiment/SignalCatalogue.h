#pragma once
// The signals of a run, declared once: every channel of experiment::Sample with its name as
// recordings spell it, its SI unit, a one-line description, whether it belongs to the run
// (one value per tick, common to all lanes) or to each lane, where it carries a meaningful
// value, and how to read it from a sample and write it back (replay). Recording columns
// (io::recordingColumns), the CSV and MAT writers, replay, the charts' channels and the GUI's
// exports are all derived from this table; a signal added here appears in all of them.
//
// Derived signals (the tracking error e = x - x_d of MODEL.md section 6, the twin's traces
// x - r_x, ...) are computed from a sample, never recorded, and have no setter.
//
// The shadow twin's residuals (availability TwinOnly) are recorded only by runs with a twin
// (RecordingInfo::twin; header "twin": true): after a lane's other signals, in that order.
// Recordings without a twin, and those of earlier versions, have none of their columns.
//
// A constexpr table: looking a signal up, reading or writing one allocates nothing and can
// run on the 1 kHz path.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "experiment/Sample.h"

namespace ehss::experiment {

enum class SignalScope : std::uint8_t {
    Run,   // one value per tick, the same for every lane (t_s, x_d, x_d'): recorded once
    Lane,  // one value per lane and tick: recorded as "<supply>.<name>"
};

// Where a signal carries a meaningful value.
enum class SignalAvailability : std::uint8_t {
    Every,                // every lane of every backend (measured, commanded or computed)
    EstimatedOnHardware,  // exact on a simulated lane, estimated from eq (1) on a hardware lane
    SimulatedOnly,        // the exact energy ledger: 0 on a hardware lane
    PhysicalPumpOnly,     // the physical load-sensing pump (supply.model = 1) of a simulated lane
    TwinOnly,             // a lane with a shadow twin (run --twin): recorded only by such runs
};

enum class LaneKind : std::uint8_t { Simulated, Hardware };

// Identifies a signal: its index in kSignals (checked below).
enum class SignalId : std::uint8_t {
    Time,
    Reference,
    ReferenceVelocity,
    Position,
    Velocity,
    P1,
    P2,
    Ps,
    Psd,
    PsCmd,
    Valve,
    Prv,
    PumpFlow,
    Margin,
    SupplyEnergy,
    UsefulEnergy,
    MeteringEnergy,
    ReliefEnergy,
    LeakageEnergy,
    FrictionEnergy,
    PilotEnergy,
    StoredEnergy,
    Theta1,
    Theta2,
    Flags,
    ResidualPosition,
    ResidualVelocity,
    ResidualP1,
    ResidualP2,
    ResidualPs,
    TrackingError,
    TwinPosition,
    TwinP1,
    TwinP2,
    TwinPs,
};

struct SignalDef {
    SignalId id;
    std::string_view name;  // as in recordings ("x_m"); per-lane columns get "<supply>." prepended
    std::string_view unit;  // SI
    std::string_view description;
    SignalScope scope;
    SignalAvailability availability;
    bool recorded;  // a column of recordings and exports (false: derived)
    double (*get)(const Sample&) noexcept;
    void (*set)(Sample&, double) noexcept;  // nullptr for a derived signal
};

namespace detail {
// A flags value that is no 32-bit pattern (NaN, negative, too large, from a damaged file) reads
// back as no flag set: an experiment row.
constexpr std::uint32_t flagsFromDouble(double v) noexcept {
    return v >= 0.0 && v <= 4294967295.0 ? static_cast<std::uint32_t>(v) : 0u;
}
}  // namespace detail

#define EHSS_SIGNAL_FIELD(field)                                \
    [](const Sample& s) noexcept -> double { return s.field; }, \
        [](Sample& s, double v) noexcept { s.field = v; }

inline constexpr std::array<SignalDef, 35> kSignals{{
    {SignalId::Time, "t_s", "s", "experiment time (negative during the approach to x_d(0))",
     SignalScope::Run, SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(t_s)},
    {SignalId::Reference, "xd_m", "m", "reference position x_d", SignalScope::Run,
     SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(xd_m)},
    {SignalId::ReferenceVelocity, "xd_dot_m_s", "m/s", "reference velocity x_d'", SignalScope::Run,
     SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(xdDot_m_s)},
    {SignalId::Position, "x_m", "m", "actuator position x", SignalScope::Lane,
     SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(x_m)},
    {SignalId::Velocity, "v_m_s", "m/s", "actuator velocity v", SignalScope::Lane,
     SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(v_m_s)},
    {SignalId::P1, "p1_Pa", "Pa", "chamber 1 pressure p1", SignalScope::Lane,
     SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(p1_Pa)},
    {SignalId::P2, "p2_Pa", "Pa", "chamber 2 pressure p2", SignalScope::Lane,
     SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(p2_Pa)},
    {SignalId::Ps, "ps_Pa", "Pa", "supply pressure ps", SignalScope::Lane,
     SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(ps_Pa)},
    {SignalId::Psd, "psd_Pa", "Pa", "VSPC desired supply pressure p_sd", SignalScope::Lane,
     SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(psd_Pa)},
    {SignalId::PsCmd, "ps_cmd_Pa", "Pa", "pressure the supply is told to hold", SignalScope::Lane,
     SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(psCmd_Pa)},
    {SignalId::Valve, "u_V", "V", "servo valve command u_d as written", SignalScope::Lane,
     SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(u_V)},
    {SignalId::Prv, "u_rv_V", "V", "relief valve command u_rv as written", SignalScope::Lane,
     SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(urv_V)},
    {SignalId::PumpFlow, "pump_flow_m3_s", "m^3/s", "pump delivery Q_pump", SignalScope::Lane,
     SignalAvailability::EstimatedOnHardware, true, EHSS_SIGNAL_FIELD(pumpFlow_m3_s)},
    {SignalId::Margin, "margin_Pa", "Pa", "pressure margin ps - p1 (u >= 0) or ps - p2 (u < 0)",
     SignalScope::Lane, SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(margin_Pa)},
    {SignalId::SupplyEnergy, "supply_J", "J", "energy delivered by the supply so far",
     SignalScope::Lane, SignalAvailability::EstimatedOnHardware, true, EHSS_SIGNAL_FIELD(supply_J)},
    {SignalId::UsefulEnergy, "useful_J", "J", "work done on the load so far", SignalScope::Lane,
     SignalAvailability::SimulatedOnly, true, EHSS_SIGNAL_FIELD(useful_J)},
    {SignalId::MeteringEnergy, "metering_J", "J", "servo valve metering loss so far",
     SignalScope::Lane, SignalAvailability::SimulatedOnly, true, EHSS_SIGNAL_FIELD(metering_J)},
    {SignalId::ReliefEnergy, "relief_J", "J", "relief valve loss so far", SignalScope::Lane,
     SignalAvailability::SimulatedOnly, true, EHSS_SIGNAL_FIELD(relief_J)},
    {SignalId::LeakageEnergy, "leakage_J", "J", "leakage loss so far", SignalScope::Lane,
     SignalAvailability::SimulatedOnly, true, EHSS_SIGNAL_FIELD(leakage_J)},
    {SignalId::FrictionEnergy, "friction_J", "J", "friction loss so far", SignalScope::Lane,
     SignalAvailability::SimulatedOnly, true, EHSS_SIGNAL_FIELD(friction_J)},
    {SignalId::PilotEnergy, "pilot_J", "J",
     "throttle and pilot-line loss of the physical load-sensing pump so far", SignalScope::Lane,
     SignalAvailability::PhysicalPumpOnly, true, EHSS_SIGNAL_FIELD(pilot_J)},
    {SignalId::StoredEnergy, "stored_J", "J",
     "energy stored (compression, kinetic, end-stop spring)", SignalScope::Lane,
     SignalAvailability::SimulatedOnly, true, EHSS_SIGNAL_FIELD(stored_J)},
    {SignalId::Theta1, "theta1_m_s2", "m/s^2",
     "controller estimate theta1 (NaN for controllers without one)", SignalScope::Lane,
     SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(theta1)},
    {SignalId::Theta2, "theta2_1_s", "1/s",
     "controller estimate theta2 (NaN for controllers without one)", SignalScope::Lane,
     SignalAvailability::Every, true, EHSS_SIGNAL_FIELD(theta2)},
    {SignalId::Flags, "flags", "1",
     "sample flags (saturated, parameters applied, approach, hold, tripped, vetoed)",
     SignalScope::Lane, SignalAvailability::Every, true,
     [](const Sample& s) noexcept -> double { return static_cast<double>(s.flags); },
     [](Sample& s, double v) noexcept { s.flags = detail::flagsFromDouble(v); }},
    {SignalId::ResidualPosition, "r_x_m", "m", "shadow twin residual of x (measured - twin)",
     SignalScope::Lane, SignalAvailability::TwinOnly, true, EHSS_SIGNAL_FIELD(rx_m)},
    {SignalId::ResidualVelocity, "r_v_m_s", "m/s", "shadow twin residual of v (measured - twin)",
     SignalScope::Lane, SignalAvailability::TwinOnly, true, EHSS_SIGNAL_FIELD(rv_m_s)},
    {SignalId::ResidualP1, "r_p1_Pa", "Pa", "shadow twin residual of p1 (measured - twin)",
     SignalScope::Lane, SignalAvailability::TwinOnly, true, EHSS_SIGNAL_FIELD(rp1_Pa)},
    {SignalId::ResidualP2, "r_p2_Pa", "Pa", "shadow twin residual of p2 (measured - twin)",
     SignalScope::Lane, SignalAvailability::TwinOnly, true, EHSS_SIGNAL_FIELD(rp2_Pa)},
    {SignalId::ResidualPs, "r_ps_Pa", "Pa", "shadow twin residual of ps (measured - twin)",
     SignalScope::Lane, SignalAvailability::TwinOnly, true, EHSS_SIGNAL_FIELD(rps_Pa)},
    {SignalId::TrackingError, "e_m", "m", "tracking error e = x - x_d (MODEL.md section 6)",
     SignalScope::Lane, SignalAvailability::Every, false,
     [](const Sample& s) noexcept -> double { return s.x_m - s.xd_m; }, nullptr},
    {SignalId::TwinPosition, "twin_x_m", "m", "the shadow twin's position x - r_x", SignalScope::Lane,
     SignalAvailability::TwinOnly, false,
     [](const Sample& s) noexcept -> double { return s.x_m - s.rx_m; }, nullptr},
    {SignalId::TwinP1, "twin_p1_Pa", "Pa", "the shadow twin's p1 - r_p1", SignalScope::Lane,
     SignalAvailability::TwinOnly, false,
     [](const Sample& s) noexcept -> double { return s.p1_Pa - s.rp1_Pa; }, nullptr},
    {SignalId::TwinP2, "twin_p2_Pa", "Pa", "the shadow twin's p2 - r_p2", SignalScope::Lane,
     SignalAvailability::TwinOnly, false,
     [](const Sample& s) noexcept -> double { return s.p2_Pa - s.rp2_Pa; }, nullptr},
    {SignalId::TwinPs, "twin_ps_Pa", "Pa", "the shadow twin's ps - r_ps", SignalScope::Lane,
     SignalAvailability::TwinOnly, false,
     [](const Sample& s) noexcept -> double { return s.ps_Pa - s.rps_Pa; }, nullptr},
}};

#undef EHSS_SIGNAL_FIELD

constexpr const SignalDef& signal(SignalId id) noexcept {
    return kSignals[static_cast<std::size_t>(id)];
}
constexpr std::size_t signalIndex(SignalId id) noexcept { return static_cast<std::size_t>(id); }

// The recorded signals of one scope, in recording order; twin: the twin's residuals
// (TwinOnly), else the others.
constexpr bool recordedIn(const SignalDef& s, SignalScope scope, bool twin) noexcept {
    return s.recorded && s.scope == scope && (s.availability == SignalAvailability::TwinOnly) == twin;
}
constexpr std::size_t recordedCount(SignalScope scope, bool twin = false) noexcept {
    std::size_t n = 0;
    for (const auto& s : kSignals) n += recordedIn(s, scope, twin) ? 1 : 0;
    return n;
}
inline constexpr std::size_t kRunSignalCount = recordedCount(SignalScope::Run);
inline constexpr std::size_t kLaneSignalCount = recordedCount(SignalScope::Lane);
inline constexpr std::size_t kTwinLaneSignalCount = recordedCount(SignalScope::Lane, true);

namespace detail {
template <SignalScope Scope, bool Twin = false>
constexpr std::array<const SignalDef*, recordedCount(Scope, Twin)> recordedOf() noexcept {
    std::array<const SignalDef*, recordedCount(Scope, Twin)> out{};
    std::size_t n = 0;
    for (const auto& s : kSignals) {
        if (recordedIn(s, Scope, Twin)) out[n++] = &s;
    }
    return out;
}
}  // namespace detail

// The run's and the lanes' recorded signals, in the order of a recording's columns; the twin's
// residuals follow a lane's signals in a recording of a run with a twin.
inline constexpr auto kRunSignals = detail::recordedOf<SignalScope::Run>();
inline constexpr auto kLaneSignals = detail::recordedOf<SignalScope::Lane>();
inline constexpr auto kTwinLaneSignals = detail::recordedOf<SignalScope::Lane, true>();
// A lane's recorded values: kLaneSignalCount, plus the residuals with a twin.
constexpr std::size_t laneSignalCount(bool twin) noexcept {
    return kLaneSignalCount + (twin ? kTwinLaneSignalCount : 0);
}

// nullptr if no signal has that name.
constexpr const SignalDef* findSignal(std::string_view name) noexcept {
    for (const auto& s : kSignals) {
        if (s.name == name) return &s;
    }
    return nullptr;
}

// Whether a lane of that kind carries a meaningful value of the signal (physicalPump: the
// lane's supply is the physical load-sensing pump model; twin: the lane has a shadow twin).
constexpr bool meaningfulOn(const SignalDef& s, LaneKind lane, bool physicalPump, bool twin = false) noexcept {
    switch (s.availability) {
        case SignalAvailability::Every:
        case SignalAvailability::EstimatedOnHardware:
            return true;
        case SignalAvailability::SimulatedOnly:
            return lane == LaneKind::Simulated;
        case SignalAvailability::PhysicalPumpOnly:
            return lane == LaneKind::Simulated && physicalPump;
        case SignalAvailability::TwinOnly:
            return twin;
    }
    return false;
}

// One lane's recorded values (laneSignalCount(twin) of them) and back; the run's values
// likewise (kRunSignalCount). Reading back sets only the recorded fields.
inline void laneValues(const Sample& s, double* out, bool twin = false) noexcept {
    for (std::size_t i = 0; i < kLaneSignals.size(); ++i) out[i] = kLaneSignals[i]->get(s);
    if (twin) {
        for (std::size_t i = 0; i < kTwinLaneSignals.size(); ++i) out[kLaneSignals.size() + i] = kTwinLaneSignals[i]->get(s);
    }
}
inline void runValues(const Sample& s, double* out) noexcept {
    for (std::size_t i = 0; i < kRunSignals.size(); ++i) out[i] = kRunSignals[i]->get(s);
}
inline void setLaneValues(const double* in, Sample& s, bool twin = false) noexcept {
    for (std::size_t i = 0; i < kLaneSignals.size(); ++i) kLaneSignals[i]->set(s, in[i]);
    if (twin) {
        for (std::size_t i = 0; i < kTwinLaneSignals.size(); ++i) kTwinLaneSignals[i]->set(s, in[kLaneSignals.size() + i]);
    }
}
inline void setRunValues(const double* in, Sample& s) noexcept {
    for (std::size_t i = 0; i < kRunSignals.size(); ++i) kRunSignals[i]->set(s, in[i]);
}

namespace detail {
constexpr bool catalogueWellFormed() noexcept {
    for (std::size_t i = 0; i < kSignals.size(); ++i) {
        const auto& s = kSignals[i];
        if (static_cast<std::size_t>(s.id) != i) return false;  // kSignals[i].id == i
        // (getters and setters are checked by tst_signals: GCC's -fsanitize=undefined makes a
        // function pointer's null test no constant expression)
        if (s.name.empty() || s.unit.empty() || s.description.empty()) return false;
        for (std::size_t j = 0; j < i; ++j) {
            if (kSignals[j].name == s.name) return false;  // names are unique
        }
        // The run's signals come first: the order of a recording's columns.
        if (i > 0 && s.recorded && s.scope == SignalScope::Run &&
            kSignals[i - 1].scope == SignalScope::Lane) {
            return false;
        }
    }
    return true;
}
}  // namespace detail
static_assert(
    detail::catalogueWellFormed(),
    "kSignals: in SignalId order, unique names, units and descriptions, run signals first");
static_assert(static_cast<std::size_t>(SignalId::TwinPs) + 1 == kSignals.size(), "one SignalId per signal");

}  // namespace ehss::experiment
