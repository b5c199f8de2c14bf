// Interoperability of the Modbus path with third-party tools, and robustness of the driver:
// mbpoll reads the virtual rig's sensor registers consistently with the plant; the driver
// works against a pymodbus 3.0 server (both the FC23 map and an input-register map); a raw
// TCP server answering with junk never crashes the client, which recovers when the server
// answers properly again. Loopback only, free ports, bounded waits.
#include <QElapsedTimer>
#include <QtTest>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "RigTestSupport.h"
#include "model/Parameters.h"
#include "model/PlantParams.h"
#include "rig/ModbusBackend.h"

using namespace ehss;
using namespace ehss::rigtest;
using rig::IoStatus;
using rig::SignalId;

namespace {

nlohmann::json defaultMapJson() {
    std::ifstream in(EHSS_SOURCE_DIR "/resources/register-maps/virtual-rig.json");
    return nlohmann::json::parse(in);
}

// These tests check the protocol, not timing: a reply timeout that a loaded machine (two busy
// processes beside the test, 100 ms freezes) never reaches with a good reply. What a timeout
// does is tested with replies later than it ("silence", "late reply").
constexpr double kReplyTimeout_s = 0.5;

// A raw Modbus TCP server: answers the first `good` requests properly (zeros), then `junk`
// requests in the given way ("late reply": lateMs late), then properly again. One connection
// at a time.
class JunkServer {
public:
    JunkServer(QString mode, int good, int junk, int lateMs = 0)
        : mode_(std::move(mode)), good_(good), junk_(junk), lateMs_(lateMs) {
        fd_ = socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        a.sin_port = 0;
        bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
        listen(fd_, 4);
        socklen_t len = sizeof a;
        getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
        port_ = ntohs(a.sin_port);
        thread_ = std::thread([this] { serve(); });
    }
    ~JunkServer() {
        stop_.store(true);
        thread_.join();
        ::close(fd_);
    }
    int port() const { return port_; }
    // Every request received so far (MBAP header and PDU), in order.
    std::vector<std::vector<std::uint8_t>> requests() const {
        std::lock_guard<std::mutex> lock(mutex_);
        return requests_;
    }

private:
    static bool readN(int c, std::uint8_t* buf, int n, std::atomic<bool>& stop) {
        int got = 0;
        while (got < n && !stop.load()) {
            pollfd p{c, POLLIN, 0};
            if (poll(&p, 1, 50) <= 0) continue;
            const ssize_t r = recv(c, buf + got, static_cast<std::size_t>(n - got), 0);
            if (r <= 0) return false;
            got += static_cast<int>(r);
        }
        return got == n;
    }
    static std::vector<std::uint8_t> goodReply(const std::uint8_t* q) {
        const int fc = q[7];
        std::vector<std::uint8_t> r;
        r.reserve(300);
        for (int i = 0; i < 8; ++i) r.push_back(q[i]);
        if (fc == 3 || fc == 4 || fc == 23) {
            const int n = (q[10] << 8) | q[11];
            r.push_back(static_cast<std::uint8_t>(2 * n));
            for (int i = 0; i < 2 * n; ++i) r.push_back(0);
        } else {
            for (int i = 8; i < 12; ++i) r.push_back(q[i]);  // FC5 / FC16 echo
        }
        const int len = static_cast<int>(r.size()) - 6;
        r[4] = static_cast<std::uint8_t>(len >> 8);
        r[5] = static_cast<std::uint8_t>(len);
        return r;
    }
    void serve() {
        std::mt19937 rng(42);
        int served = 0;
        while (!stop_.load()) {
            pollfd p{fd_, POLLIN, 0};
            if (poll(&p, 1, 50) <= 0) continue;
            const int c = accept(fd_, nullptr, nullptr);
            if (c < 0) continue;
            std::uint8_t q[300];
            while (!stop_.load()) {
                if (!readN(c, q, 7, stop_)) break;
                const int len = (q[4] << 8) | q[5];
                if (len < 2 || len > 254 || !readN(c, q + 7, len - 1, stop_)) break;
                {
                    std::lock_guard<std::mutex> lock(mutex_);
                    requests_.emplace_back(q, q + 6 + len);
                }
                auto r = goodReply(q);
                const bool junk = served >= good_ && served < good_ + junk_;
                ++served;
                if (!junk) {
                    send(c, r.data(), r.size(), MSG_NOSIGNAL);
                    continue;
                }
                if (mode_ == "random bytes") {
                    std::vector<std::uint8_t> b(40);
                    for (auto& x : b) x = static_cast<std::uint8_t>(rng());
                    send(c, b.data(), b.size(), MSG_NOSIGNAL);
                } else if (mode_ == "short reply") {
                    send(c, r.data(), 5, MSG_NOSIGNAL);
                } else if (mode_ == "wrong transaction id") {
                    r[0] ^= 0x55;
                    send(c, r.data(), r.size(), MSG_NOSIGNAL);
                } else if (mode_ == "wrong function") {
                    r[7] = 0x11;
                    send(c, r.data(), r.size(), MSG_NOSIGNAL);
                } else if (mode_ == "byte count mismatch") {
                    if (r.size() > 9) r[8] = static_cast<std::uint8_t>(r[8] - 2);
                    r.resize(r.size() - 2);
                    send(c, r.data(), r.size(), MSG_NOSIGNAL);
                } else if (mode_ == "exception") {
                    r.resize(9);
                    r[5] = 3;
                    r[7] |= 0x80;
                    r[8] = 2;
                    send(c, r.data(), r.size(), MSG_NOSIGNAL);
                } else if (mode_ == "oversized") {
                    r.resize(9);
                    r[4] = 0xFF;
                    r[5] = 0xFF;
                    r[8] = 250;
                    std::vector<std::uint8_t> fill(300, 0xAB);
                    r.insert(r.end(), fill.begin(), fill.end());
                    send(c, r.data(), r.size(), MSG_NOSIGNAL);
                } else if (mode_ == "late reply") {
                    std::this_thread::sleep_for(std::chrono::milliseconds(lateMs_));
                    send(c, r.data(), r.size(), MSG_NOSIGNAL);
                } else if (mode_ == "close") {
                    break;
                }  // "silence": nothing
            }
            ::close(c);
        }
    }

