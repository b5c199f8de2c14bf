#include "rig/ModbusBackend.h"

#include "rig/ModbusReply.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>

#include <modbus.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace ehss::rig {

namespace {

using Clock = std::chrono::steady_clock;

double nowSeconds() noexcept {
    return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

// What an operator does about a rig another client controls.
constexpr const char* kOtherMasterAdvice = "stop the other client's run or wait for it to end, then start again";

const char* exceptionName(int code) noexcept {
    switch (code) {
        case 1: return "illegal function";
        case 2: return "illegal data address";
        case 3: return "illegal data value";
        case 4: return "server device failure";
        case 6: return "server device busy";
        case 10: return "gateway path unavailable";
        case 11: return "gateway target failed to respond";
        default: return "unknown exception";
    }
}

// A dotted quad for libmodbus (modbus_new_tcp takes IPv4 literals; name resolution happens
// once here, never on the fast path).
std::string resolveIpv4(const std::string& host, int port) {
    in_addr a{};
    if (inet_pton(AF_INET, host.c_str(), &a) == 1) return host;
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_STREAM;
    addrinfo* res = nullptr;
    const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &res);
    if (rc != 0 || res == nullptr) {
        throw std::invalid_argument("modbus://" + host + ":" + std::to_string(port) +
                                    ": cannot resolve host '" + host + "' (" + gai_strerror(rc) + ")");
    }
    char buf[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr, buf, sizeof buf);
    freeaddrinfo(res);
    return buf;
}

void setTimeout(modbus_t* ctx, double seconds) noexcept {
    if (!(seconds > 2e-4)) seconds = 2e-4;  // libmodbus rejects 0; a late client still polls once
    const auto sec = static_cast<std::uint32_t>(seconds);
    const auto usec = static_cast<std::uint32_t>((seconds - sec) * 1e6);
    modbus_set_response_timeout(ctx, sec, usec);
}

}  // namespace

ModbusBackend::ModbusBackend(const ModbusBackendConfig& config) : config_(config) {
    if (config_.port < 1 || config_.port > 65535) {
        throw std::invalid_argument("modbus port = " + std::to_string(config_.port) +
                                    " is out of range; allowed [1, 65535]");
    }
    if (!(config_.replyTimeout_s >= 1e-3 && config_.replyTimeout_s <= 10.0)) {
        throw std::invalid_argument("modbus reply timeout = " + std::to_string(config_.replyTimeout_s) +
                                    " s is out of range; allowed [0.001, 10] s");
    }
    if (!(config_.maxSampleAge_s >= 1e-4 && config_.maxSampleAge_s <= 10.0)) {
        throw std::invalid_argument("modbus maximum sample age = " + std::to_string(config_.maxSampleAge_s) +
                                    " s is out of range; allowed [0.0001, 10] s");
    }
    if (!(config_.masterCheckInterval_s >= 0.0 && config_.masterCheckInterval_s <= 10.0)) {
        throw std::invalid_argument("modbus master check interval = " + std::to_string(config_.masterCheckInterval_s) +
                                    " s is out of range; allowed [0, 10] s (0: off)");
    }
    config_.host = resolveIpv4(config_.host, config_.port);
    address_ = "modbus://" + config_.host + ":" + std::to_string(config_.port);
    const RegisterMap& m = config_.map;
    holdingBlock_ = m.readBlock(RegisterType::Holding);
    inputBlock_ = m.readBlock(RegisterType::Input);
    writeBlock_ = m.writeBlock();
    useReadWrite_ = m.supportsReadWrite() && holdingBlock_.count > 0;
    enableIsCoil_ = m.has(SignalId::Enable) && m[SignalId::Enable].type == RegisterType::Coil;
    ctx_ = modbus_new_tcp(config_.host.c_str(), config_.port);
    if (ctx_ == nullptr) {
        throw std::runtime_error("modbus://" + config_.host + ":" + std::to_string(config_.port) +
                                 ": cannot create libmodbus context: " + modbus_strerror(errno));
    }
    modbus_set_slave(ctx_, m.unitId);
    modbus_set_byte_timeout(ctx_, 0, 0);  // the whole reply within the response timeout
    modbus_set_error_recovery(ctx_, MODBUS_ERROR_RECOVERY_NONE);  // never sleep or reconnect inside libmodbus
}

ModbusBackend::~ModbusBackend() {
    if (state_ == BackendState::Active) deactivate();
    if (ctx_) {
        modbus_close(ctx_);
        modbus_free(ctx_);
    }
}

std::string ModbusBackend::name() const {
    // The map names what it was written for; the device, if it says, what answered.
    std::string n = "modbus://" + config_.host + ":" + std::to_string(config_.port) + " (";
    if (!config_.label.empty()) n += config_.label + "; ";
    n += "map '" + config_.map.device + "'";
    if (!deviceId_.empty()) n += "; device '" + deviceId_ + "'";
    return n + ")";
}

