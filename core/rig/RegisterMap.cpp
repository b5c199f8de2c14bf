#include "rig/RegisterMap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "model/EmbeddedFiles.h"
#include "model/JsonFile.h"
#include "model/Parameters.h"

namespace ehss::rig {

namespace {

using nlohmann::json;

constexpr const char* kNames[kSignalCount] = {
    "position", "velocity", "p1", "p2", "ps", "valve", "prv",
    "enable", "heartbeat", "status", "fault_injection", "fault_latency_ms",
    "plant_fault_kind", "plant_fault_signal", "plant_fault_value", "sample_time"};

enum class Kind { Length, Speed, Pressure, Voltage, Time, Bits, Word };

Kind kindOf(SignalId id) {
    switch (id) {
        case SignalId::Position: return Kind::Length;
        case SignalId::Velocity: return Kind::Speed;
        case SignalId::P1:
        case SignalId::P2:
        case SignalId::Ps: return Kind::Pressure;
        case SignalId::Valve:
        case SignalId::Prv: return Kind::Voltage;
        case SignalId::Enable: return Kind::Bits;
        case SignalId::SampleTime: return Kind::Time;
        default: return Kind::Word;
    }
}

struct UnitDef {
    const char* name;
    Kind kind;
    double toSi;
};
constexpr UnitDef kUnits[] = {
    {"m", Kind::Length, 1.0},      {"mm", Kind::Length, 1e-3},    {"m/s", Kind::Speed, 1.0},
    {"mm/s", Kind::Speed, 1e-3},   {"Pa", Kind::Pressure, 1.0},   {"kPa", Kind::Pressure, 1e3},
    {"bar", Kind::Pressure, 1e5},  {"MPa", Kind::Pressure, 1e6},  {"V", Kind::Voltage, 1.0},
    {"mV", Kind::Voltage, 1e-3},   {"s", Kind::Time, 1.0},        {"ms", Kind::Time, 1e-3},
    {"us", Kind::Time, 1e-6},
};

std::string allowedUnits(Kind k) {
    std::string s;
    for (const auto& u : kUnits) {
        if (u.kind != k) continue;
        if (!s.empty()) s += ", ";
        s += u.name;
    }
    return s;
}

[[noreturn]] void fail(const std::string& src, const std::string& what) {
    throw RegisterMapError(src + ": " + what);
}

std::string fmt(double v) { return model::formatValue(v); }

struct FormatRange {
    double lo, hi;
};
FormatRange formatRange(ValueFormat f) {
    switch (f) {
        case ValueFormat::Uint16: return {0.0, 65535.0};
        case ValueFormat::Int16: return {-32768.0, 32767.0};
        case ValueFormat::Uint32: return {0.0, 4294967295.0};
        case ValueFormat::Int32: return {-2147483648.0, 2147483647.0};
        case ValueFormat::Float32: return {-3.4e38, 3.4e38};
    }
    return {0.0, 0.0};
}

double number(const json& v, const std::string& src, const std::string& field) {
    if (!v.is_number()) {
        fail(src, "'" + field + "' must be a number, got " + std::string(v.type_name()) + " " + model::quoteJson(v));
    }
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(src, "'" + field + "' = " + fmt(d) + " is not finite");
    return d;
}

std::pair<double, double> range(const json& v, const std::string& src, const std::string& field) {
    if (!v.is_array() || v.size() != 2) {
        fail(src, "'" + field + "' must be a two-element array [low, high], got " + model::quoteJson(v));
    }
    return {number(v[0], src, field + "[0]"), number(v[1], src, field + "[1]")};
}

std::uint16_t mask(const json& v, const std::string& src, const std::string& field) {
    const double d = number(v, src, field);
    if (d < 0 || d > 65535 || d != std::floor(d)) {
        fail(src, "'" + field + "' = " + fmt(d) + " must be a whole number in [0, 65535]");
    }
    return static_cast<std::uint16_t>(d);
}

bool allowedType(SignalId id, RegisterType t) {
    switch (id) {
        case SignalId::Position:
        case SignalId::Velocity:
        case SignalId::P1:
        case SignalId::P2:
        case SignalId::Ps:
        case SignalId::SampleTime:
        case SignalId::Status: return t == RegisterType::Holding || t == RegisterType::Input;
        case SignalId::Enable: return t == RegisterType::Coil || t == RegisterType::Holding;
        default: return t == RegisterType::Holding;
    }
}

const char* allowedTypeText(SignalId id) {
    switch (id) {
        case SignalId::Position:
        case SignalId::Velocity:
        case SignalId::P1:
        case SignalId::P2:
        case SignalId::Ps:
        case SignalId::SampleTime:
        case SignalId::Status: return "holding, input";
        case SignalId::Enable: return "coil, holding";
        default: return "holding (the driver writes it)";
    }
}

SignalMap parseSignal(SignalId id, const json& j, const std::string& src) {
    const std::string name = signalName(id);
    const std::string where = src + ": signal '" + name + "'";
    if (!j.is_object()) throw RegisterMapError(where + ": expected an object, got " + model::quoteJson(j));
    const Kind kind = kindOf(id);
    const bool analog = kind != Kind::Bits && kind != Kind::Word;
    static const char* kAnalogFields[] = {"type", "address", "format", "word_order", "raw", "eng",
                                          "unit", "valid", "description"};
    static const char* kPlainFields[] = {"type", "address", "description"};
    static const char* kStatusFields[] = {"type", "address", "description", "enabled_mask", "fault_mask", "bits"};
    // plant_fault_value is a float32 (a fault value spans decades: 2e5 Pa, 0.9, 20) with
    // identity scaling; only its word order is the map's choice.
    static const char* kFloatFields[] = {"type", "address", "word_order", "description"};
    for (auto it = j.begin(); it != j.end(); ++it) {
        bool known = false;
        std::string allowed;
        auto check = [&](const char* const* list, std::size_t n) {
            for (std::size_t i = 0; i < n; ++i) {
                known = known || it.key() == list[i];
                allowed += (i ? ", " : "") + std::string(list[i]);
            }
        };
        if (analog) check(kAnalogFields, std::size(kAnalogFields));
        else if (id == SignalId::Status) check(kStatusFields, std::size(kStatusFields));
        else if (id == SignalId::PlantFaultValue) check(kFloatFields, std::size(kFloatFields));
        else check(kPlainFields, std::size(kPlainFields));
        if (!known) {
            throw RegisterMapError(where + ": unknown field '" + model::quoteCapped(it.key()) + "'; allowed: " + allowed);
        }
    }
    SignalMap s;
    s.present = true;
    if (!j.contains("type") || !j["type"].is_string()) {
        throw RegisterMapError(where + ": 'type' is required: one of " + allowedTypeText(id));
    }
    const std::string type = j["type"].get<std::string>();
    if (type == "holding") s.type = RegisterType::Holding;
    else if (type == "input") s.type = RegisterType::Input;
    else if (type == "coil") s.type = RegisterType::Coil;
    else {
        throw RegisterMapError(where + ": unknown register type 'type' = '" + model::quoteCapped(type) +
                               "'; allowed: holding, input, coil");
    }
    if (!allowedType(id, s.type)) {
        throw RegisterMapError(where + ": register type '" + model::quoteCapped(type) + "' not allowed here; allowed: " +
                               allowedTypeText(id));
    }
    if (!j.contains("address")) throw RegisterMapError(where + ": 'address' is required (0..65535)");
    const double addr = number(j["address"], where, "address");
    if (addr < 0 || addr > 65535 || addr != std::floor(addr)) {
        throw RegisterMapError(where + ": 'address' = " + fmt(addr) +
                               " is out of range; allowed: whole numbers in [0, 65535]");
    }
    s.address = static_cast<int>(addr);
    if (j.contains("format")) {
        const std::string f = j["format"].is_string() ? j["format"].get<std::string>() : model::quoteJson(j["format"]);
        if (f == "uint16") s.format = ValueFormat::Uint16;
        else if (f == "int16") s.format = ValueFormat::Int16;
        else if (f == "uint32") s.format = ValueFormat::Uint32;
        else if (f == "int32") s.format = ValueFormat::Int32;
        else if (f == "float32") s.format = ValueFormat::Float32;
        else {
            throw RegisterMapError(where + ": unknown 'format' = '" + model::quoteCapped(f) +
                                   "'; allowed: uint16, int16, uint32, int32, float32");
        }
    }
    if (id == SignalId::PlantFaultValue) s.format = ValueFormat::Float32;
    if (s.type == RegisterType::Coil && s.format != ValueFormat::Uint16) {
        throw RegisterMapError(where + ": a coil has no 'format'");
    }
    if (j.contains("word_order")) {
        const std::string w = j["word_order"].is_string() ? j["word_order"].get<std::string>() : "?";
        if (w == "high_first") s.wordOrder = WordOrder::HighFirst;
        else if (w == "low_first") s.wordOrder = WordOrder::LowFirst;
        else {
            throw RegisterMapError(where + ": unknown 'word_order' = " + model::quoteJson(j["word_order"]) +
                                   "; allowed: high_first, low_first");
        }
    }
    if (s.address + s.width() - 1 > 65535) {
        throw RegisterMapError(where + ": 'address' = " + std::to_string(s.address) + " with format " +
                               valueFormatName(s.format) + " (" + std::to_string(s.width()) +
                               " registers) runs past the last register 65535");
    }
    if (id == SignalId::Status) {
        if (j.contains("enabled_mask")) s.enabledMask = mask(j["enabled_mask"], where, "enabled_mask");
        if (j.contains("fault_mask")) s.faultMask = mask(j["fault_mask"], where, "fault_mask");
    }
    if (!analog) {
        s.raw0 = s.eng0 = 0.0;
        s.raw1 = s.eng1 = 65535.0;
        return s;
    }
    for (const char* req : {"raw", "eng", "unit"}) {
        if (!j.contains(req)) throw RegisterMapError(where + ": '" + std::string(req) + "' is required");
    }
    const auto [r0, r1] = range(j["raw"], where, "raw");
    const FormatRange fr = formatRange(s.format);
    if (r0 == r1) {
        throw RegisterMapError(where + ": zero-width raw range 'raw' = [" + fmt(r0) + ", " + fmt(r1) +
                               "]; the two ends must differ");
    }
    for (double r : {r0, r1}) {
        if (r < fr.lo || r > fr.hi || (s.format != ValueFormat::Float32 && r != std::floor(r))) {
            throw RegisterMapError(where + ": 'raw' = [" + fmt(r0) + ", " + fmt(r1) + "] does not fit format " +
                                   valueFormatName(s.format) + "; allowed whole numbers in [" + fmt(fr.lo) +
                                   ", " + fmt(fr.hi) + "]");
        }
    }
    const std::string unit = j["unit"].is_string() ? j["unit"].get<std::string>() : model::quoteJson(j["unit"]);
    double toSi = 0.0;
    for (const auto& u : kUnits) {
        if (u.kind == kind && unit == u.name) toSi = u.toSi;
    }
    if (toSi == 0.0) {
        throw RegisterMapError(where + ": 'unit' = '" + model::quoteCapped(unit) + "' is not allowed for this signal; allowed: " +
                               allowedUnits(kind));
    }
    s.unit = unit;
    const auto [e0, e1] = range(j["eng"], where, "eng");
    if (e0 == e1) {
        throw RegisterMapError(where + ": zero-width engineering range 'eng' = [" + fmt(e0) + ", " + fmt(e1) +
                               "] " + unit + "; the two ends must differ");
    }
    s.raw0 = r0;
    s.raw1 = r1;
    s.eng0 = e0 * toSi;
    s.eng1 = e1 * toSi;
    const double lo = std::min(s.eng0, s.eng1), hi = std::max(s.eng0, s.eng1);
    s.valid0 = lo - 0.01 * (hi - lo);
    s.valid1 = hi + 0.01 * (hi - lo);
    if (j.contains("valid")) {
        const auto [v0, v1] = range(j["valid"], where, "valid");
        if (!(v0 < v1)) {
            throw RegisterMapError(where + ": 'valid' = [" + fmt(v0) + ", " + fmt(v1) + "] " + unit +
                                   " must have low < high");
        }
        s.valid0 = v0 * toSi;
        s.valid1 = v1 * toSi;
    }
    return s;
}

// The status word's "bits": {"1": {"name": "...", "remedy": "..."}, ...}.
// A remedy belongs to a fault bit: on any other bit it would never be shown.
std::array<StatusBit, kStatusBitCount> parseStatusBits(const json& j, const std::string& src, std::uint16_t faultMask) {
    const std::string where = src + ": signal 'status': 'bits'";
    if (!j.is_object()) {
        throw RegisterMapError(where + " must be an object {\"BIT\": {\"name\": ..., \"remedy\": ...}}, got " +
                               model::quoteJson(j));
    }
    std::array<StatusBit, kStatusBitCount> bits{};
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string& key = it.key();
        const bool digits = !key.empty() && key.size() <= 2 && key.find_first_not_of("0123456789") == std::string::npos &&
                            !(key.size() == 2 && key[0] == '0');
        if (!digits || std::stoi(key) >= kStatusBitCount) {
            throw RegisterMapError(where + ": key '" + model::quoteCapped(key) +
                                   "' is not a bit number; allowed: whole numbers 0..15 (bit 0 = mask 1)");
        }
        const std::string bw = where + "['" + key + "']";
        const json& b = it.value();
        if (!b.is_object()) {
            throw RegisterMapError(bw + " must be an object {\"name\": ..., \"remedy\": ...}, got " + model::quoteJson(b));
        }
        for (auto f = b.begin(); f != b.end(); ++f) {
            if (f.key() != "name" && f.key() != "remedy") {
                throw RegisterMapError(bw + ": unknown field '" + model::quoteCapped(f.key()) + "'; allowed: name, remedy");
            }
            if (!f.value().is_string()) {
                throw RegisterMapError(bw + ": '" + f.key() + "' must be a string, got " + model::quoteJson(f.value()));
            }
        }
        StatusBit& bit = bits[static_cast<std::size_t>(std::stoi(key))];
        bit.name = b.value("name", std::string());
        bit.remedy = b.value("remedy", std::string());
        if (bit.name.empty()) throw RegisterMapError(bw + ": 'name' is required and must not be empty");
        if (!bit.remedy.empty() && !(faultMask & (1u << std::stoi(key)))) {
            throw RegisterMapError(bw + ": a 'remedy' on bit " + key + ", which 'fault_mask' = " +
                                   std::to_string(faultMask) + " does not hold (the bit never trips); add " +
                                   std::to_string(1u << std::stoi(key)) + " to fault_mask or drop the remedy");
        }
    }
    return bits;
}

}  // namespace

