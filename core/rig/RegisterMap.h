#pragma once
// The register map of a Modbus rig: where each sensor and actuator signal lives in the
// device's process image and how its raw value scales to engineering units. Loaded from a
// JSON file (resources/register-maps/*.json); this file format is the contract between the
// driver (ModbusBackend), the virtual rig and a real coupler (WAGO 750-352, Beckhoff
// BK9000/EK9300, Moxa ioLogik E1200, ...).
//
//   {
//     "format": "ehss-register-map", "version": 1,
//     "device": "EHSS virtual rig", "unit_id": 1,
//     "function_23": true,         // optional; false: FC16 + FC3 for a device without FC23
//     "signals": {
//       "p1": {"type": "holding", "address": 2, "format": "uint16",
//              "raw": [0, 32760], "eng": [0, 250], "unit": "bar"},      // 4-20 mA, 0-250 bar
//       "position": {"type": "input", "address": 0, "raw": [0, 40000], "eng": [0, 400], "unit": "mm"},
//       "valve": {"type": "holding", "address": 16, "format": "int16",
//                 "raw": [-32000, 32000], "eng": [-10, 10], "unit": "V"},
//       "enable": {"type": "coil", "address": 0},
//       "heartbeat": {"type": "holding", "address": 18},
//       "status": {"type": "holding", "address": 5, "enabled_mask": 1, "fault_mask": 6,
//                  "bits": {"1": {"name": "watchdog: heartbeat not changing",
//                                 "remedy": "check the client's heartbeat ..., then re-arm"}}},
//       ...
//     },
//     "safety": { "position_min_mm": 5, ... }        // see SafetySupervisor.h
//   }
//
// Register types: "holding" (4x, FC3/FC6/FC16/FC23), "input" (3x, FC4, read-only), "coil"
// (0x, FC1/FC5/FC15). Formats: uint16, int16 (one register), uint32, int32, float32 (two
// registers, "word_order": "high_first" (default, Modbus convention) or "low_first").
// Scaling is linear: eng = eng0 + (raw - raw0) (eng1 - eng0) / (raw1 - raw0). Units of "eng":
// position m|mm, velocity m/s|mm/s, pressures Pa|kPa|bar|MPa, commands V|mV; converted to SI on
// load. "valid" (optional, same unit as "eng") is the plausibility band the safety supervisor
// checks; default: the eng range widened by 1 % of its span on each side.
//
// Required: position, p1, p2, ps (sensors), valve, prv (commands), heartbeat. Optional:
// velocity (else the driver differentiates the position), enable (coil or holding), status,
// sample_time (the device's clock when it sampled the sensors, holding or input, unit s, ms or
// us, e.g. a uint32 of microseconds that wraps after its span: the driver stamps each sample
// with it, mapped onto its own clock; without it, with the time the request went out),
// and the virtual rig's fault-injection registers fault_injection and fault_latency_ms and its
// plant-fault registers plant_fault_kind, plant_fault_signal (one holding register each) and
// plant_fault_value (a float32 in two holding registers, SI units; optional "word_order").
// The status word's optional "bits" object names its bits: the key is the bit number "0".."15"
// (bit 0 = mask 1), the value {"name": "...", "remedy": "..."}: a non-empty name (how a trip
// text names the bit) and, optionally, what the operator can do when the bit is set. A device
// fault then reads "status word (holding register 5) = 0x0002: bit 1 watchdog: heartbeat not
// changing" and the remedies of its set bits.
// Every error names the signal, the field, the value and the allowed range.
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace ehss::rig {

class RegisterMapError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

enum class RegisterType { Holding, Input, Coil };
enum class ValueFormat { Uint16, Int16, Uint32, Int32, Float32 };
enum class WordOrder { HighFirst, LowFirst };

const char* registerTypeName(RegisterType type);
const char* valueFormatName(ValueFormat format);
int registerWidth(ValueFormat format);  // 1 or 2 registers

// The signals a rig map can hold. Sensors first, then commands, then housekeeping.
enum class SignalId : int {
    Position = 0, Velocity, P1, P2, Ps,       // sensors (SI: m, m/s, Pa)
    Valve, Prv,                               // commands (V)
    Enable, Heartbeat, Status,                // housekeeping
    FaultInjection, FaultLatency,             // virtual rig only
    PlantFaultKind, PlantFaultSignal, PlantFaultValue,  // virtual rig only: plant faults
    SampleTime,                               // the device's time stamp of its sensors (s)
    Count
};
inline constexpr int kSignalCount = static_cast<int>(SignalId::Count);
inline constexpr int kSensorCount = 5;  // Position .. Ps
const char* signalName(SignalId id);

struct SignalMap {
    bool present = false;
    RegisterType type = RegisterType::Holding;
    int address = 0;  // 0-based protocol address (register 40001 = holding address 0)
    ValueFormat format = ValueFormat::Uint16;
    WordOrder wordOrder = WordOrder::HighFirst;
    double raw0 = 0.0, raw1 = 65535.0;  // raw range
    double eng0 = 0.0, eng1 = 65535.0;  // engineering range, SI
    double valid0 = 0.0, valid1 = 0.0;  // plausibility band, SI
    std::string unit;                   // as written in the file
    std::uint16_t enabledMask = 0;      // status only
    std::uint16_t faultMask = 0;        // status only

    int width() const { return type == RegisterType::Coil ? 1 : registerWidth(format); }
    // Raw (register) value -> SI. No clamping: the supervisor judges plausibility.
    double toEngineering(double raw) const noexcept;
    // SI -> raw, rounded and clamped to the raw range (commands never leave it).
    double toRaw(double eng) const noexcept;
    // Decodes width() registers at regs (no bounds check: the caller sized the block).
    double decode(const std::uint16_t* regs) const noexcept;   // raw value
    void encode(double raw, std::uint16_t* regs) const noexcept;
};

// Status word bits of the virtual rig (a real device's map names its own masks).
inline constexpr std::uint16_t kStatusEnabled = 1u << 0;
inline constexpr std::uint16_t kStatusWatchdog = 1u << 1;
inline constexpr std::uint16_t kStatusDeviceFault = 1u << 2;
inline constexpr std::uint16_t kStatusFaultInjected = 1u << 3;
// Plant faults of the virtual rig (plant_fault_kind, plant_fault_signal registers).
enum class PlantFaultKind : std::uint16_t {
    None = 0, Leakage = 1, Offset = 2, Gain = 3, FlowGain = 4, SupplyDeficit = 5, Load = 6
};
inline constexpr std::uint16_t kPlantFaultKindCount = 7;
// Transmitter of an offset or gain fault: 0 position x, 1 p1, 2 p2, 3 ps.
inline constexpr std::uint16_t kPlantFaultSignalCount = 4;
// Fault-injection register bits (virtual rig).
inline constexpr std::uint16_t kInjectDrop = 1u << 0;         // drop every reply
inline constexpr std::uint16_t kInjectFreeze = 1u << 1;       // sensors stop updating
inline constexpr std::uint16_t kInjectOutOfRange = 1u << 2;   // sensors report raw 0xFFFF
inline constexpr std::uint16_t kInjectDisconnect = 1u << 3;   // close connections (pulse)

// What one bit of a status word means ("bits" of the status signal); empty: the map names none.
struct StatusBit {
    std::string name;    // e.g. "watchdog: heartbeat not changing"
    std::string remedy;  // what the operator can do while it is set (may be empty)
};
inline constexpr int kStatusBitCount = 16;

// A map's status word and the meaning of its bits, kept apart from the map so a trip can be
// worded after the map is gone (SafetyLimits, TripInfo hold it).
struct StatusWordMeaning {
    RegisterType type = RegisterType::Holding;
    int address = 0;
    std::uint16_t enabledMask = 0, faultMask = 0;
    std::array<StatusBit, kStatusBitCount> bits{};

    // "status word (holding register 5) = 0x0006: bit 1 watchdog: heartbeat not changing,
    // bit 2 device fault: ..." - the register, the raw value in hex, every set bit by its name
    // (a bit the map does not name: "bit 4 (not named in the register map)").
    std::string describe(std::uint16_t word) const;
    // The remedies of the set fault bits, in bit order, each once; empty when none is named.
    std::vector<std::string> remedies(std::uint16_t word) const;
};

struct RegisterMap {
    std::string device = "unnamed device";
    int unitId = 1;
    // "function_23": false for a device without function 23 (read/write multiple registers):
    // each cycle is then FC16 (commands) + FC3 (holding sensors) (+ FC4 for input registers).
    bool function23 = true;
    std::array<SignalMap, kSignalCount> entries{};
    std::string sourceName = "register map";
    // The "safety" object of the file, kept verbatim for SafetySupervisor (may be null).
    std::string safetyJson;
    // The status word's "bits" (index = bit number); all empty without a status signal.
    std::array<StatusBit, kStatusBitCount> statusBits{};

    const SignalMap& operator[](SignalId id) const { return entries[static_cast<int>(id)]; }
    SignalMap& operator[](SignalId id) { return entries[static_cast<int>(id)]; }
    bool has(SignalId id) const { return (*this)[id].present; }
    // The status word and its bits' meaning (nothing without a status signal).
    std::optional<StatusWordMeaning> statusMeaning() const;

    // Contiguous register block [start, start + count) of one table (count 0: unused).
    struct Block {
        RegisterType type = RegisterType::Holding;
        int start = 0;
        int count = 0;
    };
    // The per-cycle read: sensors + status, one block per table (holding, input).
    Block readBlock(RegisterType table) const;
    // The per-cycle write: valve, prv, heartbeat (+ enable if it is a holding register).
    Block writeBlock() const;
    // True if one function-23 transaction per cycle serves the map (every per-cycle read
    // is a holding register, and the map does not turn function 23 off).
    bool supportsReadWrite() const { return function23 && readBlock(RegisterType::Input).count == 0; }

    // Parses and validates; throws RegisterMapError naming signal, field, value and range.
    static RegisterMap fromJson(const nlohmann::json& j, const std::string& sourceName);
    static RegisterMap loadFile(const std::string& path);
    // The default map of the virtual rig (resources/register-maps/virtual-rig.json).
    static RegisterMap defaultMap();
    nlohmann::json toJson() const;
};

// Modbus limits of one request (FC3/FC4 read 125, FC16 write 123, FC23 read 125 / write 121).
inline constexpr int kMaxReadRegisters = 125;
inline constexpr int kMaxWriteRegisters = 121;

}  // namespace ehss::rig