bool ModbusBackend::identity(RigIdentity& out) const {
    out.mapDevice = config_.map.device;
    out.mapSource = config_.map.sourceName;
    out.device = deviceId_;
    return true;
}

void ModbusBackend::readDeviceIdentification() {
    // Read Device Identification (FC43, MEI type 14), basic objects from 0: vendor name,
    // product code, revision. A device without it answers exception 01 or nothing. libmodbus
    // does not frame FC43 replies: the bytes are read here, bounded by the reply timeout.
    deviceId_.clear();
    const int sock = modbus_get_socket(ctx_);
    if (!connected_ || sock < 0) return;
    tid_ = static_cast<std::uint16_t>(tid_ + 1);
    const std::uint8_t req[] = {static_cast<std::uint8_t>(tid_ >> 8), static_cast<std::uint8_t>(tid_), 0, 0, 0, 5,
                                static_cast<std::uint8_t>(config_.map.unitId), 0x2B, 0x0E, 0x01, 0x00};
    if (send(sock, req, sizeof req, MSG_NOSIGNAL) != static_cast<ssize_t>(sizeof req)) return;
    std::uint8_t rsp[MODBUS_TCP_MAX_ADU_LENGTH];
    int n = 0, want = 7;  // the MBAP header first, then as many bytes as it announces
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(std::max(config_.replyTimeout_s, 0.05)));
    while (n < want && Clock::now() < deadline) {
        pollfd p{sock, POLLIN, 0};
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
        if (poll(&p, 1, static_cast<int>(std::max<long long>(1, left))) <= 0) continue;
        const ssize_t got = recv(sock, rsp + n, static_cast<std::size_t>(want - n), MSG_DONTWAIT);
        if (got <= 0) break;
        n += static_cast<int>(got);
        if (n >= 7 && want == 7) want = std::min<int>(sizeof rsp, 6 + ((rsp[4] << 8) | rsp[5]));
    }
    const bool ours = n == want && n >= 14 && rsp[0] == req[0] && rsp[1] == req[1] && rsp[7] == 0x2B && rsp[8] == 0x0E;
    if (!ours) {
        drain();  // an exception, or a late answer that must not meet the next transaction
        return;
    }
    int at = 14;
    for (int k = 0; k < rsp[13] && at + 2 <= n; ++k) {
        const int len = rsp[at + 1];
        if (at + 2 + len > n) break;
        std::string v(reinterpret_cast<const char*>(rsp + at + 2), static_cast<std::size_t>(len));
        v.erase(std::remove_if(v.begin(), v.end(), [](char c) { return c < 0x20 || c > 0x7E; }), v.end());
        if (!v.empty()) deviceId_ += (deviceId_.empty() ? "" : " ") + v;
        at += 2 + len;
    }
}

void ModbusBackend::setError(const char* fmt, ...) noexcept {
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(error_.data(), error_.size(), fmt, ap);
    va_end(ap);
}

bool ModbusBackend::connect(double timeout_s) noexcept {
    lastConnectAttempt_ = Clock::now();
    setTimeout(ctx_, timeout_s);  // libmodbus bounds connect() by the response timeout
    const int rc = modbus_connect(ctx_);
    setTimeout(ctx_, config_.replyTimeout_s);
    if (rc == -1) {
        setError("modbus://%s:%d: connect failed: %s", config_.host.c_str(), config_.port,
                 modbus_strerror(errno));
        return false;
    }
    connected_ = true;
    enableSent_ = -1;
    sentValid_ = false;  // what the device holds is not known until we write again
    haveDeviceTime_ = false;  // a device that restarted restarts its clock
    deviceWraps_s_ = 0.0;
    return true;
}

void ModbusBackend::disconnect() noexcept {
    if (connected_) modbus_close(ctx_);
    connected_ = false;
    enableSent_ = -1;
}

void ModbusBackend::drain() noexcept {
    const int s = modbus_get_socket(ctx_);
    if (s < 0) return;
    std::uint8_t junk[512];
    for (int i = 0; i < 16; ++i) {
        if (recv(s, junk, sizeof junk, MSG_DONTWAIT) <= 0) break;
    }
}

IoStatus ModbusBackend::fail(IoStatus st) noexcept {
    failures_.fetch_add(1, std::memory_order_relaxed);
    if (st == IoStatus::Timeout) timeouts_.fetch_add(1, std::memory_order_relaxed);
    else if (st == IoStatus::BadReply || st == IoStatus::OtherMaster) badReplies_.fetch_add(1, std::memory_order_relaxed);
    else commErrors_.fetch_add(1, std::memory_order_relaxed);
    return st;
}