    QString mode_;
    int good_, junk_, lateMs_;
    int fd_ = -1;
    int port_ = 0;
    std::atomic<bool> stop_{false};
    std::thread thread_;
    mutable std::mutex mutex_;
    std::vector<std::vector<std::uint8_t>> requests_;
};

rig::ModbusBackendConfig configFor(int port, const rig::RegisterMap& map = rig::RegisterMap::defaultMap()) {
    rig::ModbusBackendConfig c;
    c.port = port;
    c.map = map;
    c.connectTimeout_s = 2.0;
    c.replyTimeout_s = kReplyTimeout_s;
    // These tests count requests (the junk server answers request N with junk): a late read
    // must not add one. The re-read of late samples is tested in tst_modbus_rig, the master
    // checks (output read-back, the heartbeat watched at activation) in tst_modbus_rig.
    c.maxSampleAge_s = 10.0;
    c.masterCheckInterval_s = 0.0;
    return c;
}

}  // namespace

class TestModbusInterop : public QObject {
    Q_OBJECT
private slots:
    void mbpollReadsTheSensors() {
        auto rigProc = startRig({"--noise-lsb", "0", "--supply", "load_sensing"});
        QThread::msleep(300);
        QProcess mb;
        mb.start("mbpoll", {"-m", "tcp", "-a", "1", "-r", "1", "-c", "6", "-t", "4", "-1", "-p",
                            QString::number(rigProc.port()), "127.0.0.1"});
        QVERIFY(mb.waitForFinished(10000));
        QCOMPARE(mb.exitCode(), 0);
        const QString out = QString::fromUtf8(mb.readAllStandardOutput());
        const QRegularExpression re("\\[(\\d+)\\]:\\s+(\\d+)");
        std::vector<double> raw(7, -1.0);
        for (auto it = re.globalMatch(out); it.hasNext();) {
            const auto m = it.next();
            const int ref = m.captured(1).toInt();
            if (ref >= 1 && ref <= 6) raw[static_cast<std::size_t>(ref)] = m.captured(2).toDouble();
        }
        for (int r = 1; r <= 6; ++r) QVERIFY2(raw[static_cast<std::size_t>(r)] >= 0, qPrintable(out));
        const rig::RegisterMap map = rig::RegisterMap::defaultMap();
        auto eng = [&](SignalId id, double v) {
            const auto& s = map[id];
            std::uint16_t reg = static_cast<std::uint16_t>(v);
            return s.toEngineering(s.decode(&reg));
        };
        const double x = eng(SignalId::Position, raw[1]);
        const double v = eng(SignalId::Velocity, raw[2]);
        const double p1 = eng(SignalId::P1, raw[3]);
        const double p2 = eng(SignalId::P2, raw[4]);
        const double ps = eng(SignalId::Ps, raw[5]);
        qInfo("mbpoll: x %.2f mm, v %.2f mm/s, p1 %.2f bar, p2 %.2f bar, ps %.2f bar, status %g", x * 1e3, v * 1e3,
              p1 / 1e5, p2 / 1e5, ps / 1e5, raw[6]);
        const model::ParameterSet params;
        const auto plant = model::PlantParams::fromSet(params);
        // At rest with the enable off: the load-sensing pump holds its margin p_m (14 bar) to
        // within 2 LSB (0.015 bar); the piston is near its start (50 mm; leakage lets it creep a
        // few tenths of a mm); the force balance of eq (4) holds within the Coulomb friction
        // (50 N) plus quantisation (~1 N).
        QVERIFY(std::fabs(ps - params.get("supply.p_margin")) < 0.016e5);
        QVERIFY(std::fabs(x - 0.05) < 2e-3);
        QVERIFY(std::fabs(v) < 2e-3);
        QVERIFY2(std::fabs(p1 * plant.A1 - p2 * plant.A2 - plant.loadForce) < 55.0,
                 qPrintable(QString::number(p1 * plant.A1 - p2 * plant.A2 - plant.loadForce)));
        QCOMPARE(static_cast<int>(raw[6]) & (rig::kStatusEnabled | rig::kStatusWatchdog), 0);
    }