std::string StatusWordMeaning::describe(std::uint16_t word) const {
    char head[96];
    std::snprintf(head, sizeof head, "status word (%s register %d) = 0x%04x", registerTypeName(type), address,
                  static_cast<unsigned>(word));
    std::string s = head;
    std::string set;
    for (int b = 0; b < kStatusBitCount; ++b) {
        if (!(word & (1u << b))) continue;
        const std::string& name = bits[static_cast<std::size_t>(b)].name;
        set += (set.empty() ? ": bit " : ", bit ") + std::to_string(b) + " " +
               (name.empty() ? std::string("(not named in the register map)") : name);
    }
    return s + (set.empty() ? ": no bit set" : set);
}

std::vector<std::string> StatusWordMeaning::remedies(std::uint16_t word) const {
    std::vector<std::string> out;
    for (int b = 0; b < kStatusBitCount; ++b) {
        const std::string& r = bits[static_cast<std::size_t>(b)].remedy;
        if (!(word & faultMask & (1u << b)) || r.empty()) continue;
        if (std::find(out.begin(), out.end(), r) == out.end()) out.push_back(r);
    }
    return out;
}

std::optional<StatusWordMeaning> RegisterMap::statusMeaning() const {
    if (!has(SignalId::Status)) return std::nullopt;
    const SignalMap& s = (*this)[SignalId::Status];
    StatusWordMeaning m;
    m.type = s.type;
    m.address = s.address;
    m.enabledMask = s.enabledMask;
    m.faultMask = s.faultMask;
    m.bits = statusBits;
    return m;
}