IoStatus ModbusBackend::transact(std::uint8_t fc, const std::uint8_t* pdu, int pduLen,
                                 int expectData) noexcept {
    if (!connected_) return fail(IoStatus::CommError);
    lastException_ = 0;
    // MBAP header: transaction id, protocol 0, length (unit + function + data), unit id.
    tid_ = static_cast<std::uint16_t>(tid_ + 1);
    const int len = 2 + pduLen;
    req_[0] = static_cast<std::uint8_t>(tid_ >> 8);
    req_[1] = static_cast<std::uint8_t>(tid_ & 0xFF);
    req_[2] = 0;
    req_[3] = 0;
    req_[4] = static_cast<std::uint8_t>(len >> 8);
    req_[5] = static_cast<std::uint8_t>(len & 0xFF);
    req_[6] = static_cast<std::uint8_t>(config_.map.unitId);
    req_[7] = fc;
    std::memcpy(req_.data() + 8, pdu, static_cast<std::size_t>(pduLen));
    const int total = 8 + pduLen;
    const auto t0 = Clock::now();
    const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(config_.replyTimeout_s));
    transactions_.fetch_add(1, std::memory_order_relaxed);
    const int s = modbus_get_socket(ctx_);
    int sent = 0;
    while (sent < total) {
        const ssize_t n = send(s, req_.data() + sent, static_cast<std::size_t>(total - sent), MSG_NOSIGNAL);
        if (n <= 0) {
            if (n < 0 && (errno == EAGAIN || errno == EINTR) && Clock::now() < deadline) continue;
            setError("modbus://%s:%d: send failed: %s", config_.host.c_str(), config_.port,
                     n < 0 ? std::strerror(errno) : "connection closed");
            disconnect();
            return fail(IoStatus::CommError);
        }
        sent += static_cast<int>(n);
    }
    for (int attempt = 0; attempt < 64; ++attempt) {
        setTimeout(ctx_, std::chrono::duration<double>(deadline - Clock::now()).count());
        const int rc = modbus_receive_confirmation(ctx_, rsp_.data());
        if (rc == -1) {
            const int e = errno;
            if (e == ETIMEDOUT) {
                setError("modbus://%s:%d: no reply to function %u within %.1f ms", config_.host.c_str(),
                         config_.port, fc, config_.replyTimeout_s * 1e3);
                return fail(IoStatus::Timeout);
            }
            if (e == ECONNRESET || e == EPIPE || e == EBADF || e == ENOTCONN || e == ECONNREFUSED) {
                setError("modbus://%s:%d: connection lost: %s", config_.host.c_str(), config_.port,
                         modbus_strerror(e));
                disconnect();
                return fail(IoStatus::CommError);
            }
            setError("modbus://%s:%d: bad reply to function %u: %s", config_.host.c_str(), config_.port,
                     fc, modbus_strerror(e));
            drain();
            return fail(IoStatus::BadReply);
        }
        const ReplyVerdict v = checkReply(rsp_.data(), rc, req_.data(), expectData);
        switch (v.check) {
            case ReplyCheck::Ok:
                break;
            case ReplyCheck::Stale:
                staleReplies_.fetch_add(1, std::memory_order_relaxed);
                continue;
            case ReplyCheck::Short:
                setError("modbus://%s:%d: short reply (%d bytes) to function %u", config_.host.c_str(),
                         config_.port, rc, fc);
                break;
            case ReplyCheck::Foreign:
                setError("modbus://%s:%d: foreign reply (transaction %u, protocol %d, unit %d; expected %u, 0, %u)",
                         config_.host.c_str(), config_.port, v.transaction, v.protocol, v.unit, tid_, req_[6]);
                break;
            case ReplyCheck::Exception:
                lastException_ = v.exceptionCode;
                if (v.exceptionCode == 6) {
                    // A rig that serves one controlling client refuses the others' writes so.
                    setError("modbus://%s:%d: another client controls the rig: function %u refused with exception 6 "
                             "(server device busy)",
                             config_.host.c_str(), config_.port, fc);
                    return fail(IoStatus::OtherMaster);
                }
                if (fc == static_cast<std::uint8_t>(Fc::ReadWrite) && v.exceptionCode == 1) {
                    setError("modbus://%s:%d: function 23 (read/write multiple registers) answered with exception 1 "
                             "(illegal function): the device has no function 23; set \"function_23\": false in the "
                             "register map (%s) to drive it with FC16 + FC3",
                             config_.host.c_str(), config_.port, config_.map.sourceName.c_str());
                } else {
                    setError("modbus://%s:%d: function %u answered with exception %d (%s)", config_.host.c_str(),
                             config_.port, fc, v.exceptionCode, exceptionName(v.exceptionCode));
                }
                return fail(IoStatus::BadReply);  // a well-formed answer: nothing to drain
            case ReplyCheck::WrongFunction:
                setError("modbus://%s:%d: reply has function %d, expected %u", config_.host.c_str(), config_.port,
                         v.function, fc);
                break;
            case ReplyCheck::WrongLength:
                setError("modbus://%s:%d: reply to function %u carries %d data bytes (%d received), expected %d",
                         config_.host.c_str(), config_.port, fc, v.dataBytes, rc - 9, expectData);
                break;
            case ReplyCheck::NoEcho:
                setError("modbus://%s:%d: reply to function %u does not echo the request", config_.host.c_str(),
                         config_.port, fc);
                break;
        }
        if (v.check != ReplyCheck::Ok) {
            drain();
            return fail(IoStatus::BadReply);
        }
        rspLen_ = rc;
        recordRoundTrip(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count());
        return IoStatus::Ok;
    }
    setError("modbus://%s:%d: too many stale replies", config_.host.c_str(), config_.port);
    drain();
    return fail(IoStatus::BadReply);
}