    void pymodbusServer_data() {
        QTest::addColumn<bool>("inputRegisters");
        QTest::newRow("holding registers, function 23") << false;
        QTest::newRow("input registers, functions 4 + 16") << true;
    }
    void pymodbusServer() {
        QFETCH(bool, inputRegisters);
        if (!QFile::exists("/usr/bin/python3")) QSKIP("/usr/bin/python3 with python3-pymodbus is not installed");
        ServerProcess py("/usr/bin/python3", {EHSS_SOURCE_DIR "/tests/rig/pymodbus_server.py"});
        auto j = defaultMapJson();
        if (inputRegisters) {
            for (const char* s : {"position", "velocity", "p1", "p2", "ps", "status"}) j["signals"][s]["type"] = "input";
        }
        const auto map = rig::RegisterMap::fromJson(j, "test map");
        QCOMPARE(map.supportsReadWrite(), !inputRegisters);
        // Protocol interop, not timing: configFor's generous reply timeout.
        rig::ModbusBackend b(configFor(py.port(), map));
        b.activate();
        model::Measurement y;
        QCOMPARE(b.read(0.0, y), IoStatus::Ok);
        // The script's fixed image: 20000 -> 200 mm, -1000 -> -31.25 mm/s, 16380 -> 125 bar,
        // 8190 -> 62.5 bar, 3276 -> 25 bar (scalings of the default map).
        QCOMPARE(y.position_m, 0.2);
        QCOMPARE(y.velocity_m_s, -0.03125);
        QCOMPARE(y.p1_Pa, 125e5);
        QCOMPARE(y.p2_Pa, 62.5e5);
        QCOMPARE(y.ps_Pa, 25e5);
        for (int i = 0; i < 5; ++i) QCOMPARE(b.write({1.0, 2.0, true}), IoStatus::Ok);
        QCOMPARE(b.read(0.001, y), IoStatus::Ok);
        Monitor mon(py.port());
        const auto regs = mon.readHolding(16, 3);
        QCOMPARE(regs.size(), std::size_t{3});
        QCOMPARE(regs[0], 3200);  // 1 V of [-10, 10] V on [-32000, 32000]
        QCOMPARE(regs[1], 6400);  // 2 V of [0, 10] V on [0, 32000]
        QVERIFY(regs[2] >= 6);    // heartbeat: one per write (activation wrote one)
        const auto st = b.stats();
        QCOMPARE(st.failures, std::uint64_t{0});
        b.deactivate();
    }

