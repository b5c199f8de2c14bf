#include "VirtualRig.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <unistd.h>

#include <modbus.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <thread>

#include "ehss/Version.h"

namespace ehss::vrig {

namespace {

using rig::RegisterType;
using rig::SignalId;
using rig::SignalMap;

double monotonic() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void sleepUntil(double t) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(t);
    ts.tv_nsec = static_cast<long>((t - static_cast<double>(ts.tv_sec)) * 1e9);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

int tableSize(const rig::RegisterMap& m, RegisterType t) {
    int n = 0;
    for (const auto& s : m.entries) {
        if (s.present && s.type == t) n = std::max(n, s.address + s.width());
    }
    return n;
}

// The raw value a broken transmitter or an overrange input reports.
double outOfRangeRaw(const SignalMap& s) {
    switch (s.format) {
        case rig::ValueFormat::Uint16: return 65535.0;
        case rig::ValueFormat::Int16: return 32767.0;
        case rig::ValueFormat::Uint32: return 4294967295.0;
        case rig::ValueFormat::Int32: return 2147483647.0;
        case rig::ValueFormat::Float32: return std::nan("");
    }
    return 0.0;
}

// plant_fault_kind after a refused fault (a client reads it back).
constexpr std::uint16_t kPlantFaultRefused = 0xFFFF;

// The largest leakage factor the rig's RK4 integrates stably (see the constructor).
constexpr double kRk4LeakageFactorMax = 10.0;

bool stiffIntegratorNeeded(const std::vector<PlantFault>& faults) {
    return std::any_of(faults.begin(), faults.end(), [](const PlantFault& f) {
        return f.kind == rig::PlantFaultKind::Leakage && f.value > kRk4LeakageFactorMax;
    });
}

}  // namespace

VirtualRig::VirtualRig(const VirtualRigConfig& config)
    : config_(config), rng_(config.seed), delayed_(config.commandDelay_s) {
    transmitters_.configure(config_.transmitters, config_.seed);
    std::sort(config_.stallAt_s.begin(), config_.stallAt_s.end());
    rig::SimulatedBackendConfig bc;
    bc.params = config_.params;
    bc.supply = config_.supply;
    bc.friction = config_.friction;
    // 5 RK4 substeps per 1 ms; the chamber-leakage eigenvalue beta Ci (1/V1 + 1/V2) of a
    // leakage fault beyond x10 leaves RK4's stability region at 0.2 ms (x50 at mid stroke:
    // 1.9e4 1/s, h lambda = 3.7 > 2.8), so such a rig integrates with CVODE (BDF) instead.
    bc.integrator = sim::defaultIntegratorConfig(stiffIntegratorNeeded(config_.plantFaults) ? sim::IntegratorKind::Cvode
                                                                                           : sim::IntegratorKind::Rk4);
    bc.initialPosition_m = config_.initialPosition_m;
    plant_ = std::make_unique<rig::SimulatedBackend>(bc);
    plant_->activate();
    plant_->write({0.0, 0.0, false});
    mapping_ = modbus_mapping_new(std::max(1, tableSize(config_.map, RegisterType::Coil)), 0,
                                  std::max(1, tableSize(config_.map, RegisterType::Holding)),
                                  std::max(1, tableSize(config_.map, RegisterType::Input)));
    if (!mapping_) throw std::runtime_error("virtual rig: cannot allocate the Modbus mapping");
    pendingFaults_ = config_.plantFaults;
    std::stable_sort(pendingFaults_.begin(), pendingFaults_.end(),
                     [](const PlantFault& a, const PlantFault& b) { return a.at_s < b.at_s; });
    // Every faulted parameter set the run will see must be valid: refuse it now, not mid-run.
    ActivePlantFaults check;
    for (const PlantFault& f : pendingFaults_) {
        if (const std::string problem = plantFaultProblem(f, config_.map); !problem.empty()) {
            throw std::invalid_argument("--plant-fault: " + problem);
        }
        check.apply(f);
        try {
            (void)check.plantParams(config_.params);
        } catch (const model::ParameterError& e) {
            throw std::invalid_argument("--plant-fault " + describePlantFault(f) + ": " + e.what());
        }
    }
}

VirtualRig::~VirtualRig() {
    for (int fd : clients_) ::close(fd);
    if (listenFd_ >= 0) ::close(listenFd_);
    if (mapping_) modbus_mapping_free(mapping_);
    if (ctx_) modbus_free(ctx_);
}

double VirtualRig::now() const { return monotonic(); }

int VirtualRig::listen() {
    ctx_ = modbus_new_tcp(config_.host.c_str(), config_.port);
    if (!ctx_) throw std::runtime_error("virtual rig: cannot create libmodbus context: " + std::string(modbus_strerror(errno)));
    listenFd_ = modbus_tcp_listen(ctx_, 8);
    if (listenFd_ < 0) {
        throw std::runtime_error("virtual rig: cannot listen on " + config_.host + ":" + std::to_string(config_.port) +
                                 ": " + modbus_strerror(errno));
    }
    sockaddr_in addr{};
    socklen_t len = sizeof addr;
    getsockname(listenFd_, reinterpret_cast<sockaddr*>(&addr), &len);
    return ntohs(addr.sin_port);
}

void VirtualRig::closeClient(int fd) {
    ::close(fd);
    if (fd == masterFd_) {
        masterFd_ = -1;
        std::printf("master: client fd %d disconnected; the rig takes a new master\n", fd);
        std::fflush(stdout);
    }
    clients_.erase(std::remove(clients_.begin(), clients_.end(), fd), clients_.end());
    controlClients_.erase(std::remove(controlClients_.begin(), controlClients_.end(), fd), controlClients_.end());
}

std::uint16_t VirtualRig::injectionLocked(double now_s) const {
    std::uint16_t mask = 0;
    const auto& fi = config_.map[SignalId::FaultInjection];
    if (fi.present) mask = mapping_->tab_registers[fi.address];
    if (now_s - t0_ >= config_.injectAfter_s) mask |= config_.injectMask;
    if (now_s < disconnectUntil_s_) mask |= rig::kInjectDisconnect;
    return mask;
}

bool VirtualRig::isControlRequest(const std::uint8_t* q, int len) const {
    if (len < 12) return false;
    const int fc = q[7];
    const int hb = config_.map[SignalId::Heartbeat].address;
    int start = -1, count = 0;
    if (fc == 16 || fc == 6) {
        start = (q[8] << 8) | q[9];
        count = fc == 6 ? 1 : ((q[10] << 8) | q[11]);
    } else if (fc == 23 && len >= 16) {
        start = (q[12] << 8) | q[13];
        count = (q[14] << 8) | q[15];
    }
    return start >= 0 && hb >= start && hb < start + count;
}

bool VirtualRig::writesOutputs(const std::uint8_t* q, int len) const {
    if (len < 12) return false;
    const int fc = q[7];
    int start = -1, count = 0;
    bool coils = false;
    if (fc == 5 || fc == 6) {
        start = (q[8] << 8) | q[9];
        count = 1;
        coils = fc == 5;
    } else if (fc == 15 || fc == 16) {
        start = (q[8] << 8) | q[9];
        count = (q[10] << 8) | q[11];
        coils = fc == 15;
    } else if (fc == 23 && len >= 16) {
        start = (q[12] << 8) | q[13];
        count = (q[14] << 8) | q[15];
    }
    if (start < 0) return false;
    for (SignalId id : {SignalId::Valve, SignalId::Prv, SignalId::Heartbeat, SignalId::Enable}) {
        const SignalMap& s = config_.map[id];
        if (!s.present || (s.type == RegisterType::Coil) != coils) continue;
        if (s.address < start + count && s.address + s.width() > start) return true;
    }
    return false;
}

void VirtualRig::publishSensorsLocked() {
    const std::uint16_t inj = injectionLocked(now());
    const bool freeze = inj & rig::kInjectFreeze;
    const bool oor = inj & rig::kInjectOutOfRange;
    // Transmitter faults act on the measurement, after the sensor model, before encoding.
    // Then the transmitters' noise and ADC (UnlikeModel.h).
    auto transmitter = [&](int signal, double y) {
        return transmitters_.read(signal, plantFaults_.measured(signal, y));
    };
    const double values[rig::kSensorCount] = {transmitter(0, y_.position_m), y_.velocity_m_s, transmitter(1, y_.p1_Pa),
                                              transmitter(2, y_.p2_Pa), transmitter(3, y_.ps_Pa)};
    std::uniform_int_distribution<int> noise(-static_cast<int>(config_.noiseLsb), static_cast<int>(config_.noiseLsb));
    for (int i = 0; i < rig::kSensorCount; ++i) {
        const SignalMap& s = config_.map.entries[static_cast<std::size_t>(i)];
        if (!s.present || freeze) continue;
        double raw;
        if (oor) {
            raw = outOfRangeRaw(s);
        } else {
            raw = s.toRaw(values[i]);
            if (config_.noiseLsb >= 1.0) {
                raw = std::clamp(raw + noise(rng_), std::min(s.raw0, s.raw1), std::max(s.raw0, s.raw1));
            }
        }
        std::uint16_t* table = s.type == RegisterType::Holding ? mapping_->tab_registers : mapping_->tab_input_registers;
        s.encode(raw, table + s.address);
    }
    // The rig's clock when it sampled (also while the transmitters are frozen: the ADC runs on).
    const SignalMap& ts = config_.map[SignalId::SampleTime];
    if (ts.present) {
        const double span = std::fabs(ts.eng1 - ts.eng0);
        std::uint16_t* table = ts.type == RegisterType::Holding ? mapping_->tab_registers : mapping_->tab_input_registers;
        ts.encode(ts.toRaw(ts.eng0 + std::fmod(simTime_, span)), table + ts.address);
    }
    const SignalMap& st = config_.map[SignalId::Status];
    if (st.present) {
        std::uint16_t w = 0;
        if (enableCoil_ && !watchdogFault_) w |= rig::kStatusEnabled;
        if (watchdogFault_) w |= rig::kStatusWatchdog;
        if (plant_->state() == rig::BackendState::Error) w |= rig::kStatusDeviceFault;
        if (inj) w |= rig::kStatusFaultInjected;
        (st.type == RegisterType::Holding ? mapping_->tab_registers : mapping_->tab_input_registers)[st.address] = w;
    }
}

void VirtualRig::watchdogTripLocked(double at_s, double unchanged_s) {
    watchdogFault_ = true;
    delayed_.clear();  // the rig's own safe state: at once
    plant_->write({0.0, 0.0, false});
    std::printf("watchdog: heartbeat unchanged for %.1f ms (limit %.1f ms) at t = %.3f s -> safe state\n",
                unchanged_s * 1e3, config_.watchdog_s * 1e3, at_s);
    std::fflush(stdout);
}

void VirtualRig::advanceLocked(double now_s) {
    const double target = now_s - t0_;
    // After a stall: the true elapsed time, in sub-steps of at most 1 ms.
    while (simTime_ < target - 1e-9 && plant_->state() == rig::BackendState::Active) {
        double next = std::min(simTime_ + 1e-3, target);
        if (enableCoil_ && !watchdogFault_) {
            // A gap (this process stalled) is not replayed with the last command past the
            // watchdog time: a step ends there, and the rest of the gap runs with the valve safe.
            const double due = lastHeartbeatChange_s_ + config_.watchdog_s - t0_;
            if (due <= simTime_ + 1e-12) {
                watchdogTripLocked(simTime_, simTime_ + t0_ - lastHeartbeatChange_s_);
                continue;
            }
            next = std::min(next, due);
        }
        if (!delayed_.empty()) {
            // A delayed command acts from its exact instant on.
            if (delayed_.nextDue_s() <= simTime_ + 1e-12) {
                plant_->write(delayed_.pop());
                continue;
            }
            next = std::min(next, delayed_.nextDue_s());
        }
        if (enabledAt_s_ >= 0.0 && nextFault_ < pendingFaults_.size()) {
            // A step ends at a fault's start, so the fault acts from its exact instant on.
            const double start = enabledAt_s_ + pendingFaults_[nextFault_].at_s;
            if (start <= simTime_ + 1e-12) {
                const PlantFault& f = pendingFaults_[nextFault_++];
                try {
                    startPlantFaultLocked(f);  // checked alone in the constructor
                } catch (const model::ParameterError& e) {
                    // Only together with a fault set through the register can it leave a range.
                    std::fprintf(stderr, "ehss-virtual-rig: plant fault %s refused: %s\n",
                                 describePlantFault(f).c_str(), e.what());
                }
                continue;
            }
            next = std::min(next, start);
        }
        if (plant_->read(next, y_) != rig::IoStatus::Ok) {
            std::fprintf(stderr, "ehss-virtual-rig: plant failed at t = %.3f s: %s\n", next, plant_->lastError());
            break;
        }
        simTime_ = next;
    }
    if (enableCoil_ && !watchdogFault_ && now_s - lastHeartbeatChange_s_ > config_.watchdog_s) {
        watchdogTripLocked(simTime_, now_s - lastHeartbeatChange_s_);
    }
    publishSensorsLocked();
}

void VirtualRig::startPlantFaultLocked(const PlantFault& fault) {
    ActivePlantFaults next = plantFaults_;
    next.apply(fault);
    // A parameter snapshot taken at this step boundary (the rig side; never the client's path).
    if (next.changesPlant(fault)) plant_->setParameters(next.plantParams(config_.params));
    plantFaults_ = next;
    const double run_s = enabledAt_s_ >= 0.0 ? simTime_ - enabledAt_s_ : 0.0;
    std::printf("plant fault %s at t = %.3f s (rig time %.3f s)\n", describePlantFault(fault).c_str(), run_s,
                simTime_);
    std::fflush(stdout);
}

void VirtualRig::applyPlantFaultRegisterLocked() {
    const rig::RegisterMap& m = config_.map;
    const SignalMap& k = m[SignalId::PlantFaultKind];
    if (!k.present) return;
    std::uint16_t& kind = mapping_->tab_registers[k.address];
    if (kind == 0 || kind == kPlantFaultRefused) return;
    PlantFault f;
    f.kind = static_cast<rig::PlantFaultKind>(kind);
    const SignalMap& sg = m[SignalId::PlantFaultSignal];
    if (sg.present) f.signal = mapping_->tab_registers[sg.address];
    const SignalMap& v = m[SignalId::PlantFaultValue];
    if (v.present) f.value = v.decode(mapping_->tab_registers + v.address);
    if (f.kind != rig::PlantFaultKind::Offset && f.kind != rig::PlantFaultKind::Gain) f.signal = 0;
    std::string problem = plantFaultProblem(f, m);
    if (problem.empty() && f.kind == rig::PlantFaultKind::Leakage && f.value > kRk4LeakageFactorMax &&
        !stiffIntegratorNeeded(config_.plantFaults)) {
        problem = "plant_fault_value = " + model::formatValue(f.value) +
                  " is above the leakage factor 10 this rig's RK4 integrates stably; start the rig with a "
                  "--plant-fault leakage:N@T of N > 10 (it then integrates with CVODE)";
    }
    if (problem.empty()) {
        try {
            startPlantFaultLocked(f);
        } catch (const model::ParameterError& e) {
            problem = e.what();
        }
    }
    if (!problem.empty()) {
        std::fprintf(stderr, "ehss-virtual-rig: plant fault refused: %s\n", problem.c_str());
        kind = kPlantFaultRefused;
    } else {
        kind = 0;
    }
}

void VirtualRig::applyCommandsLocked(double now_s) {
    const rig::RegisterMap& m = config_.map;
    auto reg = [&](SignalId id) -> double {
        const SignalMap& s = m[id];
        return s.toEngineering(s.decode(mapping_->tab_registers + s.address));
    };
    const std::uint16_t hb = mapping_->tab_registers[m[SignalId::Heartbeat].address];
    bool enable = true;
    if (m.has(SignalId::Enable)) {
        const SignalMap& e = m[SignalId::Enable];
        enable = e.type == RegisterType::Coil ? mapping_->tab_bits[e.address] != 0
                                              : mapping_->tab_registers[e.address] != 0;
    }
    if (hb != lastHeartbeat_) {
        lastHeartbeat_ = hb;
        lastHeartbeatChange_s_ = now_s;
    }
    if (enable && !enableCoil_) {
        lastHeartbeatChange_s_ = now_s;  // arm the watchdog fresh
        if (enabledAt_s_ < 0.0) enabledAt_s_ = simTime_;  // the run's start: command-line plant faults count from here
    }
    if (!enable && watchdogFault_) {
        watchdogFault_ = false;
        std::printf("watchdog: cleared by the enable's falling edge at t = %.3f s\n", simTime_);
        std::fflush(stdout);
    }
    enableCoil_ = enable;
    const SignalMap& fi = m[SignalId::FaultInjection];
    if (fi.present && (mapping_->tab_registers[fi.address] & rig::kInjectDisconnect)) {
        mapping_->tab_registers[fi.address] &= static_cast<std::uint16_t>(~rig::kInjectDisconnect);
        disconnectUntil_s_ = now_s + 0.5;
    }
    applyPlantFaultRegisterLocked();
    // What a client commanded first, once: tests check that a run held at the safe output
    // (an emergency stop before activation) never sent anything else.
    if (!commandSeen_ && (enable || reg(SignalId::Valve) != 0.0 || reg(SignalId::Prv) != 0.0)) {
        commandSeen_ = true;
        std::printf("command: first enabled or non-zero command at t = %.3f s: valve %g V, PRV %g V, enable %s\n",
                    simTime_, reg(SignalId::Valve), reg(SignalId::Prv), enable ? "on" : "off");
        std::fflush(stdout);
    }
    if (enableCoil_ && !watchdogFault_) commandLocked({reg(SignalId::Valve), reg(SignalId::Prv), true}, now_s);
    else if (watchdogFault_) plant_->write({0.0, 0.0, false});  // held there since the trip
    else commandLocked({0.0, 0.0, false}, now_s);
    publishSensorsLocked();
}

void VirtualRig::commandLocked(const model::ActuatorCommands& cmd, double now_s) {
    if (delayed_.delay_s() <= 0.0) {
        plant_->write(cmd);
        return;
    }
    delayed_.push(now_s - t0_, cmd);  // acts in advanceLocked's step loop at its due time
}

bool VirtualRig::stallDueLocked() {
    if (config_.stallReply_ms <= 0 || enabledAt_s_ < 0.0 || nextStall_ >= config_.stallAt_s.size()) return false;
    if (simTime_ - enabledAt_s_ < config_.stallAt_s[nextStall_]) return false;
    ++nextStall_;
    return true;
}

void VirtualRig::sendDeviceIdentification(int fd, const std::uint8_t* q) {
    // Read Device Identification (FC43/14), the basic objects at once whatever was asked:
    // 0 vendor name, 1 product code, 2 revision.
    const std::string objects[] = {"EHSS Lab", "ehss-virtual-rig", EHSS_VERSION};
    std::uint8_t r[MODBUS_TCP_MAX_ADU_LENGTH];
    int n = 0;
    for (int i = 0; i < 7; ++i) r[n++] = q[i];  // MBAP header: the request's, length set below
    for (std::uint8_t b : {std::uint8_t{0x2B}, std::uint8_t{0x0E}, q[9], std::uint8_t{0x01}, std::uint8_t{0x00},
                           std::uint8_t{0x00}, std::uint8_t{3}}) {
        r[n++] = b;  // function, MEI type, read code, conformity basic, no more, next 0, 3 objects
    }
    for (std::size_t k = 0; k < 3; ++k) {
        r[n++] = static_cast<std::uint8_t>(k);
        r[n++] = static_cast<std::uint8_t>(objects[k].size());
        for (char c : objects[k]) r[n++] = static_cast<std::uint8_t>(c);
    }
    r[4] = static_cast<std::uint8_t>((n - 6) >> 8);
    r[5] = static_cast<std::uint8_t>((n - 6) & 0xFF);
    (void)send(fd, r, static_cast<std::size_t>(n), MSG_NOSIGNAL);
}

void VirtualRig::plantLoop() {
    double next = now();
    while (!stop_.load()) {
        next += 1e-3;
        const double t = now();
        if (t > next + 1e-3) next = t;  // a stall: no burst, the next step integrates the gap
        sleepUntil(next);
        std::lock_guard<std::mutex> lock(mutex_);
        advanceLocked(now());
    }
}

int VirtualRig::run() {
    t0_ = now();
    lastHeartbeatChange_s_ = t0_;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        advanceLocked(t0_);
    }
    std::thread plant([this] { plantLoop(); });
    std::uint8_t query[MODBUS_TCP_MAX_ADU_LENGTH];
    while (!stop_.load()) {
        fd_set rd;
        FD_ZERO(&rd);
        FD_SET(listenFd_, &rd);
        int maxFd = listenFd_;
        for (int fd : clients_) {
            FD_SET(fd, &rd);
            maxFd = std::max(maxFd, fd);
        }
        timeval tv{0, 10'000};
        const int n = select(maxFd + 1, &rd, nullptr, nullptr, &tv);
        if (n < 0) {
            if (errno == EINTR) continue;
            std::perror("ehss-virtual-rig: select");
            break;
        }
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (injectionLocked(now()) & rig::kInjectDisconnect) {
                for (int fd : std::vector<int>(controlClients_)) closeClient(fd);
            }
        }
        if (n == 0) continue;
        if (FD_ISSET(listenFd_, &rd)) {
            const int fd = accept(listenFd_, nullptr, nullptr);
            if (fd >= 0) {
                int one = 1;
                setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
                clients_.push_back(fd);
                if (config_.verbose) std::printf("client connected (fd %d)\n", fd);
            }
        }
        for (int fd : std::vector<int>(clients_)) {
            if (!FD_ISSET(fd, &rd)) continue;
            modbus_set_socket(ctx_, fd);
            const int rc = modbus_receive(ctx_, query);
            if (rc == -1) {
                if (config_.verbose) std::printf("client closed (fd %d): %s\n", fd, modbus_strerror(errno));
                closeClient(fd);
                continue;
            }
            if (rc == 0) continue;
            std::unique_lock<std::mutex> lock(mutex_);
            if (config_.noFunction23 && rc > 7 && query[7] == 23) {
                // A device without read/write multiple registers (--no-fc23).
                modbus_reply_exception(ctx_, query, MODBUS_EXCEPTION_ILLEGAL_FUNCTION);
                continue;
            }
            if (rc >= 8 && query[7] == 0x2B) {
                // Read Device Identification: libmodbus 3.1 frames FC43 requests without their
                // data (it does not know the function); the MBAP length tells what is left.
                const int rest = std::clamp(((query[4] << 8) | query[5]) - 2, 0, MODBUS_TCP_MAX_ADU_LENGTH - rc);
                for (int got = 0; got < rest;) {
                    const ssize_t k = recv(fd, query + rc + got, static_cast<std::size_t>(rest - got), 0);
                    if (k <= 0) break;
                    got += static_cast<int>(k);
                }
                if (!config_.noDeviceId && rest >= 3 && query[8] == 0x0E) sendDeviceIdentification(fd, query);
                else modbus_reply_exception(ctx_, query, MODBUS_EXCEPTION_ILLEGAL_FUNCTION);
                continue;
            }
            if (!config_.anyMaster && writesOutputs(query, rc)) {
                if (masterFd_ < 0) {
                    masterFd_ = fd;
                    if (config_.verbose) std::printf("master: client fd %d controls the rig\n", fd);
                } else if (masterFd_ != fd) {
                    // One controlling client: another's writes of outputs are refused, served never.
                    modbus_reply_exception(ctx_, query, MODBUS_EXCEPTION_SLAVE_OR_SERVER_BUSY);
                    if (refusedFd_ != fd) {
                        refusedFd_ = fd;
                        std::printf("master: refused function %d of client fd %d with exception 06 (server device "
                                    "busy): client fd %d controls the rig\n",
                                    query[7], fd, masterFd_);
                        std::fflush(stdout);
                    }
                    continue;
                }
            }
            const bool control = isControlRequest(query, rc);
            if (control && std::find(controlClients_.begin(), controlClients_.end(), fd) == controlClients_.end()) {
                controlClients_.push_back(fd);
            }
            const bool isControl = std::find(controlClients_.begin(), controlClients_.end(), fd) != controlClients_.end();
            const std::uint16_t inj = injectionLocked(now());
            if (isControl && (inj & rig::kInjectDisconnect)) {
                closeClient(fd);
                continue;
            }
            if (isControl && (inj & rig::kInjectDrop)) continue;
            int latency = config_.latency_ms;
            const auto& fl = config_.map[SignalId::FaultLatency];
            if (fl.present && mapping_->tab_registers[fl.address] > 0) latency = mapping_->tab_registers[fl.address];
            if (isControl && latency > 0 && now() - t0_ >= (fl.present && mapping_->tab_registers[fl.address] > 0 ? 0.0 : config_.injectAfter_s)) {
                lock.unlock();
                std::this_thread::sleep_for(std::chrono::milliseconds(latency));
                lock.lock();
            }
            if (!firstReplyDone_ && config_.firstReplyDelay_ms > 0) {
                lock.unlock();
                std::this_thread::sleep_for(std::chrono::milliseconds(config_.firstReplyDelay_ms));
                lock.lock();
            }
            firstReplyDone_ = true;
            advanceLocked(now());
            if (isControl && stallDueLocked()) {
                // Served now, sent later: the reply goes to a socket pair first.
                int pair[2];
                if (socketpair(AF_UNIX, SOCK_STREAM, 0, pair) == 0) {
                    modbus_set_socket(ctx_, pair[0]);
                    const int n = modbus_reply(ctx_, query, rc, mapping_);
                    applyCommandsLocked(now());
                    std::uint8_t reply[MODBUS_TCP_MAX_ADU_LENGTH];
                    const ssize_t got = n > 0 ? recv(pair[1], reply, sizeof reply, MSG_DONTWAIT) : 0;
                    ::close(pair[0]);
                    ::close(pair[1]);
                    std::printf("stall: reply held %d ms at t = %.3f s after the first enable\n",
                                config_.stallReply_ms, simTime_ - enabledAt_s_);
                    std::fflush(stdout);
                    lock.unlock();
                    std::this_thread::sleep_for(std::chrono::milliseconds(config_.stallReply_ms));
                    if (got > 0) (void)send(fd, reply, static_cast<std::size_t>(got), MSG_NOSIGNAL);
                    continue;
                }
            }
            modbus_reply(ctx_, query, rc, mapping_);
            applyCommandsLocked(now());
        }
    }
    stop_.store(true);
    plant.join();
    return 0;
}

}  // namespace ehss::vrig