IoStatus ModbusBackend::readBlock(RegisterType table) noexcept {
    const RegisterMap::Block& b = table == RegisterType::Holding ? holdingBlock_ : inputBlock_;
    if (b.count == 0) return IoStatus::Ok;
    const std::uint8_t pdu[4] = {static_cast<std::uint8_t>(b.start >> 8), static_cast<std::uint8_t>(b.start),
                                 static_cast<std::uint8_t>(b.count >> 8), static_cast<std::uint8_t>(b.count)};
    const auto fc = static_cast<std::uint8_t>(table == RegisterType::Holding ? Fc::ReadHolding : Fc::ReadInput);
    const IoStatus st = transact(fc, pdu, 4, 2 * b.count);
    if (st != IoStatus::Ok) return st;
    auto& image = table == RegisterType::Holding ? holding_ : input_;
    decodeRegisters(rsp_.data(), b.count, image.data());
    return st;
}

IoStatus ModbusBackend::writeCoil(bool on) noexcept {
    const int a = config_.map[SignalId::Enable].address;
    const std::uint8_t pdu[4] = {static_cast<std::uint8_t>(a >> 8), static_cast<std::uint8_t>(a),
                                 static_cast<std::uint8_t>(on ? 0xFF : 0x00), 0x00};
    const IoStatus st = transact(static_cast<std::uint8_t>(Fc::WriteCoil), pdu, 4, -1);
    enableSent_ = st == IoStatus::Ok ? (on ? 1 : 0) : -1;
    return st;
}

bool ModbusBackend::ensureConnected() noexcept {
    if (connected_) return true;
    const double since = std::chrono::duration<double>(Clock::now() - lastConnectAttempt_).count();
    if (since < config_.reconnectInterval_s) {
        setError("modbus://%s:%d: not connected (next attempt within %.0f ms)", config_.host.c_str(), config_.port,
                 config_.reconnectInterval_s * 1e3);
        return false;
    }
    if (!connect(std::min(config_.replyTimeout_s, 0.005))) return false;
    reconnects_.fetch_add(1, std::memory_order_relaxed);
    return true;
}

IoStatus ModbusBackend::cycle(bool withWrite) noexcept {
    if (!ensureConnected()) return fail(IoStatus::CommError);
    IoStatus st = IoStatus::Ok;
    // The sensors are no newer than the request that reads them: a loop preempted while it
    // waited for the reply gets the rig's state from before the stall.
    double sampled_s = nowSeconds();
    if (withWrite && useReadWrite_) {
        std::uint8_t pdu[9 + 2 * 128];
        const RegisterMap::Block& r = holdingBlock_;
        const RegisterMap::Block& w = writeBlock_;
        pdu[0] = static_cast<std::uint8_t>(r.start >> 8);
        pdu[1] = static_cast<std::uint8_t>(r.start);
        pdu[2] = static_cast<std::uint8_t>(r.count >> 8);
        pdu[3] = static_cast<std::uint8_t>(r.count);
        pdu[4] = static_cast<std::uint8_t>(w.start >> 8);
        pdu[5] = static_cast<std::uint8_t>(w.start);
        pdu[6] = static_cast<std::uint8_t>(w.count >> 8);
        pdu[7] = static_cast<std::uint8_t>(w.count);
        pdu[8] = static_cast<std::uint8_t>(2 * w.count);
        for (int i = 0; i < w.count; ++i) {
            pdu[9 + 2 * i] = static_cast<std::uint8_t>(outputs_[static_cast<std::size_t>(i)] >> 8);
            pdu[10 + 2 * i] = static_cast<std::uint8_t>(outputs_[static_cast<std::size_t>(i)] & 0xFF);
        }
        st = transact(static_cast<std::uint8_t>(Fc::ReadWrite), pdu, 9 + 2 * w.count, 2 * r.count);
        if (st == IoStatus::Ok) decodeRegisters(rsp_.data(), r.count, holding_.data());
        sentValid_ = st == IoStatus::Ok;
        if (sentValid_) sent_ = outputs_;
    } else {
        if (withWrite) {
            std::uint8_t pdu[5 + 2 * 128];
            const RegisterMap::Block& w = writeBlock_;
            pdu[0] = static_cast<std::uint8_t>(w.start >> 8);
            pdu[1] = static_cast<std::uint8_t>(w.start);
            pdu[2] = static_cast<std::uint8_t>(w.count >> 8);
            pdu[3] = static_cast<std::uint8_t>(w.count);
            pdu[4] = static_cast<std::uint8_t>(2 * w.count);
            for (int i = 0; i < w.count; ++i) {
                pdu[5 + 2 * i] = static_cast<std::uint8_t>(outputs_[static_cast<std::size_t>(i)] >> 8);
                pdu[6 + 2 * i] = static_cast<std::uint8_t>(outputs_[static_cast<std::size_t>(i)] & 0xFF);
            }
            st = transact(static_cast<std::uint8_t>(Fc::WriteMultiple), pdu, 5 + 2 * w.count, -1);
            sampled_s = nowSeconds();
            sentValid_ = st == IoStatus::Ok;
            if (sentValid_) sent_ = outputs_;
        }
        if (st == IoStatus::Ok) st = readBlock(RegisterType::Holding);
        if (st == IoStatus::Ok) st = readBlock(RegisterType::Input);
    }
    if (st != IoStatus::Ok) return st;
    decodeSensors(sampled_s);
    if (config_.map.has(SignalId::Status) && (status_ & config_.map[SignalId::Status].faultMask) != 0) {
        deviceFaults_.fetch_add(1, std::memory_order_relaxed);
        setError("modbus://%s:%d: device status word 0x%04x has fault bits 0x%04x", config_.host.c_str(),
                 config_.port, status_, status_ & config_.map[SignalId::Status].faultMask);
        return IoStatus::DeviceFault;
    }
    return IoStatus::Ok;
}