const char* registerTypeName(RegisterType t) {
    switch (t) {
        case RegisterType::Holding: return "holding";
        case RegisterType::Input: return "input";
        case RegisterType::Coil: return "coil";
    }
    return "?";
}

const char* valueFormatName(ValueFormat f) {
    switch (f) {
        case ValueFormat::Uint16: return "uint16";
        case ValueFormat::Int16: return "int16";
        case ValueFormat::Uint32: return "uint32";
        case ValueFormat::Int32: return "int32";
        case ValueFormat::Float32: return "float32";
    }
    return "?";
}

int registerWidth(ValueFormat f) {
    return f == ValueFormat::Uint16 || f == ValueFormat::Int16 ? 1 : 2;
}

const char* signalName(SignalId id) {
    const int i = static_cast<int>(id);
    return i >= 0 && i < kSignalCount ? kNames[i] : "?";
}

double SignalMap::toEngineering(double raw) const noexcept {
    return eng0 + (raw - raw0) * (eng1 - eng0) / (raw1 - raw0);
}

double SignalMap::toRaw(double eng) const noexcept {
    if (!std::isfinite(eng)) eng = 0.0;
    double r = raw0 + (eng - eng0) * (raw1 - raw0) / (eng1 - eng0);
    if (format != ValueFormat::Float32) r = std::round(r);
    return std::clamp(r, std::min(raw0, raw1), std::max(raw0, raw1));
}