    void junkNeverCrashesTheClient_data() {
        QTest::addColumn<QString>("mode");
        for (const char* m : {"random bytes", "short reply", "wrong transaction id", "wrong function",
                              "byte count mismatch", "exception", "oversized", "silence", "close"}) {
            QTest::newRow(m) << QString(m);
        }
    }
    void junkNeverCrashesTheClient() {
        QFETCH(QString, mode);
        // Activation takes 4 requests (device identification FC43, which this server answers
        // with a short echo the client ignores, coil off, FC23, FC3 of the first read); then junk.
        JunkServer server(mode, 4, 4);
        rig::ModbusBackend b(configFor(server.port()));
        b.activate();
        model::Measurement y;
        QCOMPARE(b.read(0.0, y), IoStatus::Ok);
        int failures = 0;
        bool recovered = false;
        for (int cycle = 0; cycle < 200 && !recovered; ++cycle) {
            const IoStatus w = b.write({0.5, 1.0, false});
            const IoStatus r = b.read(cycle * 1e-3, y);
            QCOMPARE(r, w);  // read() reports the transaction of the write
            if (r == IoStatus::Ok && failures > 0) recovered = true;
            else if (r != IoStatus::Ok) {
                ++failures;
                QVERIFY2(r == IoStatus::Timeout || r == IoStatus::BadReply || r == IoStatus::CommError,
                         rig::statusText(r));
                QVERIFY(std::strlen(b.lastError()) > 0);
            }
            QThread::msleep(5);  // lets a reconnect interval pass after "close"
        }
        qInfo("%s: %d failed cycles, last error: %s", qPrintable(mode), failures, b.lastError());
        QVERIFY(failures >= 1);
        QVERIFY2(recovered, b.lastError());
    }

    void lateReplyIsSkippedNotTaken() {
        // The reply to request 5 (after FC43, coil off, FC23, FC3) arrives 1.5 s late, after its
        // 0.5 s timeout: that cycle times out; the next skips the stale reply by its transaction
        // id and takes its own.
        JunkServer server("late reply", 4, 1, 1500);
        rig::ModbusBackend b(configFor(server.port()));
        b.activate();
        model::Measurement y;
        QCOMPARE(b.read(0.0, y), IoStatus::Ok);
        QCOMPARE(b.write({0.0, 0.0, false}), IoStatus::Timeout);  // the server answers after 1.5 s
        QThread::msleep(1200);  // the late reply is on its way or in
        QCOMPARE(b.write({0.0, 0.0, false}), IoStatus::Ok);
        QCOMPARE(b.stats().staleReplies, std::uint64_t{1});
    }

    void safeOutputIsWrittenWhenTheCoilWriteTimesOut() {
        // Issue 20 item 13: the enable coil's off write times out (the server never answers
        // request 7); the centred valve and PRV commands must still be written (FC23, request
        // 8), not skipped with the valve register left at its last command, and both named.
        // Requests: FC43, coil off, FC23, FC3 (activation, first read); FC23 + coil on (enable);
        // coil off (silent), FC23.
        JunkServer server("silence", 6, 1);
        rig::ModbusBackend b(configFor(server.port()));
        b.activate();
        model::Measurement y;
        QCOMPARE(b.read(0.0, y), IoStatus::Ok);
        QCOMPARE(b.write({1.0, 2.0, true}), IoStatus::Ok);
        QCOMPARE(b.read(0.0, y), IoStatus::Ok);
        const IoStatus st = b.write({1.0, 2.0, false});
        qInfo("%s: %s", rig::statusText(st), b.lastError());
        QCOMPARE(st, IoStatus::Timeout);
        const QString err(b.lastError());
        QVERIFY2(err.contains("safe output: the enable coil off failed (timeout: no reply to function 5 within") &&
                     err.contains("the valve and PRV commands at 0 were written"),
                 b.lastError());
        const auto reqs = server.requests();
        QCOMPARE(reqs.size(), std::size_t{8});
        const rig::RegisterMap& map = rig::RegisterMap::defaultMap();
        const int wstart = map.writeBlock().start;
        auto written = [&](const std::vector<std::uint8_t>& q, rig::SignalId id) {
            const int at = 17 + 2 * (map[id].address - wstart);  // FC23: write data after the byte count
            return (q[static_cast<std::size_t>(at)] << 8) | q[static_cast<std::size_t>(at) + 1];
        };
        QCOMPARE(int(reqs[4][7]), 23);
        QVERIFY(written(reqs[4], rig::SignalId::Valve) != 0);  // 1 V: raw 3200
        QCOMPARE(int(reqs[6][7]), 5);
        QCOMPARE(int(reqs[6][10]), 0x00);  // coil off
        QCOMPARE(int(reqs[7][7]), 23);
        QCOMPARE(written(reqs[7], rig::SignalId::Valve), 0);  // the valve centred
        QCOMPARE(written(reqs[7], rig::SignalId::Prv), 0);
        // The coil off is attempted again at the next write (its state is unknown).
        QCOMPARE(b.write({0.0, 0.0, false}), IoStatus::Ok);
        const auto again = server.requests();
        QCOMPARE(int(again[8][7]), 5);
    }