void ModbusBackend::decodeSensors(double t) noexcept {
    const RegisterMap& m = config_.map;
    auto value = [&](SignalId id) {
        const SignalMap& s = m[id];
        const bool holding = s.type == RegisterType::Holding;
        const RegisterMap::Block& b = holding ? holdingBlock_ : inputBlock_;
        const std::uint16_t* img = (holding ? holding_.data() : input_.data()) + (s.address - b.start);
        return std::pair<double, const std::uint16_t*>(s.toEngineering(s.decode(img)), img);
    };
    const double reply = nowSeconds();
    if (m.has(SignalId::SampleTime)) t = deviceSampleTime(value(SignalId::SampleTime).first, t, reply);
    last_.position_m = value(SignalId::Position).first;
    last_.p1_Pa = value(SignalId::P1).first;
    last_.p2_Pa = value(SignalId::P2).first;
    last_.ps_Pa = value(SignalId::Ps).first;
    if (m.has(SignalId::Velocity)) {
        last_.velocity_m_s = value(SignalId::Velocity).first;
    } else {
        // Backward difference of the position with a first-order filter (MODEL.md section 7).
        if (haveVelocityHistory_ && t > lastSampleTime_s_) {
            const double dt = t - lastSampleTime_s_;
            const double raw = (last_.position_m - lastPosition_m_) / dt;
            const double a = dt / (config_.velocityFilter_s + dt);
            velocityEstimate_ += a * (raw - velocityEstimate_);
        }
        haveVelocityHistory_ = true;
        last_.velocity_m_s = velocityEstimate_;
    }
    lastSampleTime_s_ = t;
    lastReplyTime_s_ = reply;
    lastPosition_m_ = last_.position_m;
    if (m.has(SignalId::Status)) status_ = *value(SignalId::Status).second;
    last_.deviceStatus = status_;  // with the reading: a device-fault trip names its bits
}

double ModbusBackend::deviceSampleTime(double device_s, double request_s, double reply_s) noexcept {
    // A counter wraps after its span (a uint32 of microseconds: 71.6 min).
    const SignalMap& s = config_.map[SignalId::SampleTime];
    const double span = std::fabs(s.eng1 - s.eng0);
    if (haveDeviceTime_ && device_s + 0.5 * span < lastDevice_s_) deviceWraps_s_ += span;
    lastDevice_s_ = device_s;
    const double d = device_s + deviceWraps_s_;
    // The device sampled after the request went out: our clock minus its clock is at least
    // request - d for every sample. The largest such bound, relaxed by 100 ppm of the time
    // since (clock drift), maps its times onto ours as exactly as the quickest round trip.
    const double bound = request_s - d;
    deviceOffset_s_ = haveDeviceTime_ ? std::max(deviceOffset_s_ - 1e-4 * (request_s - deviceOffsetAt_s_), bound)
                                      : bound;
    deviceOffsetAt_s_ = request_s;
    haveDeviceTime_ = true;
    return std::clamp(d + deviceOffset_s_, request_s, reply_s);
}

