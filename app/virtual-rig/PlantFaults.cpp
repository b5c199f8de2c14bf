#include "PlantFaults.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/JsonFile.h"
#include "model/Number.h"

namespace ehss::vrig {

namespace {

using rig::PlantFaultKind;

constexpr const char* kKindNames[rig::kPlantFaultKindCount] = {
    "none", "leakage", "offset", "gain", "flow_gain", "supply_deficit", "load"};
constexpr const char* kSignalNames[rig::kPlantFaultSignalCount] = {"x", "p1", "p2", "ps"};
constexpr rig::SignalId kSignalIds[rig::kPlantFaultSignalCount] = {
    rig::SignalId::Position, rig::SignalId::P1, rig::SignalId::P2, rig::SignalId::Ps};
constexpr const char* kAllowedKinds =
    "leakage:N, offset:SIGNAL:V, gain:SIGNAL:F, flow_gain:F, supply_deficit:DP, load:DF";

bool hasSignal(PlantFaultKind k) {
    return k == PlantFaultKind::Offset || k == PlantFaultKind::Gain;
}

struct Range {
    std::string what;  // "leakage factor", "offset of p1"
    const char* unit;
    double lo, hi;
};

Range rangeOf(const PlantFault& f, const rig::RegisterMap& map) {
    switch (f.kind) {
        case PlantFaultKind::Leakage:
            return {"leakage factor", "", 0.0, 1000.0};
        case PlantFaultKind::FlowGain:
            return {"flow_gain factor", "", 0.01, 10.0};
        case PlantFaultKind::SupplyDeficit:
            return {"supply_deficit", "Pa", 0.0, 1e7};
        case PlantFaultKind::Load:
            return {"load step", "N", -1e6, 1e6};
        case PlantFaultKind::Gain:
            return {std::string("gain of ") + kSignalNames[f.signal], "", 0.1, 10.0};
        case PlantFaultKind::Offset: {
            // Within the transmitter's span: a larger offset only pins the reading at a rail.
            const rig::SignalMap& s = map[kSignalIds[f.signal]];
            const double span = std::fabs(s.eng1 - s.eng0);
            return {std::string("offset of ") + kSignalNames[f.signal], f.signal == 0 ? "m" : "Pa",
                    -span, span};
        }
        case PlantFaultKind::None:
            break;
    }
    return {"plant fault", "", 0.0, 0.0};
}

}  // namespace

const char* plantFaultKindName(PlantFaultKind kind) {
    const auto i = static_cast<std::size_t>(kind);
    return i < rig::kPlantFaultKindCount ? kKindNames[i] : "?";
}

PlantFault parsePlantFault(const std::string& text, const rig::RegisterMap& map) {
    const std::string opt = "--plant-fault '" + model::quoteCapped(text) + "'";
    const auto at = text.rfind('@');
    if (at == std::string::npos) {
        throw std::invalid_argument(
            opt + ": expected KIND:VALUE@T_S (e.g. leakage:20@5); kinds: " + kAllowedKinds);
    }
    PlantFault f;
    f.at_s = model::parseNumber(text.substr(at + 1), "--plant-fault start time", "s", 0.0, 1e6);
    const std::string spec = text.substr(0, at);
    const auto colon = spec.find(':');
    const std::string kind = spec.substr(0, colon);
    int k = -1;
    for (int i = 1; i < rig::kPlantFaultKindCount; ++i) {
        if (kind == kKindNames[i]) k = i;
    }
    if (k < 0) {
        throw std::invalid_argument(opt + ": unknown plant fault '" + model::quoteCapped(kind) +
                                    "'; allowed: " + kAllowedKinds);
    }
    f.kind = static_cast<PlantFaultKind>(k);
    if (colon == std::string::npos)
        throw std::invalid_argument(opt + ": " + kind + " needs a value (" + kAllowedKinds + ")");
    std::string value = spec.substr(colon + 1);
    if (hasSignal(f.kind)) {
        const auto c2 = value.find(':');
        const std::string sig = value.substr(0, c2);
        f.signal = -1;
        for (int i = 0; i < rig::kPlantFaultSignalCount; ++i) {
            if (sig == kSignalNames[i]) f.signal = i;
        }
        if (f.signal < 0) {
            throw std::invalid_argument(opt + ": unknown signal '" + model::quoteCapped(sig) +
                                        "' of " + kind + "; allowed: x, p1, p2, ps");
        }
        if (c2 == std::string::npos)
            throw std::invalid_argument(opt + ": expected " + kind + ":SIGNAL:VALUE@T_S");
        value = value.substr(c2 + 1);
    }
    const Range r = rangeOf(f, map);
    f.value = model::parseNumber(value, "--plant-fault " + r.what, r.unit, r.lo, r.hi);
    return f;
}

std::string plantFaultProblem(const PlantFault& f, const rig::RegisterMap& map) {
    const auto k = static_cast<std::size_t>(f.kind);
    if (k == 0 || k >= rig::kPlantFaultKindCount) {
        return "plant_fault_kind = " + std::to_string(k) +
               " is out of range; allowed 1 leakage, 2 offset, 3 gain, 4 flow_gain, 5 "
               "supply_deficit, 6 load";
    }
    if (hasSignal(f.kind) && (f.signal < 0 || f.signal >= rig::kPlantFaultSignalCount)) {
        return "plant_fault_signal = " + std::to_string(f.signal) +
               " is out of range; allowed 0 x, 1 p1, 2 p2, 3 ps";
    }
    const Range r = rangeOf(f, map);
    if (!(f.value >= r.lo && f.value <= r.hi)) {
        const std::string unit = *r.unit ? std::string(" ") + r.unit : std::string();
        return "plant_fault_value = " + model::formatValue(f.value) + unit +
               " is out of range for the " + r.what + "; allowed [" + model::formatValue(r.lo) +
               ", " + model::formatValue(r.hi) + "]" + unit;
    }
    return {};
}

std::string describePlantFault(const PlantFault& f) {
    const std::string v = model::formatValue(f.value);
    const std::string sv = (f.value >= 0 ? "+" : "") + v;
    switch (f.kind) {
        case PlantFaultKind::Leakage:
            return "leakage x" + v;
        case PlantFaultKind::FlowGain:
            return "flow_gain x" + v;
        case PlantFaultKind::SupplyDeficit:
            return "supply_deficit " + v + " Pa";
        case PlantFaultKind::Load:
            return "load " + sv + " N";
        case PlantFaultKind::Gain:
            return std::string("gain ") + kSignalNames[f.signal] + " x" + v;
        case PlantFaultKind::Offset:
            return std::string("offset ") + kSignalNames[f.signal] + " " + sv +
                   (f.signal == 0 ? " m" : " Pa");
        case PlantFaultKind::None:
            break;
    }
    return "none";
}

bool ActivePlantFaults::changesPlant(const PlantFault& f) const {
    return f.kind == PlantFaultKind::Leakage || f.kind == PlantFaultKind::FlowGain ||
           f.kind == PlantFaultKind::SupplyDeficit || f.kind == PlantFaultKind::Load;
}

void ActivePlantFaults::apply(const PlantFault& f) {
    switch (f.kind) {
        case PlantFaultKind::Leakage:
            leakageFactor = f.value;
            break;
        case PlantFaultKind::FlowGain:
            flowGainFactor = f.value;
            break;
        case PlantFaultKind::SupplyDeficit:
            supplyDeficit_Pa = f.value;
            break;
        case PlantFaultKind::Load:
            loadStep_N = f.value;
            break;
        case PlantFaultKind::Offset:
            offset[static_cast<std::size_t>(f.signal)] = f.value;
            break;
        case PlantFaultKind::Gain:
            gain[static_cast<std::size_t>(f.signal)] = f.value;
            break;
        case PlantFaultKind::None:
            break;
    }
}

model::ParameterSet ActivePlantFaults::plantParams(const model::ParameterSet& base) const {
    model::ParameterSet p = base;
    p.set("plant.leakage_internal", base.get("plant.leakage_internal") * leakageFactor);
    p.set("valve.flow_gain", base.get("valve.flow_gain") * flowGainFactor);
    // Added to a deficit the configured set may already carry (--set supply.pressure_deficit=...).
    p.set("supply.pressure_deficit", base.get("supply.pressure_deficit") + supplyDeficit_Pa);
    p.set("plant.load_force", base.get("plant.load_force") + loadStep_N);
    return p;
}

}  // namespace ehss::vrig