    void deviceWithoutFunction23_data() {
        QTest::addColumn<bool>("function23");
        QTest::newRow("map with FC23: refused at once, naming the map option") << true;
        QTest::newRow("map with \"function_23\": false: FC16 + FC3") << false;
    }
    void deviceWithoutFunction23() {
        // Issue 20 item 17: a device without function 23 answers exception 01; the console
        // retried it for the whole connect timeout (445 times) and refused without saying why.
        QFETCH(bool, function23);
        auto rigProc = startRig({"--no-fc23", "--noise-lsb", "0"});
        rig::RegisterMap map = rig::RegisterMap::defaultMap();
        if (!function23) {
            nlohmann::json j = map.toJson();
            j["function_23"] = false;
            map = rig::RegisterMap::fromJson(j, "holding-only.json");
            QVERIFY(!map.supportsReadWrite());
        }
        rig::ModbusBackendConfig c = configFor(rigProc.port(), map);
        c.connectTimeout_s = 3.0;
        rig::ModbusBackend b(c);
        QElapsedTimer clock;
        clock.start();
        if (function23) {
            try {
                b.activate();
                QFAIL("activated a device without function 23 with an FC23 map");
            } catch (const std::runtime_error& e) {
                const QString msg(e.what());
                qInfo("refused after %lld ms, %llu transactions: %s", static_cast<long long>(clock.elapsed()),
                      static_cast<unsigned long long>(b.stats().transactions), e.what());
                QVERIFY2(msg.contains("function 23 (read/write multiple registers) answered with exception 1 "
                                      "(illegal function)") &&
                             msg.contains("set \"function_23\": false in the register map (built-in register map "
                                          "register-maps/virtual-rig.json) to drive it with FC16 + FC3"),
                         e.what());
                QVERIFY(b.stats().transactions <= 2);  // the enable coil off, FC23 once: not retried
                QVERIFY(clock.elapsed() < 1000);                    // not the 3 s connect timeout
            }
            return;
        }
        b.activate();
        model::Measurement y;
        const auto before = b.stats().transactions;
        for (int k = 0; k < 20; ++k) {
            QCOMPARE(b.write({0.0, 0.0, true}), IoStatus::Ok);
            QCOMPARE(b.read(0.0, y), IoStatus::Ok);
        }
        // Two transactions a cycle (FC16 commands, FC3 sensors; the enable coil once).
        const auto per = static_cast<double>(b.stats().transactions - before) / 20.0;
        qInfo("%.2f transactions per cycle; x %.2f mm, ps %.2f bar", per, y.position_m * 1e3, y.ps_Pa * 1e-5);
        QVERIFY2(per >= 2.0 && per <= 2.1, qPrintable(QString::number(per)));
        QVERIFY(std::fabs(y.position_m - 0.05) < 2e-3);
        QVERIFY(y.ps_Pa > 10e5);
        QVERIFY(rigProc.output().contains("command: first enabled"));  // the FC16 commands arrived
        b.deactivate();
    }

    void connectFailureNamesTheAddress() {
        JunkServer server("silence", 0, 1000);  // answers nothing: activation must time out
        rig::ModbusBackendConfig c = configFor(server.port());
        c.connectTimeout_s = 0.3;
        c.replyTimeout_s = 0.02;  // several attempts inside the connect timeout, as in a real start
        rig::ModbusBackend b(c);
        try {
            b.activate();
            QFAIL("activated against a silent server");
        } catch (const std::runtime_error& e) {
            // The address once and no "activation failed" (its caller says that, once).
            const QString msg(e.what());
            QVERIFY2(msg.count(QString("127.0.0.1:%1").arg(server.port())) == 1 && msg.contains("timeout") &&
                         !msg.contains("activation failed"),
                     e.what());
        }
    }
};

QTEST_GUILESS_MAIN(TestModbusInterop)
#include "tst_modbus_interop.moc"