double SignalMap::decode(const std::uint16_t* regs) const noexcept {
    switch (format) {
        case ValueFormat::Uint16: return regs[0];
        case ValueFormat::Int16: return static_cast<std::int16_t>(regs[0]);
        default: break;
    }
    const std::uint32_t hi = wordOrder == WordOrder::HighFirst ? regs[0] : regs[1];
    const std::uint32_t lo = wordOrder == WordOrder::HighFirst ? regs[1] : regs[0];
    const std::uint32_t u = (hi << 16) | lo;
    if (format == ValueFormat::Uint32) return u;
    if (format == ValueFormat::Int32) return static_cast<std::int32_t>(u);
    float f;
    std::memcpy(&f, &u, sizeof f);
    return f;
}

void SignalMap::encode(double raw, std::uint16_t* regs) const noexcept {
    std::uint32_t u = 0;
    switch (format) {
        case ValueFormat::Uint16: regs[0] = static_cast<std::uint16_t>(raw); return;
        case ValueFormat::Int16:
            regs[0] = static_cast<std::uint16_t>(static_cast<std::int16_t>(raw));
            return;
        case ValueFormat::Uint32: u = static_cast<std::uint32_t>(raw); break;
        case ValueFormat::Int32: u = static_cast<std::uint32_t>(static_cast<std::int32_t>(raw)); break;
        case ValueFormat::Float32: {
            const float f = static_cast<float>(raw);
            std::memcpy(&u, &f, sizeof u);
            break;
        }
    }
    const auto hi = static_cast<std::uint16_t>(u >> 16), lo = static_cast<std::uint16_t>(u & 0xFFFFu);
    regs[0] = wordOrder == WordOrder::HighFirst ? hi : lo;
    regs[1] = wordOrder == WordOrder::HighFirst ? lo : hi;
}