IoStatus ModbusBackend::read(double t_s, model::Measurement& out) noexcept {
    if (state_ != BackendState::Active) {
        setError("modbus backend is %s", stateText(state_));
        return IoStatus::NotActive;
    }
    const double entered_s = nowSeconds();
    IoStatus st = fresh_ ? lastStatus_ : cycle(false);
    fresh_ = false;
    // The loop stalled after the reply came (preempted between its write and this read):
    // sample again rather than act on values from before the stall. The re-read counts the age
    // from the reply, not the request: a slow rig's reply is as old as its round trip however
    // often it is read, and a re-read would only add another slow transaction (a rig that
    // cannot keep the period is the supervisor's loop-overload trip). Once at most. The time
    // stamp, though, is the request's (below).
    if (st == IoStatus::Ok && nowSeconds() - lastReplyTime_s_ > config_.maxSampleAge_s) {
        sampleRereads_.fetch_add(1, std::memory_order_relaxed);
        st = cycle(false);
    }
    out = last_;  // on a failure: the last good values (the supervisor decides)
    // A sample is stamped with the device's time stamp (sample_time) on the caller's clock (t_s
    // at entered_s), or without one with the time its request went out: a read-ahead sample,
    // requested by the last write(), lies before t_s, by a period or by however long this
    // thread stalled between that request and decoding its reply; the runner books the row at
    // that time, so the stall is not taken for a tracking error. A sample read inside this call
    // lies after t_s. (Without a time stamp: the device samples somewhere between request and
    // reply; the request is the bound a stalled client cannot move, a slow device can.)
    out.t_s = st == IoStatus::Ok ? t_s + (lastSampleTime_s_ - entered_s) : t_s;
    return st;
}

IoStatus ModbusBackend::write(const model::ActuatorCommands& cmd) noexcept {
    if (state_ != BackendState::Active) {
        setError("modbus backend is %s", stateText(state_));
        return IoStatus::NotActive;
    }
    const RegisterMap& m = config_.map;
    const bool on = cmd.enable;
    auto put = [&](SignalId id, double raw) {
        const SignalMap& s = m[id];
        if (!s.present || s.type != RegisterType::Holding) return;
        s.encode(raw, outputs_.data() + (s.address - writeBlock_.start));
    };
    put(SignalId::Valve, m[SignalId::Valve].toRaw(on ? cmd.valve_V : 0.0));
    put(SignalId::Prv, m[SignalId::Prv].toRaw(on ? cmd.prv_V : 0.0));
    heartbeat_ = static_cast<std::uint16_t>(heartbeat_ + 1);
    put(SignalId::Heartbeat, heartbeat_);
    put(SignalId::Enable, on ? 1.0 : 0.0);
    if (!ensureConnected()) {
        lastStatus_ = fail(IoStatus::CommError);
        fresh_ = true;
        return lastStatus_;
    }
    const bool coilChange = enableIsCoil_ && enableSent_ != (on ? 1 : 0);
    IoStatus st = IoStatus::Ok;
    if (!on) {
        st = writeSafeOutput(coilChange);
    } else {
        st = cycle(true);
        if (coilChange && st == IoStatus::Ok) st = writeCoil(true);  // the commands first, then the enable
        // After the cycle, not before it: an extra transaction ahead of the FC23 would move
        // the sample's request time (the row's time stamp) by a round trip every check.
        if (st == IoStatus::Ok) st = checkOutputsReadBack();
    }
    lastStatus_ = st;
    fresh_ = true;
    return st;
}

IoStatus ModbusBackend::writeSafeOutput(bool coilChange) noexcept {
    // The enable coil off first, then the centred commands, the second whatever the first did:
    // a coil write that timed out must not leave the valve register at its last command.
    const IoStatus coil = coilChange ? writeCoil(false) : IoStatus::Ok;
    std::array<char, 256> coilError{};
    if (coil != IoStatus::Ok) std::snprintf(coilError.data(), coilError.size(), "%s", errorDetail());
    const IoStatus commands = cycle(true);
    if (coil == IoStatus::Ok) return commands;
    if (coil == IoStatus::OtherMaster) {  // the rig serves another client: that is the news, once
        setError("%s: %s", address_.c_str(), coilError.data());
        return coil;
    }
    if (commands == IoStatus::Ok || commands == IoStatus::DeviceFault) {
        setError("%s: safe output: the enable coil off failed (%s: %s); the valve and PRV commands at 0 were written",
                 address_.c_str(), statusText(coil), coilError.data());
        return coil;
    }
    std::array<char, 256> commandError{};
    std::snprintf(commandError.data(), commandError.size(), "%s", errorDetail());
    setError("%s: safe output: the enable coil off failed (%s: %s); the valve and PRV commands at 0 failed (%s: %s)",
             address_.c_str(), statusText(coil), coilError.data(), statusText(commands), commandError.data());
    return commands;
}

