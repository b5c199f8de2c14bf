// The hardware path end to end against ehss-virtual-rig on loopback: an experiment through the
// Modbus backend tracks like the simulated backend, the rig's watchdog catches a killed
// client, the client trips on a stopped rig, every injected fault trips its interlock and the
// re-arm afterwards starts at the measured position. Child processes on free ports; every
// wait bounded.
#include <QTemporaryDir>
#include <QtTest>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "HardwareRunSupport.h"
#include "RigTestSupport.h"
#include "ehss/Version.h"
#include "experiment/LiveRun.h"
#include "experiment/RunReport.h"
#include "session/BackendFactory.h"
#include "rig/ModbusBackend.h"
#include "rig/SafetySupervisor.h"

using namespace ehss;
using namespace ehss::rigtest;
using rig::TripCause;

namespace {

// Why a console with the default configuration refuses to activate on the rig at port ("" if
// it activates).
QString activationRefusal(int port) {
    rig::ModbusBackendConfig c;
    c.port = port;
    rig::ModbusBackend b(c);
    try {
        b.activate();
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return {};
}

}  // namespace

class TestModbusRig : public QObject {
    Q_OBJECT
private slots:
    void harmonicTracksLikeTheSimulation() {
        auto rigProc = startRig({"--supply", "load_sensing"});
        const auto cfg = harmonic(5.0);
        HardwareRun hw(rigProc.url(), cfg);
        // A trip ends the experiment, not the loop: wait for either and name the trip.
        QVERIFY(waitFor([&] { return hw.live->isEnded() || hw.supervisor.tripped(); }, 30000));
        QVERIFY2(!hw.supervisor.tripped(), hw.supervisor.tripInfo().describe().c_str());
        const experiment::RunResult res = hw.live->result();
        QVERIFY2(res.ok, res.error.c_str());
        QVERIFY2(!hw.supervisor.tripped(), hw.supervisor.tripInfo().describe().c_str());
        const experiment::RunResult sim =
            experiment::runSimulation(cfg, sim::defaultIntegratorConfig(sim::IntegratorKind::Rk4));
        const auto* h = res.lane(model::SupplyKind::LoadSensing);
        const auto* s = sim.lane(model::SupplyKind::LoadSensing);
        QVERIFY(h && s);
        QVERIFY(!h->exactEnergy);
        const experiment::LiveStatus st = hw.live->status();
        const rig::ModbusStats ms = hw.modbus->stats();
        qInfo("max |e|: modbus %.3f mm, simulated %.3f mm; rms %.3f vs %.3f mm; energy %.1f J vs %.1f J",
              h->metrics.maxAbsError_m * 1e3, s->metrics.maxAbsError_m * 1e3, h->metrics.rmsError_m() * 1e3,
              s->metrics.rmsError_m() * 1e3, h->energy_J, s->energy_J);
        qInfo("loop: lateness p99 %.3f ms max %.3f ms, %llu ticks skipped, %llu held; modbus: %llu transactions, "
              "%llu failed, %llu late samples re-read, round trip max %.3f ms",
              st.lateness.p99_s * 1e3, st.lateness.max_s * 1e3, static_cast<unsigned long long>(st.ticksSkipped),
              static_cast<unsigned long long>(hw.supervisor.heldTicks()),
              static_cast<unsigned long long>(ms.transactions), static_cast<unsigned long long>(ms.failures),
              static_cast<unsigned long long>(ms.sampleRereads), ms.roundTrip.max_s * 1e3);
        // Within a few mm of the simulated error (~0.6 mm): the fieldbus adds one cycle of
        // measurement delay and 16-bit quantisation. Late wake-ups of the loop (up to ~60 ms on
        // this VM) cost little since read() re-reads a stale read-ahead sample; before that, one
        // 25 ms stall made a bogus 4 mm error and a valve kick.
        QVERIFY(std::fabs(h->metrics.maxAbsError_m - s->metrics.maxAbsError_m) < 3e-3);
        // Paper-style energies from the recorded ps trace: E_fixed = p_fix Q_fix T is exact up
        // to the run's end time (skipped ticks at the very end: < 2 %); E_vspc = Q_fix int(ps)
        // follows the same pressure trace within 5 % (1 % sensor quantisation plus timing).
        QVERIFY(std::fabs(res.paperFixed_J / sim.paperFixed_J - 1.0) < 0.02);
        QVERIFY(std::fabs(res.paperVspc_J / sim.paperVspc_J - 1.0) < 0.05);
        // The load-sensing energy is estimated from the valve orifice (eq 1) with measured
        // pressures: within 15 % of the simulation's exact quadrature.
        QVERIFY(std::fabs(h->energy_J / s->energy_J - 1.0) < 0.15);
        // Single failed transactions (a rig-side stall beyond the 20 ms reply timeout, p99.9 on
        // this VM) are held over by the supervisor and do not fail the run: not asserted.
        QVERIFY(hw.modbus->stats().transactions > 4000);
    }

