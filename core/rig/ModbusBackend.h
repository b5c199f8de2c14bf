#pragma once
// The hardware backend: a Modbus TCP client (libmodbus 3.1.6) for a rig described by a
// RegisterMap. libmodbus owns the connection and the framing of replies; this class builds
// the requests with its own transaction ids, so a reply that arrives after its timeout is
// recognised as stale and skipped instead of being taken for the next cycle's answer.
//
// One transaction per cycle. write() sends the commands and the incremented heartbeat and,
// in the same function-23 (read/write multiple registers) request, reads the sensors and the
// status word; the next read() returns those values. If the map keeps sensors in input
// registers (FC23 reads holding registers only) write() falls back to FC16 + FC4 (+ FC3), and
// to FC16 + FC3 for a map with "function_23": false (a device without it). An exception 01
// (illegal function) to FC23 names that map option, and activate() does not retry it.
// read() performs its own read-only transaction when no write() came before it (the first
// read after activate()) and when the read-ahead values' reply is older than maxSampleAge: a
// loop that woke up late (preempted between its write and its next read) must not act on a
// position sampled before the stall under the time stamp of after it. A slow reply is never
// re-read (it would be as slow again). Every sample is stamped (Measurement::t_s, on the
// caller's clock) with the device's own time stamp where the map has one (sample_time), else
// with the time its request went out: a read-ahead sample lies before the read's t_s, and the
// runner books it there. An enable coil is written (FC5) only when it changes.
//
// Fast path (read/write): noexcept, no allocation, no lock; every transaction is bounded by
// the reply timeout (default 20 ms). Garbage, short or foreign replies are rejected (BadReply)
// and the socket drained; a closed connection is re-opened at most every reconnectInterval.
// One master per rig: an exception 06 (server device busy: the rig serves another controlling
// client) is OtherMaster, and so are outputs that read back other than this console wrote
// them (every masterCheckInterval; a rig that does not arbitrate); activate() refuses a rig
// that answers 06 or whose heartbeat register changes without us. The safe output (enable
// off) writes the coil off and the centred commands independently: each is attempted whatever
// the other did, each failure named.
//
// read() returns the status of the transaction that produced its values: Ok, Timeout,
// CommError (no connection), BadReply (malformed, Modbus exception), OtherMaster or DeviceFault (the status
// word has a fault bit; the measurement is still filled in, its deviceStatus the raw status
// word, which the supervisor's trip names bit by bit). The comm-loss decision (N
// consecutive failures) belongs to the SafetySupervisor, not to the driver.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

#include "rig/Backend.h"
#include "rig/DurationHistogram.h"
#include "rig/RegisterMap.h"

struct _modbus;  // libmodbus context (kept out of this header)

namespace ehss::rig {

struct ModbusBackendConfig {
    std::string host = "127.0.0.1";
    int port = 1502;
    RegisterMap map = RegisterMap::defaultMap();
    double replyTimeout_s = 0.020;       // per transaction
    // Oldest sample read() hands out, aged from the reply that brought it (steady clock);
    // older ones are read again (once at most). Default: two periods at 1 kHz. [1e-4, 10] s.
    double maxSampleAge_s = 0.002;
    // activate(): the TCP connect, then the first clean status word (a rig still booting its
    // fieldbus may take seconds to answer its first request).
    double connectTimeout_s = 3.0;
    double reconnectInterval_s = 0.1;    // fast-path reconnect attempts after a lost link
    double velocityFilter_s = 0.002;     // when the map has no velocity signal
    // One master per rig: how often a running write() reads the outputs back (FC3 of the write
    // block, just after its own write) to see whether another client wrote them; activate() also
    // refuses a rig whose heartbeat register changes without us (50 ms apart). 0: neither check
    // (a device that cannot read its outputs back). [0, 10] s.
    double masterCheckInterval_s = 0.1;
    std::string label;                   // e.g. the supply it drives, shown in name()
};

struct ModbusStats {
    std::uint64_t transactions = 0;       // requests sent
    std::uint64_t failures = 0;           // timeouts + comm errors + bad replies
    std::uint64_t timeouts = 0;
    std::uint64_t commErrors = 0;
    std::uint64_t badReplies = 0;
    std::uint64_t staleReplies = 0;       // late replies skipped by transaction id
    std::uint64_t sampleRereads = 0;      // reads repeated: reply older than maxSampleAge
    std::uint64_t reconnects = 0;
    std::uint64_t deviceFaults = 0;       // cycles with a fault bit in the status word
    DurationHistogram::Stats roundTrip;   // send to matching reply
    // The last LinkStats::kRecentRoundTrips round trips (fewer at the start).
    int recentRoundTrips = 0;
    double recentRoundTripP50_s = 0.0, recentRoundTripMax_s = 0.0;
};

class ModbusBackend final : public Backend {
public:
    explicit ModbusBackend(const ModbusBackendConfig& config);  // no I/O; throws on bad config
    ~ModbusBackend() override;
    ModbusBackend(const ModbusBackend&) = delete;
    ModbusBackend& operator=(const ModbusBackend&) = delete;

    std::string name() const override;
    bool isSimulated() const override { return false; }
    BackendState state() const override { return state_; }
    // Connects (throws std::runtime_error naming host, port and cause), writes the safe output
    // with the enable off, and waits (up to connectTimeout) for a status word without fault.
    void activate() override;
    // Safe output, enable off, disconnect.
    void deactivate() override;
    IoStatus read(double t_s, model::Measurement& out) noexcept override;
    IoStatus write(const model::ActuatorCommands& cmd) noexcept override;
    const char* lastError() const noexcept override { return error_.data(); }

