#pragma once
// ehss-virtual-rig: the simulated plant + supply (rig::SimulatedBackend) behind a Modbus TCP
// server (libmodbus), in real time, so the hardware path (ModbusBackend, SafetySupervisor,
// LiveRun) can be exercised without a rig.
//
// Timing. A plant thread advances the simulation to the wall clock every 1 ms (absolute
// clock_nanosleep deadlines); every request also advances it to the moment it is served, so
// sensors are fresh and commands take effect when they arrive. After a stall the true elapsed
// time is integrated in sub-steps of at most 1 ms.
//
// Rig-side watchdog: while the enable coil is on, a heartbeat register unchanged for longer
// than watchdog_s puts the rig in its safe state (valve centred, PRV zero) and sets the
// watchdog bit of the status word until the enable is switched off and on again. A gap (the
// rig itself stalled, e.g. 3 s stopped) is caught up with the last command up to the watchdog
// time only, then with the valve safe: the watchdog cuts in watchdog_s into any gap.
//
// One master: the first client to write an output (valve, PRV, heartbeat or enable) controls
// the rig until its connection closes; another client's writes of outputs are refused with
// exception 06 (server device busy), its reads and its writes of the fault-injection
// registers served (a monitor). --any-master serves every client's writes (a rig that does
// not arbitrate).
//
// Fault injection (command line or the fault_injection register of the map, at run time):
// dropped replies, added latency (fault_latency_ms register), frozen sensors, out-of-range
// sensors (raw 0xFFFF), disconnect. Drop, latency and disconnect act on control connections
// (those that write the heartbeat), so a monitoring connection can still read the status and
// clear the faults. A disconnect set via the register is a 500 ms pulse.
//
// Plant faults (PlantFaults.h; command line --plant-fault KIND:VALUE@T_S, or at run time the
// plant_fault_kind/_signal/_value registers): a leaky seal, a worn spool, a weak pump, a load
// step, a transmitter offset or gain error. A command-line fault starts T_S seconds after the
// rig's first enable (the enable coil's first rising edge: the start of a client's run, some
// hundred ms after the rig's start); the plant is integrated up to that instant exactly. A
// register fault starts when plant_fault_kind is written (write signal and value first); the
// rig then sets plant_fault_kind back to 0, or to 65535 if it refused the fault (message on
// stderr). The status word does not announce plant faults: detecting them is the client's job.
//
// Unlike the model (issue 20, UnlikeModel.h): a spool lag (profile.spool_time_constant) and a
// friction law the nominal model does not have, transmitter noise and ADC quantisation per
// sensor, a command delay (a command acts D after it arrived, D any fraction of the 1 ms step).
// Reply stalls (--stall-reply-ms N at --stall-at-ms T after the first enable): the rig serves
// the request when it arrives (sensors sampled, commands taken) and sends the reply N ms later,
// as a client preempted between its request and reading the reply would see it.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "model/Parameters.h"
#include "PlantFaults.h"
#include "UnlikeModel.h"
#include "model/PlantParams.h"
#include "rig/RegisterMap.h"
#include "rig/SimulatedBackend.h"

struct _modbus;
struct _modbus_mapping_t;

namespace ehss::vrig {

struct VirtualRigConfig {
    std::string host = "127.0.0.1";
    int port = 1502;  // 0: any free port (printed on stdout)
    rig::RegisterMap map = rig::RegisterMap::defaultMap();
    model::ParameterSet params;  // plant, valve, supply (profile applied by the caller)
    model::SupplyKind supply = model::SupplyKind::LoadSensing;
    double watchdog_s = 0.100;
    double initialPosition_m = 0.05;
    double noiseLsb = 1.0;          // uniform +-noiseLsb dither on each sensor (ADC noise)
    std::uint32_t seed = 1;
    std::uint16_t injectMask = 0;   // rig::kInject* bits active from the command line
    int latency_ms = 0;
    double injectAfter_s = 0.0;     // command-line faults start this long after start
    int firstReplyDelay_ms = 0;     // the rig's first reply is this late (a rig still booting)
    bool noFunction23 = false;      // answer FC23 with exception 01 (a device without it)
    bool noDeviceId = false;        // answer FC43/14 (device identification) with exception 01
    std::vector<PlantFault> plantFaults;  // at_s from the first enable (any order)
    TransmitterDeviations transmitters;   // noise and ADC quantisation per sensor
    double commandDelay_s = 0.0;          // commands act this long after they arrive
    model::FrictionLaw friction;          // the plant's friction law (default: the model's)
    int stallReply_ms = 0;                // a reply held this long ...
    std::vector<double> stallAt_s;        // ... at these times after the first enable
    bool anyMaster = false;               // serve every client's writes (no arbitration)
    bool verbose = false;
};

class VirtualRig {
public:
    explicit VirtualRig(const VirtualRigConfig& config);  // throws on bad config
    ~VirtualRig();
    // Binds and listens; returns the port actually bound. Throws std::runtime_error.
    int listen();
    // Serves until stop() (plant thread started inside). Returns the exit code.
    int run();
    void stop() { stop_.store(true); }

private:
    void plantLoop();
    void advanceLocked(double now_s);          // plant to now, watchdog, sensors
    void publishSensorsLocked();
    void applyCommandsLocked(double now_s);
    void applyPlantFaultRegisterLocked();
    // Starts a fault now; throws model::ParameterError (state unchanged) if a faulted
    // parameter leaves its range.
    void startPlantFaultLocked(const PlantFault& fault);
    void commandLocked(const model::ActuatorCommands& cmd, double now_s);  // through the delay
    bool stallDueLocked();  // a reply stall is due now (consumes it)
    std::uint16_t injectionLocked(double now_s) const;
    bool isControlRequest(const std::uint8_t* q, int len) const;
    bool writesOutputs(const std::uint8_t* q, int len) const;  // valve, PRV, heartbeat or enable
    void watchdogTripLocked(double at_s, double unchanged_s);   // simulation time, heartbeat age
    double now() const;
    void closeClient(int fd);
    void sendDeviceIdentification(int fd, const std::uint8_t* query);

    VirtualRigConfig config_;
    std::unique_ptr<rig::SimulatedBackend> plant_;
    _modbus* ctx_ = nullptr;
    _modbus_mapping_t* mapping_ = nullptr;
    int listenFd_ = -1;
    std::vector<int> clients_;
    std::vector<int> controlClients_;
    int masterFd_ = -1;       // the controlling client; -1: none
    int refusedFd_ = -1;      // the last client refused (logged once per client)
    std::mutex mutex_;  // plant + mapping (rig side, never the client's fast path)
    std::atomic<bool> stop_{false};
    double t0_ = 0.0;
    double simTime_ = 0.0;
    std::uint16_t lastHeartbeat_ = 0;
    double lastHeartbeatChange_s_ = 0.0;
    bool enableCoil_ = false;
    bool watchdogFault_ = false;
    bool firstReplyDone_ = false;
    bool commandSeen_ = false;  // the first enabled or non-zero command was printed
    double disconnectUntil_s_ = -1.0;
    model::Measurement y_{};
    ActivePlantFaults plantFaults_;
    std::vector<PlantFault> pendingFaults_;  // command-line faults by start time
    std::size_t nextFault_ = 0;
    double enabledAt_s_ = -1.0;  // simulation time of the first enable; < 0: never enabled
    std::mt19937 rng_;
    Transmitters transmitters_;
    CommandDelay delayed_;
    std::size_t nextStall_ = 0;
};

}  // namespace ehss::vrig