const char* ModbusBackend::errorDetail() const noexcept {
    const std::size_t n = address_.size();
    if (std::strncmp(error_.data(), address_.c_str(), n) == 0 && error_[n] == ':' && error_[n + 1] == ' ') {
        return error_.data() + n + 2;
    }
    return error_.data();
}

void ModbusBackend::recordRoundTrip(std::int64_t ns) noexcept {
    roundTrip_.record(ns);
    const std::uint64_t k = roundTripsRecorded_.load(std::memory_order_relaxed);
    recentRoundTrips_ns_[k % recentRoundTrips_ns_.size()].store(ns, std::memory_order_relaxed);
    roundTripsRecorded_.store(k + 1, std::memory_order_release);
}

IoStatus ModbusBackend::readOutputs(std::uint16_t* out) noexcept {
    const RegisterMap::Block& b = writeBlock_;
    const std::uint8_t pdu[4] = {static_cast<std::uint8_t>(b.start >> 8), static_cast<std::uint8_t>(b.start),
                                 static_cast<std::uint8_t>(b.count >> 8), static_cast<std::uint8_t>(b.count)};
    const IoStatus st = transact(static_cast<std::uint8_t>(Fc::ReadHolding), pdu, 4, 2 * b.count);
    if (st == IoStatus::Ok) decodeRegisters(rsp_.data(), b.count, out);
    // A device that keeps its outputs write-only (illegal function or address) cannot be checked.
    if (st == IoStatus::BadReply && (lastException_ == 1 || lastException_ == 2)) outputsReadable_ = false;
    return st;
}

IoStatus ModbusBackend::checkOutputsReadBack() noexcept {
    if (!(config_.masterCheckInterval_s > 0.0) || !sentValid_ || !outputsReadable_ || writeBlock_.count == 0) {
        return IoStatus::Ok;
    }
    const double now = nowSeconds();
    if (now - lastMasterCheck_s_ < config_.masterCheckInterval_s) return IoStatus::Ok;
    lastMasterCheck_s_ = now;
    // Just after this cycle's write: the registers hold what we wrote, unless another client
    // has written them since (a master writing as often as we do is caught within a few checks).
    // A check that fails is counted (stats) but does not fail the cycle: its sample is good.
    std::array<std::uint16_t, 128> held{};
    if (readOutputs(held.data()) != IoStatus::Ok) return IoStatus::Ok;
    for (int i = 0; i < writeBlock_.count; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (held[k] == sent_[k]) continue;
        const char* what = "no signal";
        for (SignalId id : {SignalId::Valve, SignalId::Prv, SignalId::Heartbeat, SignalId::Enable}) {
            const SignalMap& m = config_.map[id];
            if (m.present && m.type == RegisterType::Holding && writeBlock_.start + i >= m.address &&
                writeBlock_.start + i < m.address + m.width()) {
                what = signalName(id);
            }
        }
        setError("%s: another client writes the rig's outputs: holding register %d (%s) reads 0x%04x, this console "
                 "wrote 0x%04x",
                 address_.c_str(), writeBlock_.start + i, what, static_cast<unsigned>(held[k]),
                 static_cast<unsigned>(sent_[k]));
        return fail(IoStatus::OtherMaster);
    }
    return IoStatus::Ok;
}

void ModbusBackend::refuseIfAnotherMasterRuns() {
    const SignalMap& hb = config_.map[SignalId::Heartbeat];
    if (!(config_.masterCheckInterval_s > 0.0) || !hb.present || hb.type != RegisterType::Holding) return;
    // A master writes its heartbeat every cycle: two reads 50 ms apart that differ mean a live
    // one (a rig that does not arbitrate would take both consoles' commands).
    std::array<std::uint16_t, 128> first{}, second{};
    if (readOutputs(first.data()) != IoStatus::Ok) return;  // nothing to judge by; the activation goes on
    struct timespec ts{0, 50'000'000};
    nanosleep(&ts, nullptr);
    if (readOutputs(second.data()) != IoStatus::Ok) return;
    const auto at = static_cast<std::size_t>(hb.address - writeBlock_.start);
    if (first[at] == second[at]) return;
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "another client writes the rig's outputs: its heartbeat (holding register %d) went from %u to %u "
                  "within 50 ms without this console",
                  hb.address, static_cast<unsigned>(first[at]), static_cast<unsigned>(second[at]));
    disconnect();
    state_ = BackendState::Error;
    throw std::runtime_error(address_ + ": " + statusText(IoStatus::OtherMaster) + ": " + buf + "; " +
                             kOtherMasterAdvice);
}