    void lateReadSamplesTheSensorsAgain() {
        // A loop preempted between its write and its next read must not hand the controller the
        // position from before the stall under the time stamp of after it: read() re-reads a
        // read-ahead sample older than maxSampleAge. Fixed supply, valve held open: the cylinder
        // moves at a steady speed, so the position read after a 40 ms stall must have moved on.
        auto rigProc = startRig({"--supply", "fixed", "--noise-lsb", "0"});
        rig::ModbusBackendConfig c;
        c.port = rigProc.port();
        c.connectTimeout_s = 2.0;
        c.maxSampleAge_s = 0.002;
        rig::ModbusBackend b(c);
        b.activate();
        model::Measurement y;
        QCOMPARE(b.read(0.0, y), rig::IoStatus::Ok);
        const model::ActuatorCommands open{1.5, 0.0, true};
        QElapsedTimer clock;
        clock.start();
        double x0 = 0.0;
        for (int k = 0; k < 300; ++k) {  // 300 ms at about 1 ms per cycle: up to speed
            QCOMPARE(b.write(open), rig::IoStatus::Ok);
            QThread::usleep(1000);
            QCOMPARE(b.read(0.0, y), rig::IoStatus::Ok);
            if (k == 100) {
                x0 = y.position_m;
                clock.restart();
            }
        }
        const double speed = (y.position_m - x0) / (clock.nsecsElapsed() * 1e-9);
        QCOMPARE(b.write(open), rig::IoStatus::Ok);
        QCOMPARE(b.read(0.0, y), rig::IoStatus::Ok);
        const double xa = y.position_m;
        const auto rereadsBefore = b.stats().sampleRereads;
        QCOMPARE(b.write(open), rig::IoStatus::Ok);
        clock.restart();
        QThread::msleep(40);  // the stall, after the write (as a preempted loop would)
        QCOMPARE(b.read(0.0, y), rig::IoStatus::Ok);
        const double stall_s = clock.nsecsElapsed() * 1e-9;
        const double moved = y.position_m - xa;
        qInfo("speed %.1f mm/s; moved %.2f mm over a %.1f ms stall (%.2f mm expected); %llu re-read",
              speed * 1e3, moved * 1e3, stall_s * 1e3, speed * stall_s * 1e3,
              static_cast<unsigned long long>(b.stats().sampleRereads - rereadsBefore));
        QVERIFY2(speed > 0.01, qPrintable(QString::number(speed)));  // the valve really moved it
        QVERIFY(b.stats().sampleRereads > rereadsBefore);
        // The read-ahead value would show about 1/40 of this travel.
        QVERIFY2(moved > 0.7 * speed * stall_s, qPrintable(QString::number(moved)));

        // A slow rig (every reply 6 ms late): the write's transaction waits for its reply, and
        // the read that follows hands out those values without another transaction. A re-read
        // would be as slow again and no fresher (before the fix each late sample was re-read
        // twice, so one tick cost three slow transactions).
        Monitor mon(rigProc.port());
        QVERIFY(mon.writeHolding(rig::RegisterMap::defaultMap()[rig::SignalId::FaultLatency].address, 6));
        // Five cycles; a read may still re-read when this thread is preempted for more than
        // maxSampleAge between the write's reply and the read (CI load), so one is tolerated.
        int reread = 0;
        for (int k = 0; k < 5; ++k) {
            QCOMPARE(b.write(open), rig::IoStatus::Ok);
            const auto before = b.stats();
            QCOMPARE(b.read(1.0, y), rig::IoStatus::Ok);
            const auto after = b.stats();
            QCOMPARE(after.transactions - before.transactions, after.sampleRereads - before.sampleRereads);
            reread += static_cast<int>(after.sampleRereads - before.sampleRereads);
        }
        QVERIFY2(reread <= 1, qPrintable(QString::number(reread)));
        QVERIFY2(b.stats().roundTrip.max_s >= 0.006, qPrintable(QString::number(b.stats().roundTrip.max_s)));
        QVERIFY(mon.writeHolding(rig::RegisterMap::defaultMap()[rig::SignalId::FaultLatency].address, 0));
        QCOMPARE(b.write(open), rig::IoStatus::Ok);
        QCOMPARE(b.read(2.0, y), rig::IoStatus::Ok);
        // Fast again: the read-ahead sample is stamped with its request, sent by the write just
        // before, so its round trip before the read's time (less than the 20 ms reply
        // timeout); a re-read, if this thread was preempted, with its own, just after it.
        QVERIFY2(y.t_s > 2.0 - 0.020 && y.t_s < 2.002, qPrintable(QString::number(y.t_s - 2.0)));
        b.deactivate();
    }