RegisterMap::Block RegisterMap::readBlock(RegisterType table) const {
    Block b;
    b.type = table;
    int lo = 65536, hi = -1;
    for (SignalId id : {SignalId::Position, SignalId::Velocity, SignalId::P1, SignalId::P2, SignalId::Ps,
                        SignalId::Status, SignalId::SampleTime}) {
        const SignalMap& s = (*this)[id];
        if (!s.present || s.type != table) continue;
        lo = std::min(lo, s.address);
        hi = std::max(hi, s.address + s.width() - 1);
    }
    if (hi >= 0) {
        b.start = lo;
        b.count = hi - lo + 1;
    }
    return b;
}

RegisterMap::Block RegisterMap::writeBlock() const {
    Block b;
    int lo = 65536, hi = -1;
    for (SignalId id : {SignalId::Valve, SignalId::Prv, SignalId::Heartbeat, SignalId::Enable}) {
        const SignalMap& s = (*this)[id];
        if (!s.present || s.type != RegisterType::Holding) continue;
        lo = std::min(lo, s.address);
        hi = std::max(hi, s.address + s.width() - 1);
    }
    if (hi >= 0) {
        b.start = lo;
        b.count = hi - lo + 1;
    }
    return b;
}

RegisterMap RegisterMap::fromJson(const json& j, const std::string& src) {
    if (!j.is_object()) fail(src, "expected a JSON object with 'signals', got " + std::string(j.type_name()));
    for (auto it = j.begin(); it != j.end(); ++it) {
        static const char* kTop[] = {"format", "version", "device", "unit_id", "function_23", "signals", "safety",
                                     "description"};
        if (std::find(std::begin(kTop), std::end(kTop), it.key()) == std::end(kTop)) {
            fail(src, "unknown top-level key '" + model::quoteCapped(it.key()) +
                          "'; allowed: format, version, device, unit_id, function_23, signals, safety, description");
        }
    }
    if (j.contains("format") && j["format"] != "ehss-register-map") {
        fail(src, "'format' = " + model::quoteJson(j["format"]) + "; expected \"ehss-register-map\"");
    }
    if (j.contains("version") && j["version"] != 1) {
        fail(src, "'version' = " + model::quoteJson(j["version"]) + " is not supported; allowed: 1");
    }
    RegisterMap m;
    m.sourceName = src;
    if (j.contains("device")) {
        if (!j["device"].is_string()) fail(src, "'device' must be a string");
        m.device = j["device"].get<std::string>();
    }
    if (j.contains("function_23")) {
        if (!j["function_23"].is_boolean()) {
            fail(src, "'function_23' must be true or false, got " + model::quoteJson(j["function_23"]) +
                          " (false: a device without function 23 is driven with FC16 + FC3)");
        }
        m.function23 = j["function_23"].get<bool>();
    }
    if (j.contains("unit_id")) {
        const double u = number(j["unit_id"], src, "unit_id");
        if (u < 0 || u > 255 || u != std::floor(u)) {
            fail(src, "'unit_id' = " + fmt(u) + " is out of range; allowed whole numbers in [0, 255]");
        }
        m.unitId = static_cast<int>(u);
    }
    if (!j.contains("signals") || !j["signals"].is_object()) fail(src, "'signals' (an object) is required");
    for (auto it = j["signals"].begin(); it != j["signals"].end(); ++it) {
        int idx = -1;
        for (int i = 0; i < kSignalCount; ++i) {
            if (it.key() == kNames[i]) idx = i;
        }
        if (idx < 0) {
            std::string all;
            for (int i = 0; i < kSignalCount; ++i) all += (i ? ", " : "") + std::string(kNames[i]);
            fail(src, "unknown signal '" + model::quoteCapped(it.key()) + "'; allowed: " + all);
        }
        m.entries[idx] = parseSignal(static_cast<SignalId>(idx), it.value(), src);
        if (static_cast<SignalId>(idx) == SignalId::Status && it.value().contains("bits")) {
            m.statusBits = parseStatusBits(it.value()["bits"], src, m.entries[idx].faultMask);
        }
    }
    for (SignalId id : {SignalId::Position, SignalId::P1, SignalId::P2, SignalId::Ps, SignalId::Valve,
                        SignalId::Prv, SignalId::Heartbeat}) {
        if (!m.has(id)) fail(src, "required signal '" + std::string(signalName(id)) + "' is missing");
    }
    // Overlaps: each register (or coil) of a table belongs to at most one signal.
    std::map<std::pair<int, int>, int> owner;
    for (int i = 0; i < kSignalCount; ++i) {
        const SignalMap& s = m.entries[i];
        if (!s.present) continue;
        for (int k = 0; k < s.width(); ++k) {
            const auto key = std::make_pair(static_cast<int>(s.type), s.address + k);
            const auto [pos, inserted] = owner.emplace(key, i);
            if (!inserted) {
                fail(src, "signals '" + std::string(kNames[pos->second]) + "' and '" + kNames[i] +
                              "' overlap at " + registerTypeName(s.type) + " address " +
                              std::to_string(s.address + k));
            }
        }
    }
    for (RegisterType t : {RegisterType::Holding, RegisterType::Input}) {
        const Block b = m.readBlock(t);
        if (b.count > kMaxReadRegisters) {
            fail(src, std::string("the per-cycle ") + registerTypeName(t) + " registers span " +
                          std::to_string(b.count) + " registers (" + std::to_string(b.start) + ".." +
                          std::to_string(b.start + b.count - 1) + "); at most " +
                          std::to_string(kMaxReadRegisters) + " fit one read request");
        }
    }
    const Block w = m.writeBlock();
    if (w.count > kMaxWriteRegisters) {
        fail(src, "the per-cycle command registers span " + std::to_string(w.count) + " registers (" +
                      std::to_string(w.start) + ".." + std::to_string(w.start + w.count - 1) + "); at most " +
                      std::to_string(kMaxWriteRegisters) + " fit one write request");
    }
    if (w.count > 0) {
        // The write covers the whole block: a gap would overwrite a register the map does not own.
        std::vector<bool> covered(static_cast<std::size_t>(w.count), false);
        for (SignalId id : {SignalId::Valve, SignalId::Prv, SignalId::Heartbeat, SignalId::Enable}) {
            const SignalMap& s = m[id];
            if (!s.present || s.type != RegisterType::Holding) continue;
            for (int k = 0; k < s.width(); ++k) covered[static_cast<std::size_t>(s.address + k - w.start)] = true;
        }
        for (int k = 0; k < w.count; ++k) {
            if (!covered[static_cast<std::size_t>(k)]) {
                fail(src, "the command registers (valve, prv, heartbeat, enable) must be contiguous: holding "
                          "address " + std::to_string(w.start + k) + " between " + std::to_string(w.start) +
                          " and " + std::to_string(w.start + w.count - 1) +
                          " belongs to none of them and would be overwritten every cycle");
            }
        }
    }
    if (j.contains("safety")) {
        if (!j["safety"].is_object()) fail(src, "'safety' must be an object");
        m.safetyJson = j["safety"].dump();
    }
    return m;
}