void ModbusBackend::activate() {
    if (!connected_ && !connect(config_.connectTimeout_s)) {
        state_ = BackendState::Error;
        throw std::runtime_error(error_.data());
    }
    state_ = BackendState::Active;
    readDeviceIdentification();
    refuseIfAnotherMasterRuns();
    // Safe output with the enable off; a rig with a latched fault (its watchdog) clears it on
    // the enable's falling edge. Wait for a clean status word.
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(config_.connectTimeout_s));
    IoStatus st = IoStatus::CommError;
    enableSent_ = -1;
    while (Clock::now() < until) {
        st = write({0.0, 0.0, false});
        if (st == IoStatus::Ok) break;
        // Illegal function: the device will not learn it by being asked again.
        if (st == IoStatus::BadReply && lastException_ == 1) break;
        if (st == IoStatus::OtherMaster) break;  // nor will another client's run end for asking
        if (st == IoStatus::CommError && !connected_) connect(0.05);
        struct timespec ts{0, 2'000'000};
        nanosleep(&ts, nullptr);
    }
    if (st != IoStatus::Ok) {
        // Once "modbus://HOST:PORT", once "activation failed" (the caller says that).
        std::string why = std::string(statusText(st)) + ": " + errorDetail();
        if (st == IoStatus::OtherMaster) why += std::string("; ") + kOtherMasterAdvice;
        if (st == IoStatus::DeviceFault) {
            // Off the fast path: the status word's set bits by the map's names, and their remedies.
            if (const auto sw = config_.map.statusMeaning()) {
                why = "device fault: " + sw->describe(status_);
                for (const std::string& r : sw->remedies(status_)) why += "; " + r;
            }
        }
        disconnect();
        state_ = BackendState::Error;
        throw std::runtime_error(address_ + ": " + why);
    }
    fresh_ = false;  // the runner's first read() takes a fresh sample
    haveVelocityHistory_ = false;
    velocityEstimate_ = 0.0;
    error_[0] = '\0';
}

void ModbusBackend::deactivate() {
    if (state_ == BackendState::Active && connected_) write({0.0, 0.0, false});
    disconnect();
    state_ = BackendState::Inactive;
}

ModbusStats ModbusBackend::stats() const noexcept {
    ModbusStats s;
    s.transactions = transactions_.load(std::memory_order_relaxed);
    s.failures = failures_.load(std::memory_order_relaxed);
    s.timeouts = timeouts_.load(std::memory_order_relaxed);
    s.commErrors = commErrors_.load(std::memory_order_relaxed);
    s.badReplies = badReplies_.load(std::memory_order_relaxed);
    s.staleReplies = staleReplies_.load(std::memory_order_relaxed);
    s.sampleRereads = sampleRereads_.load(std::memory_order_relaxed);
    s.reconnects = reconnects_.load(std::memory_order_relaxed);
    s.deviceFaults = deviceFaults_.load(std::memory_order_relaxed);
    s.roundTrip = roundTrip_.stats();
    // The recent ones: a median and a maximum of at most kRecentRoundTrips values, on the stack.
    const std::uint64_t recorded = roundTripsRecorded_.load(std::memory_order_acquire);
    const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(recorded, recentRoundTrips_ns_.size()));
    std::array<std::int64_t, LinkStats::kRecentRoundTrips> v{};
    for (std::size_t i = 0; i < n; ++i) v[i] = recentRoundTrips_ns_[i].load(std::memory_order_relaxed);
    if (n > 0) {
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n / 2), v.begin() + static_cast<std::ptrdiff_t>(n));
        s.recentRoundTripP50_s = static_cast<double>(v[n / 2]) * 1e-9;
        s.recentRoundTripMax_s = static_cast<double>(*std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n))) * 1e-9;
    }
    s.recentRoundTrips = static_cast<int>(n);
    return s;
}

bool ModbusBackend::linkStats(LinkStats& out) const noexcept {
    const ModbusStats s = stats();
    out.transactions = s.transactions;
    out.failures = s.failures;
    out.timeouts = s.timeouts;
    out.commErrors = s.commErrors;
    out.badReplies = s.badReplies;
    out.staleReplies = s.staleReplies;
    out.sampleRereads = s.sampleRereads;
    out.reconnects = s.reconnects;
    out.deviceFaults = s.deviceFaults;
    out.roundTripP50_s = s.roundTrip.p50_s;
    out.roundTripP99_s = s.roundTrip.p99_s;
    out.roundTripP999_s = s.roundTrip.p999_s;
    out.roundTripMax_s = s.roundTrip.max_s;
    out.roundTripMean_s = s.roundTrip.mean_s;
    out.recentRoundTrips = s.recentRoundTrips;
    out.recentRoundTripP50_s = s.recentRoundTripP50_s;
    out.recentRoundTripMax_s = s.recentRoundTripMax_s;
    return true;
}

void ModbusBackend::resetStats() noexcept {
    for (auto* a : {&transactions_, &failures_, &timeouts_, &commErrors_, &badReplies_, &staleReplies_, &sampleRereads_,
                    &reconnects_, &deviceFaults_}) {
        a->store(0);
    }
    roundTrip_.reset();
    roundTripsRecorded_.store(0);
}

}  // namespace ehss::rig