    void stalledReplyIsNotBookedAsTrackingError_data() {
        QTest::addColumn<bool>("rigTimeStamp");
        QTest::newRow("the rig's time stamp (sample_time)") << true;
        QTest::newRow("the request's time (a map without sample_time)") << false;
    }
    void stalledReplyIsNotBookedAsTrackingError() {
        // Issue 20 item 1: a client preempted between its request and reading the reply decodes
        // the rig's state from before the stall, and its next tick is late by the stall. The
        // rig serves these requests when they arrive and holds the replies 10 ms (under the
        // 20 ms reply timeout), five times while the harmonic moves at up to 188 mm/s. Booked at
        // the tick's time, such a row is off by v times the stall (up to 1.9 mm) against the
        // rows beside it: a one-row spike in e = x - x_d. Stamped with the rig's time stamp, or
        // without one with its request's time, it is paired with the reference of that
        // instant. The check looks at the rows beside a gap of more than 6 ms in the row times
        // (the stalls, and the loop's own on this VM), at the spike against the neighbours
        // interpolated in time: the booking, not the control (the controller's real response
        // to a late tick, it acts on the stale sample, changes e over several rows). Measured:
        // spikes of 1.0-2.3 mm booked at the tick's time, 0.05 mm with either stamp; allowed
        // 0.4 mm. (Without a time stamp a rig slow to serve, not to reply, still makes spikes:
        // its sample is newer than the request; the test rows beside gaps avoid most of those.)
        QFETCH(bool, rigTimeStamp);
        QTemporaryDir dir;
        QString mapFile;
        QStringList args{"--supply", "load_sensing", "--stall-reply-ms", "10"};
        for (const char* at : {"1000", "1600", "2200", "2800", "3400"}) args << "--stall-at-ms" << at;
        if (!rigTimeStamp) {
            nlohmann::json j = rig::RegisterMap::defaultMap().toJson();
            j["signals"].erase("sample_time");
            mapFile = dir.filePath("no-sample-time.json");
            std::ofstream(mapFile.toStdString()) << j.dump(2);
            args << "--register-map" << mapFile;
        }
        auto rigProc = startRig(args);
        const auto cfg = harmonic(4.0);
        HardwareRun hw(rigProc.url(), cfg, hardwareLoop(), {}, mapFile.toStdString());
        QCOMPARE(hw.modbus->map().has(rig::SignalId::SampleTime), rigTimeStamp);
        QVERIFY(waitFor([&] { return hw.live->isEnded() || hw.supervisor.tripped(); }, 30000));
        QVERIFY2(!hw.supervisor.tripped(), hw.supervisor.tripInfo().describe().c_str());
        const experiment::RunResult res = hw.live->result();
        QVERIFY2(res.ok, res.error.c_str());
        std::vector<experiment::Sample> rows;
        for (experiment::Sample r; hw.live->samples().pop(r);) {
            if ((r.flags & experiment::kSampleNotExperiment) == 0) rows.push_back(r);
        }
        QVERIFY2(rows.size() > 3000, qPrintable(QString::number(rows.size())));
        QCOMPARE(hw.live->samples().dropped(), std::uint64_t{0});
        double spike = 0.0, spikeAt = 0.0;
        int gaps = 0;
        auto e = [&](std::size_t i) { return rows[i].x_m - rows[i].xd_m; };
        for (std::size_t k = 1; k + 1 < rows.size(); ++k) {
            const double t0 = rows[k - 1].t_s, t1 = rows[k].t_s, t2 = rows[k + 1].t_s;
            if (t1 - t0 <= 0.006 && t2 - t1 <= 0.006) continue;
            ++gaps;
            const double d = std::fabs(e(k) - (e(k - 1) + (e(k + 1) - e(k - 1)) * (t1 - t0) / (t2 - t0)));
            if (d > spike) {
                spike = d;
                spikeAt = t1;
            }
        }
        const auto* h = res.lane(model::SupplyKind::LoadSensing);
        QVERIFY(h);
        const rig::ModbusStats ms = hw.modbus->stats();
        const int stalls = static_cast<int>(rigProc.output().count(QStringLiteral("stall: reply held 10 ms")));
        qInfo("%d stalls, %d rows beside a gap; largest spike of e there %.3f mm at t = %.3f s; max |e| %.3f mm; "
              "round trip max %.1f ms",
              stalls, gaps, spike * 1e3, spikeAt, h->metrics.maxAbsError_m * 1e3, ms.roundTrip.max_s * 1e3);
        QCOMPARE(stalls, 5);
        QVERIFY2(gaps >= 5, qPrintable(QString::number(gaps)));
        QVERIFY2(ms.roundTrip.max_s >= 0.010, qPrintable(QString::number(ms.roundTrip.max_s)));
        QVERIFY2(spike < 0.4e-3, qPrintable(QString::number(spike * 1e3)));
    }