RegisterMap RegisterMap::loadFile(const std::string& path) {
    // Strict: content after the closing brace (a second object, a stray limit) is refused with
    // its line and column, never silently dropped.
    try {
        const json j = model::readJsonFile(path, "register map");
        return model::withJsonErrors(path, [&] { return fromJson(j, path); });
    } catch (const model::JsonError& e) {
        throw RegisterMapError(e.what());
    }
}

// The default map is resources/register-maps/virtual-rig.json itself, compiled in. All
// per-cycle sensors sit in holding registers 0..7 (status 5, the sample time 6-7) and the
// commands in 16..18, so one function-23 transaction reads and writes everything (the way a
// WAGO 750-352 mirrors its input process image into the holding-register space).
RegisterMap RegisterMap::defaultMap() {
    const std::string src = "built-in register map register-maps/virtual-rig.json";
    return fromJson(model::parseJsonText(model::embeddedFile("register-maps/virtual-rig.json"), src), src);
}

json RegisterMap::toJson() const {
    json j;
    j["format"] = "ehss-register-map";
    j["version"] = 1;
    j["device"] = device;
    j["unit_id"] = unitId;
    if (!function23) j["function_23"] = false;
    json sig = json::object();
    for (int i = 0; i < kSignalCount; ++i) {
        const SignalMap& s = entries[i];
        if (!s.present) continue;
        json o;
        o["type"] = registerTypeName(s.type);
        o["address"] = s.address;
        if (!s.unit.empty()) {
            double toSi = 1.0;
            for (const auto& u : kUnits) {
                if (s.unit == u.name && u.kind == kindOf(static_cast<SignalId>(i))) toSi = u.toSi;
            }
            o["format"] = valueFormatName(s.format);
            if (registerWidth(s.format) == 2) {
                o["word_order"] = s.wordOrder == WordOrder::HighFirst ? "high_first" : "low_first";
            }
            o["raw"] = {s.raw0, s.raw1};
            o["eng"] = {s.eng0 / toSi, s.eng1 / toSi};
            o["valid"] = {s.valid0 / toSi, s.valid1 / toSi};
            o["unit"] = s.unit;
        }
        if (static_cast<SignalId>(i) == SignalId::PlantFaultValue) {
            o["word_order"] = s.wordOrder == WordOrder::HighFirst ? "high_first" : "low_first";
        }
        if (static_cast<SignalId>(i) == SignalId::Status) {
            o["enabled_mask"] = s.enabledMask;
            o["fault_mask"] = s.faultMask;
            json bits = json::object();
            for (int b = 0; b < kStatusBitCount; ++b) {
                const StatusBit& sb = statusBits[static_cast<std::size_t>(b)];
                if (sb.name.empty()) continue;
                json o2 = {{"name", sb.name}};
                if (!sb.remedy.empty()) o2["remedy"] = sb.remedy;
                bits[std::to_string(b)] = o2;
            }
            if (!bits.empty()) o["bits"] = bits;
        }
        sig[kNames[i]] = o;
    }
    j["signals"] = sig;
    if (!safetyJson.empty()) j["safety"] = json::parse(safetyJson);
    return j;
}

}  // namespace ehss::rig