    // Thread-safe snapshot (counters are atomics).
    ModbusStats stats() const noexcept;
    bool linkStats(LinkStats& out) const noexcept override;
    bool identity(RigIdentity& out) const override;
    // The device's identification as read by activate() (FC43/14: vendor, product, revision),
    // "" when it does not answer it.
    const std::string& deviceIdentification() const { return deviceId_; }
    void resetStats() noexcept;
    // Raw status word of the last good transaction.
    std::uint16_t statusWord() const noexcept { return status_; }
    const RegisterMap& map() const { return config_.map; }
    const ModbusBackendConfig& config() const { return config_; }

private:
    enum class Fc : std::uint8_t { ReadHolding = 3, ReadInput = 4, WriteCoil = 5, WriteMultiple = 16, ReadWrite = 23 };
    IoStatus cycle(bool withWrite) noexcept;
    IoStatus transact(std::uint8_t fc, const std::uint8_t* pdu, int pduLen, int expectData) noexcept;
    IoStatus readBlock(RegisterType table) noexcept;
    IoStatus writeCoil(bool on) noexcept;
    // The write block as the device holds it (FC3), into out; Ok or the transaction's status.
    IoStatus readOutputs(std::uint16_t* out) noexcept;
    // Every masterCheckInterval: the outputs read back as this console last wrote them, else
    // OtherMaster naming the register. Ok when the check is off or not due.
    IoStatus checkOutputsReadBack() noexcept;
    // activate(): a heartbeat register that changes without us (a live master); throws.
    void refuseIfAnotherMasterRuns();
    // The safe output (enable off): the coil off and the centred commands, each attempted.
    IoStatus writeSafeOutput(bool coilChange) noexcept;
    // error_ without its "modbus://HOST:PORT: " prefix.
    const char* errorDetail() const noexcept;
    void recordRoundTrip(std::int64_t ns) noexcept;
    void decodeSensors(double sampled_s) noexcept;  // steady-clock time the request went out
    // The device's sample_time (s, as decoded) on the steady clock, within [request, reply].
    double deviceSampleTime(double device_s, double request_s, double reply_s) noexcept;
    bool connect(double timeout_s) noexcept;
    bool ensureConnected() noexcept;  // rate-limited reconnect
    void disconnect() noexcept;
    void drain() noexcept;
    void readDeviceIdentification();  // activate(): FC43/14 once, not on the fast path
    void setError(const char* fmt, ...) noexcept __attribute__((format(printf, 2, 3)));
    IoStatus fail(IoStatus st) noexcept;

    ModbusBackendConfig config_;
    _modbus* ctx_ = nullptr;
    bool connected_ = false;
    BackendState state_ = BackendState::Inactive;
    std::chrono::steady_clock::time_point lastConnectAttempt_{};

    std::uint16_t tid_ = 0;
    std::uint16_t heartbeat_ = 0;
    std::array<std::uint8_t, 260> req_{};
    std::array<std::uint8_t, 260> rsp_{};
    int rspLen_ = 0;
    // Register images of the per-cycle blocks.
    RegisterMap::Block holdingBlock_, inputBlock_, writeBlock_;
    std::array<std::uint16_t, 128> holding_{};
    std::array<std::uint16_t, 128> input_{};
    std::array<std::uint16_t, 128> outputs_{};
    bool useReadWrite_ = true;
    bool enableIsCoil_ = false;
    int enableSent_ = -1;  // -1 unknown, 0 off, 1 on

    // The measurement of the last transaction, handed out by the next read().
    model::Measurement last_{};
    bool fresh_ = false;
    IoStatus lastStatus_ = IoStatus::NotActive;
    int lastException_ = 0;  // Modbus exception code of the last transaction (0: none)
    std::string deviceId_;   // FC43/14 answer of the last activation
    std::uint16_t status_ = 0;
    double lastSampleTime_s_ = 0.0;   // steady clock: request of the last good sample (time stamp, velocity)
    double lastReplyTime_s_ = 0.0;    // steady clock: its reply (the re-read's age)
    double lastPosition_m_ = 0.0;
    // sample_time: the device's clock minus ours (lower bound), its wraps, its last value.
    bool haveDeviceTime_ = false;
    double deviceOffset_s_ = 0.0, deviceOffsetAt_s_ = 0.0, deviceWraps_s_ = 0.0, lastDevice_s_ = 0.0;
    double velocityEstimate_ = 0.0;
    bool haveVelocityHistory_ = false;

    std::atomic<std::uint64_t> transactions_{0}, failures_{0}, timeouts_{0}, commErrors_{0};
    std::atomic<std::uint64_t> badReplies_{0}, staleReplies_{0}, reconnects_{0}, deviceFaults_{0};
    std::atomic<std::uint64_t> sampleRereads_{0};
    DurationHistogram roundTrip_;
    std::array<std::atomic<std::int64_t>, LinkStats::kRecentRoundTrips> recentRoundTrips_ns_{};
    std::atomic<std::uint64_t> roundTripsRecorded_{0};
    // The outputs of the last successful write (what a read-back must show) and the last check.
    std::array<std::uint16_t, 128> sent_{};
    bool sentValid_ = false;
    bool outputsReadable_ = true;  // false once the device refused FC3 of the write block
    double lastMasterCheck_s_ = 0.0;
    std::string address_;  // modbus://HOST:PORT
    std::array<char, 512> error_{};
};

}  // namespace ehss::rig