    void runJsonNamesTheMapAndTheDevice_data() {
        QTest::addColumn<bool>("ownMap");
        QTest::addColumn<bool>("deviceReports");
        QTest::newRow("built-in map, the device identifies itself") << false << true;
        QTest::newRow("a map file, a device that does not identify itself") << true << false;
    }
    void runJsonNamesTheMapAndTheDevice() {
        // Issue 20 item 18: the run JSON called every rig "EHSS virtual rig" (the default map's
        // device field). It names the map (its device field and its source) and, where the
        // device answers Read Device Identification (FC43/14), the device.
        QFETCH(bool, ownMap);
        QFETCH(bool, deviceReports);
        QTemporaryDir dir;
        const QString exp = dir.filePath("short.json");
        std::ofstream(exp.toStdString()) << R"({"id": "harmonic-1s", "duration_s": 1,
            "reference": {"type": "builtin", "id": "harmonic"}})";
        QStringList rigArgs;
        QStringList cliArgs{"run", exp, "--json", "--no-rt", "--supply", "load_sensing"};
        const QString mapFile = dir.filePath("bench-2.json");
        if (ownMap) {
            nlohmann::json j = rig::RegisterMap::defaultMap().toJson();
            j["device"] = "test bench 2, WAGO 750-352";
            std::ofstream(mapFile.toStdString()) << j.dump(2);
            rigArgs << "--register-map" << mapFile;
            cliArgs << "--register-map" << mapFile;
        }
        if (!deviceReports) rigArgs << "--no-device-id";
        auto rigProc = startRig(rigArgs);
        QProcess cli;
        cli.start(cliPath(), cliArgs + QStringList{"--backend", QString::fromStdString(rigProc.url())});
        QVERIFY(cli.waitForFinished(30000));
        QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
        const auto j = nlohmann::json::parse(cli.readAllStandardOutput().toStdString());
        const auto& hwj = j["hardware"];
        const std::string backend = j["supplies"]["load_sensing"]["backend"].get<std::string>();
        qInfo("backend: %s; register_map %s; device %s", backend.c_str(), hwj["register_map"].dump().c_str(),
              hwj["device"].dump().c_str());
        const std::string mapDevice = ownMap ? "test bench 2, WAGO 750-352" : "EHSS virtual rig";
        QCOMPARE(hwj["register_map"]["device"].get<std::string>(), mapDevice);
        QCOMPARE(QString::fromStdString(hwj["register_map"]["source"].get<std::string>()),
                 ownMap ? mapFile : QString("built-in register map register-maps/virtual-rig.json"));
        QVERIFY(backend.find("map '" + mapDevice + "'") != std::string::npos);
        if (deviceReports) {
            const std::string id = std::string("EHSS Lab ehss-virtual-rig ") + EHSS_VERSION;
            QVERIFY2(hwj["device"].is_string(), hwj["device"].dump().c_str());
            QCOMPARE(hwj["device"].get<std::string>(), id);
            QVERIFY(backend.find("device '" + id + "'") != std::string::npos);
        } else {
            QVERIFY(hwj["device"].is_null());
            QVERIFY(backend.find("device '") == std::string::npos);
        }
    }

    void cliJsonHasTheKeysOfASimulatedRun() {
        auto rigProc = startRig();
        QTemporaryDir dir;
        const QString exp = dir.filePath("short.json");
        std::ofstream(exp.toStdString()) << R"({"id": "harmonic-2s", "title": "harmonic, 2 s", "duration_s": 2,
            "reference": {"type": "builtin", "id": "harmonic"}})";
        QProcess hw, sim;
        const QString rec = dir.filePath("hw.csv");
        hw.start(cliPath(), {"run", exp, "--backend", QString::fromStdString(rigProc.url()), "--json", "--no-rt",
                             "--record", rec});
        sim.start(cliPath(), {"run", exp, "--json"});
        QVERIFY(hw.waitForFinished(30000));
        QVERIFY(sim.waitForFinished(30000));
        QCOMPARE(sim.exitCode(), 0);
        QVERIFY2(hw.exitCode() == 0, hw.readAllStandardError().constData());
        const auto jh = nlohmann::json::parse(hw.readAllStandardOutput().toStdString());
        const auto js = nlohmann::json::parse(sim.readAllStandardOutput().toStdString());
        for (auto it = js.begin(); it != js.end(); ++it) QVERIFY2(jh.contains(it.key()), it.key().c_str());
        for (const char* supply : {"fixed", "vspc", "load_sensing"}) {
            QVERIFY2(jh["supplies"].contains(supply), supply);
            for (auto it = js["supplies"]["fixed"].begin(); it != js["supplies"]["fixed"].end(); ++it) {
                if (it.key() == "energy_split_J" || it.key() == "pump_volume_m3" || it.key() == "flow_deficit_volume_m3") {
                    continue;  // exact quadratures: simulation only
                }
                QVERIFY2(jh["supplies"][supply].contains(it.key()), (std::string(supply) + "." + it.key()).c_str());
            }
        }
        QCOMPARE(jh["supplies"]["fixed"]["energy_J"].get<double>(), jh["paper_style"]["fixed_J"].get<double>());
        QCOMPARE(jh["supplies"]["vspc"]["energy_J"].get<double>(), jh["paper_style"]["vspc_J"].get<double>());
        QCOMPARE(jh["hardware"]["safety"]["tripped"].get<bool>(), false);
        QVERIFY(jh["hardware"]["modbus"]["transactions"].get<int>() > 1000);

        // The hardware run was recorded; replay evaluates the recording to the same
        // paper-style energies as the run reported (same ps trace; the replay integrates the
        // recorded rows, the run its ticks: within 1 %).
        QVERIFY(jh["hardware"]["recording"]["error"].is_null());
        const auto rows = jh["hardware"]["recording"]["rows"].get<long long>();
        QVERIFY2(rows > 1500, std::to_string(rows).c_str());
        QProcess replay;
        replay.start(cliPath(), {"replay", rec, "--json"});
        QVERIFY(replay.waitForFinished(30000));
        QVERIFY2(replay.exitCode() == 0, replay.readAllStandardError().constData());
        const auto jr = nlohmann::json::parse(replay.readAllStandardOutput().toStdString());
        QCOMPARE(jr["rows"].get<long long>(), rows);
        QVERIFY(jr["profile"].get<std::string>().find("hardware") == 0);
        const double vspcRun = jh["paper_style"]["vspc_J"].get<double>();
        const double vspcReplay = jr["paper_style"]["vspc_J"].get<double>();
        QVERIFY2(std::fabs(vspcReplay / vspcRun - 1.0) < 0.01,
                 qPrintable(QString("vspc %1 J (run) vs %2 J (replay)").arg(vspcRun).arg(vspcReplay)));
        const double lsRun = jh["supplies"]["load_sensing"]["energy_J"].get<double>();
        const double lsReplay = jr["paper_style"]["load_sensing_J"].get<double>();
        QVERIFY2(std::fabs(lsReplay / lsRun - 1.0) < 0.01,
                 qPrintable(QString("load sensing %1 J (run) vs %2 J (replay)").arg(lsRun).arg(lsReplay)));
    }

    void rigWatchdogCatchesAKilledClient() {
        auto rigProc = startRig({"--watchdog-ms", "100"});
        Monitor mon(rigProc.port());
        QProcess client;
        client.start(cliPath(), {"run", "harmonic", "--backend", QString::fromStdString(rigProc.url()), "--no-rt"});
        QVERIFY(client.waitForStarted(5000));
        QVERIFY(waitFor([&] { return (mon.readHolding(5) & rig::kStatusEnabled) != 0; }, 10000));
        QThread::msleep(300);
        client.kill();  // SIGKILL: no safe output, no goodbye
        QVERIFY(client.waitForFinished(5000));
        QVERIFY(waitFor([&] { return (mon.readHolding(5) & rig::kStatusWatchdog) != 0; }, 3000));
        const int status = mon.readHolding(5);
        QVERIFY(!(status & rig::kStatusEnabled));  // valve centred, PRV zero
        QVERIFY(waitFor([&] { return rigProc.output().contains("watchdog: heartbeat unchanged"); }, 2000));
        const QRegularExpression re("heartbeat unchanged for ([0-9.]+) ms");
        const auto m = re.match(rigProc.output());
        QVERIFY(m.hasMatch());
        const double silent_ms = m.captured(1).toDouble();
        qInfo("rig safe after %.1f ms of heartbeat silence", silent_ms);
        // The rig checks every 1 ms; its own wake-ups may be late by up to 50 ms on this VM.
        QVERIFY(silent_ms >= 100.0);
        QVERIFY2(silent_ms < 100.0 + 60.0, qPrintable(QString::number(silent_ms)));
    }

    void clientTripsWhenTheRigStops() {
        auto rigProc = startRig();
        HardwareRun hw(rigProc.url(), harmonic(15.0));
        QVERIFY(waitFor([&] { return hw.live->status().ticksDone > 500; }, 5000));
        QVERIFY(!hw.supervisor.tripped());
        rigProc.kill();
        QVERIFY(waitFor([&] { return hw.supervisor.tripped(); }, 3000));
        const rig::TripInfo trip = hw.supervisor.tripInfo();
        const QString text = QString::fromStdString(trip.describe());
        qInfo("%s", qPrintable(text));
        QCOMPARE(trip.cause, TripCause::CommLoss);
        QCOMPARE(trip.value, 3.0);  // within 3 failed transactions
        QCOMPARE(hw.supervisor.maxConsecutiveFailures(), 3);
        // Issue 20 item 14: not only "communication error": the socket's error in the C
        // library's words, the first failure (the connection lost) and the last (a reconnect).
        QVERIFY2(text.contains(QString("127.0.0.1:%1").arg(rigProc.port())) &&
                     (text.contains("connection lost: ") || text.contains("send failed: ")),
                 qPrintable(text));
        QVERIFY2(text.contains("Connection reset by peer") || text.contains("Broken pipe") ||
                     text.contains("Connection refused"),
                 qPrintable(text));
        hw.live->stop();
        QVERIFY(hw.live->waitEnded(5.0));
    }

    void secondConsoleIsRefused() {
        // Issue 20 item 12: a second ehss-cli run against a rig in use was accepted, and both
        // drove the valve. The rig serves one controlling client: the second console's first
        // write (its enable coil off) is refused with exception 06, and it refuses to start,
        // saying why, once; the first run goes on untouched (its enable still on).
        auto rigProc = startRig({"--supply", "load_sensing"});
        HardwareRun hw(rigProc.url(), harmonic(15.0));
        Monitor mon(rigProc.port());
        const rig::RegisterMap& map = rig::RegisterMap::defaultMap();
        const int statusReg = map[rig::SignalId::Status].address;
        QVERIFY(waitFor([&] { return hw.live->status().ticksDone > 500 || hw.supervisor.tripped(); }, 10000));
        QProcess second;
        second.start(cliPath(), {"run", "harmonic", "--backend", QString::fromStdString(rigProc.url()), "--no-rt"});
        QVERIFY(second.waitForFinished(30000));
        const QString err = QString::fromUtf8(second.readAllStandardError());
        qInfo("second console: exit %d: %s", second.exitCode(), qPrintable(err.trimmed()));
        QCOMPARE(second.exitCode(), 1);
        QString failed;  // the run's last word (the event stream before it says "connect failed: ...")
        for (const QString& line : err.split('\n')) {
            if (line.contains("run failed:")) failed = line;
        }
        // The first run's heartbeat is going: seen before the second console writes anything.
        QVERIFY2(failed.contains("rig in use by another master: another client writes the rig's outputs: its "
                                 "heartbeat (holding register 18) went from ") &&
                     failed.count("activation failed") == 1 && failed.count("modbus://127.0.0.1") == 1,
                 qPrintable(err));
        // A monitor's write of an output is refused the same way; its reads are served.
        errno = 0;
        QVERIFY(!mon.writeHolding(map[rig::SignalId::Valve].address, 1000));
        QCOMPARE(errno, EMBXSBUSY);
        QVERIFY(mon.readHolding(statusReg) & rig::kStatusEnabled);
        QVERIFY2(!hw.supervisor.tripped(), hw.supervisor.tripInfo().describe().c_str());
        hw.live->stop();
        QVERIFY(hw.live->waitEnded(5.0));
        // Its loop ended but its connection holds the rig (no heartbeat now): the next
        // console's first write, the enable coil off, is refused with exception 06.
        const QString msg = activationRefusal(rigProc.port());
        qInfo("third console: %s", qPrintable(msg));
        QVERIFY2(msg.contains("rig in use by another master: another client controls the rig: function 5 refused with "
                              "exception 6 (server device busy); stop the other client's run or wait for it to end, "
                              "then start again") &&
                     msg.count("modbus://127.0.0.1") == 1,
                 qPrintable(msg));
        QVERIFY(rigProc.output().contains("master: refused function 5"));
    }

    void anotherMasterDuringARunTrips() {
        // A rig that does not arbitrate (--any-master) takes a second client's writes: the
        // console sees its outputs read back as another client wrote them (here: that client's
        // heartbeat, written back to back) and trips, naming the register, at one of its checks
        // (every 100 ms, just after its own write).
        auto rigProc = startRig({"--supply", "load_sensing", "--any-master"});
        HardwareRun hw(rigProc.url(), harmonic(15.0));
        QVERIFY(waitFor([&] { return hw.live->status().ticksDone > 500 || hw.supervisor.tripped(); }, 10000));
        QVERIFY2(!hw.supervisor.tripped(), hw.supervisor.tripInfo().describe().c_str());
        Monitor other(rigProc.port());
        const int heartbeat = rig::RegisterMap::defaultMap()[rig::SignalId::Heartbeat].address;
        QVERIFY(waitFor(
            [&] {
                for (int k = 0; k < 200; ++k) other.writeHolding(heartbeat, 0xBEEF);
                return hw.supervisor.tripped();
            },
            10000));
        const rig::TripInfo trip = hw.supervisor.tripInfo();
        const std::string text = trip.describe();
        qInfo("%s", text.c_str());
        QCOMPARE(trip.cause, TripCause::OtherMaster);
        QVERIFY2(text.find("rig in use by another master at t = ") == 0 &&
                     text.find("another client writes the rig's outputs: holding register 18 (heartbeat) reads 0xbeef, "
                               "this console wrote 0x") != std::string::npos,
                 text.c_str());
        hw.live->stop();
        QVERIFY(hw.live->waitEnded(5.0));
    }

    void liveHeartbeatOfAnotherMasterRefusesTheStart() {
        // The same rig, a console that is not arbitrated against: another client writing its
        // heartbeat (a live master) is seen before this console writes anything.
        auto rigProc = startRig({"--supply", "load_sensing", "--any-master"});
        std::atomic<bool> stop{false};
        std::thread otherMaster([&] {
            Monitor m(rigProc.port());
            const int heartbeat = rig::RegisterMap::defaultMap()[rig::SignalId::Heartbeat].address;
            for (int k = 1; !stop.load(); ++k) {
                m.writeHolding(heartbeat, k & 0xFFFF);
                QThread::msleep(2);
            }
        });
        const QString msg = activationRefusal(rigProc.port());
        stop.store(true);
        otherMaster.join();
        qInfo("%s", qPrintable(msg));
        QVERIFY2(msg.contains("rig in use by another master: another client writes the rig's outputs: its heartbeat "
                              "(holding register 18) went from ") &&
                     msg.contains("stop the other client's run or wait for it to end, then start again"),
                 qPrintable(msg));
        QVERIFY(!rigProc.output().contains("command: first enabled"));  // this console sent nothing
    }

    void injectedFaultTripsItsInterlock_data() {
        QTest::addColumn<int>("mask");
        QTest::addColumn<int>("latency_ms");
        QTest::addColumn<int>("cause");
        QTest::newRow("dropped replies") << int(rig::kInjectDrop) << 0 << int(TripCause::CommLoss);
        QTest::newRow("added latency 40 ms") << 0 << 40 << int(TripCause::CommLoss);
        QTest::newRow("frozen sensors") << int(rig::kInjectFreeze) << 0 << int(TripCause::SensorFrozen);
        QTest::newRow("out-of-range sensors") << int(rig::kInjectOutOfRange) << 0 << int(TripCause::SensorRange);
        QTest::newRow("disconnect") << int(rig::kInjectDisconnect) << 0 << int(TripCause::CommLoss);
    }
    void injectedFaultTripsItsInterlock() {
        QFETCH(int, mask);
        QFETCH(int, latency_ms);
        QFETCH(int, cause);
        auto rigProc = startRig();
        const auto map = rig::RegisterMap::defaultMap();
        const int faultReg = map[rig::SignalId::FaultInjection].address;
        const int latencyReg = map[rig::SignalId::FaultLatency].address;
        Monitor mon(rigProc.port());
        HardwareRun hw(rigProc.url(), harmonic(15.0));
        experiment::Sample s;
        QVERIFY(waitFor([&] { return hw.live->status().ticksDone > 300; }, 5000));
        QVERIFY(!hw.supervisor.tripped());
        if (latency_ms) QVERIFY(mon.writeHolding(latencyReg, latency_ms));
        if (mask) QVERIFY(mon.writeHolding(faultReg, mask));
        QVERIFY(waitFor([&] {
            while (hw.live->samples().pop(s)) {
            }
            return hw.supervisor.tripped();
        }, 5000));
        const rig::TripInfo trip = hw.supervisor.tripInfo();
        qInfo("%s", trip.describe().c_str());
        QCOMPARE(int(trip.cause), cause);
        // Clear the fault, reset: the run re-arms from where the actuator stands.
        QVERIFY(mon.writeHolding(faultReg, 0));
        QVERIFY(mon.writeHolding(latencyReg, 0));
        QThread::msleep(600);  // a disconnect pulse lasts 500 ms
        while (hw.live->samples().pop(s)) {
        }
        hw.supervisor.requestReset();
        bool first = true;
        experiment::Sample rearm;
        QVERIFY(waitFor([&] {
            while (hw.live->samples().pop(s)) {
                // Tripped, the run pushes nothing and its clock stands still: the first sample
                // after the reset is the re-arm's, at the experiment time the trip stopped.
                if (first && s.t_s >= trip.experimentTime_s && !(s.flags & experiment::kSampleTripped)) {
                    rearm = s;
                    first = false;
                }
            }
            return !first;
        }, 5000));
        QCOMPARE(hw.supervisor.rearmCount(), std::uint64_t{1});
        QVERIFY(!hw.supervisor.tripped());
        // The reference handed to the controller starts exactly at the measured position.
        qInfo("rearm sample t %.9f trip %.9f flags %u tick %llu", rearm.t_s, trip.experimentTime_s, rearm.flags, (unsigned long long)rearm.tick);
        QVERIFY2(std::fabs(rearm.xd_m - rearm.x_m) < 1e-12, qPrintable(QString::number(rearm.xd_m - rearm.x_m)));
        hw.live->stop();
        QVERIFY(hw.live->waitEnded(5.0));
    }
};

QTEST_GUILESS_MAIN(TestModbusRig)
#include "tst_modbus_rig.moc"
