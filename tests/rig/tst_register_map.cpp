// Register map files: the default map, value encodings, and bad maps rejected with messages
// that name the signal, the field, the value and the allowed range.
#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "model/Parameters.h"
#include "rig/ModbusBackend.h"
#include "rig/ModbusReply.h"
#include "rig/RegisterMap.h"
#include "session/BackendFactory.h"
#include "rig/SafetySupervisor.h"

using namespace ehss;
using rig::RegisterMap;
using rig::SignalId;
using nlohmann::json;

namespace {

json defaultJson() {
    std::ifstream in(EHSS_SOURCE_DIR "/resources/register-maps/virtual-rig.json");
    return json::parse(in);
}

}  // namespace

class TestRegisterMap : public QObject {
    Q_OBJECT
private slots:
    void unitIdOverridesTheMaps() {
        // --unit-id / the GUI's unit id replace the map's unit id in every request (no I/O here).
        session::BackendRequest o;
        o.url = session::BackendUrl::parse("modbus://127.0.0.1:1502");
        auto unitOf = [&](int id) {
            o.rig.unitId = id;
            auto b = session::makeBackends(o);
            return dynamic_cast<rig::ModbusBackend&>(*b.front()).config().map.unitId;
        };
        QCOMPARE(unitOf(-1), rig::RegisterMap::defaultMap().unitId);
        QCOMPARE(unitOf(0), 0);
        QCOMPARE(unitOf(247), 247);
        for (int bad : {-2, 256}) {
            try {
                unitOf(bad);
                QFAIL("an out-of-range unit id was accepted");
            } catch (const std::invalid_argument& e) {
                QVERIFY2(QString(e.what()).contains("unit id = " + QString::number(bad)) &&
                             QString(e.what()).contains("[0, 255]"),
                         e.what());
            }
        }
    }

    void builtInMapLayout() {
        // defaultMap() is the shipped file compiled in (tst_runner checks the bytes).
        const RegisterMap file = RegisterMap::defaultMap();
        QVERIFY(file.supportsReadWrite());  // one function-23 transaction per cycle
        QCOMPARE(file.readBlock(rig::RegisterType::Holding).count, 8);  // sensors, status, sample time
        QCOMPARE(file.writeBlock().start, 16);
        QCOMPARE(file.writeBlock().count, 3);
        // 4-20 mA transmitter, 0-250 bar on 0..32760: full scale is 250 bar in Pa.
        QCOMPARE(file[SignalId::P1].toEngineering(32760), 250e5);
        QCOMPARE(file[SignalId::Position].toEngineering(20000), 0.2);
    }

    void shippedExampleMapLoads() {
        const RegisterMap m =
            RegisterMap::loadFile(EHSS_SOURCE_DIR "/resources/register-maps/example-coupler-input-image.json");
        QVERIFY(!m.supportsReadWrite());
        QVERIFY(!m.has(SignalId::Velocity));
        QCOMPARE(m[SignalId::Position].width(), 2);
        const std::uint16_t regs[2] = {0x0003, 0x0D40};  // 200000 counts = 200 mm
        QCOMPARE(m[SignalId::Position].toEngineering(m[SignalId::Position].decode(regs)), 0.2);
        rig::SafetyLimits::fromMap(m, model::ParameterSet{});
    }

    void beckhoffExampleUsesFunction23() {
        const RegisterMap m = RegisterMap::loadFile(EHSS_SOURCE_DIR "/resources/register-maps/example-beckhoff-bk9000.json");
        QVERIFY(m.supportsReadWrite());
        QCOMPARE(m.readBlock(rig::RegisterType::Holding).count, 4);
        QCOMPARE(m.writeBlock().start, 0x0800);
        QCOMPARE(m.writeBlock().count, 4);  // valve, prv, heartbeat, enable word
        QVERIFY(!m.has(SignalId::Status));
    }

    void plantFaultRegistersOfTheDefaultMap() {
        // The virtual rig's run-time plant faults: kind and signal words, a float32 value in two
        // registers (identity scaling, high word first) that survives a toJson round trip.
        const RegisterMap m = RegisterMap::defaultMap();
        QCOMPARE(m[SignalId::PlantFaultKind].address, 34);
        QCOMPARE(m[SignalId::PlantFaultSignal].address, 35);
        QCOMPARE(m[SignalId::PlantFaultValue].address, 36);
        QCOMPARE(m[SignalId::PlantFaultValue].width(), 2);
        std::uint16_t regs[2] = {};
        m[SignalId::PlantFaultValue].encode(-1.5e5, regs);
        QCOMPARE(static_cast<int>(regs[0]), 0xC812);  // -150000.0f = 0xC8127C00
        QCOMPARE(static_cast<int>(regs[1]), 0x7C00);
        QCOMPARE(m[SignalId::PlantFaultValue].toEngineering(m[SignalId::PlantFaultValue].decode(regs)), -1.5e5);
        const RegisterMap back = RegisterMap::fromJson(m.toJson(), "round trip");
        QCOMPARE(back[SignalId::PlantFaultValue].address, 36);
        QVERIFY(back[SignalId::PlantFaultValue].format == rig::ValueFormat::Float32);
    }

    void inputRegistersNeedTwoTransactions() {
        json j = defaultJson();
        for (const char* s : {"position", "velocity", "p1", "p2", "ps", "status", "sample_time"}) {
            j["signals"][s]["type"] = "input";
        }
        const RegisterMap m = RegisterMap::fromJson(j, "test");
        QVERIFY(!m.supportsReadWrite());
        QCOMPARE(m.readBlock(rig::RegisterType::Input).count, 8);
        QCOMPARE(m.readBlock(rig::RegisterType::Holding).count, 0);
    }

    void function23CanBeTurnedOff() {
        json j = defaultJson();
        QVERIFY(RegisterMap::fromJson(j, "test").supportsReadWrite());
        j["function_23"] = false;
        const RegisterMap m = RegisterMap::fromJson(j, "test");
        QVERIFY(!m.function23);
        QVERIFY(!m.supportsReadWrite());  // holding registers only, FC16 + FC3
        QCOMPARE(m.readBlock(rig::RegisterType::Holding).count, 8);
        QVERIFY(!RegisterMap::fromJson(m.toJson(), "round trip").function23);
        j["function_23"] = "no";
        try {
            RegisterMap::fromJson(j, "test");
            QFAIL("accepted a string");
        } catch (const rig::RegisterMapError& e) {
            QVERIFY2(QString(e.what()).contains("'function_23' must be true or false, got \"no\""), e.what());
        }
    }

    void encodings_data() {
        QTest::addColumn<QString>("format");
        QTest::addColumn<QString>("order");
        QTest::addColumn<double>("raw");
        QTest::addColumn<int>("reg0");
        QTest::addColumn<int>("reg1");
        QTest::newRow("uint16") << "uint16" << "high_first" << 40000.0 << 40000 << -1;
        QTest::newRow("int16 negative") << "int16" << "high_first" << -2.0 << 0xFFFE << -1;
        QTest::newRow("uint32 high first") << "uint32" << "high_first" << 65536.0 + 3 << 1 << 3;
        QTest::newRow("uint32 low first") << "uint32" << "low_first" << 65536.0 + 3 << 3 << 1;
        QTest::newRow("int32 negative") << "int32" << "high_first" << -1.0 << 0xFFFF << 0xFFFF;
        // 1.5f = 0x3FC00000
        QTest::newRow("float32 high first") << "float32" << "high_first" << 1.5 << 0x3FC0 << 0x0000;
        QTest::newRow("float32 low first") << "float32" << "low_first" << 1.5 << 0x0000 << 0x3FC0;
    }
    void encodings() {
        QFETCH(QString, format);
        QFETCH(QString, order);
        QFETCH(double, raw);
        QFETCH(int, reg0);
        QFETCH(int, reg1);
        json j = defaultJson();
        j["signals"]["position"] = {{"type", "holding"}, {"address", 40}, {"format", format.toStdString()},
                                    {"word_order", order.toStdString()}, {"raw", {-100000, 100000}},
                                    {"eng", {-1, 1}}, {"unit", "m"}};
        if (format == "uint16" || format == "uint32") j["signals"]["position"]["raw"] = {0, 100000};
        if (format.endsWith("16")) j["signals"]["position"]["raw"] = {format == "int16" ? -30000 : 0, 30000};
        const RegisterMap m = RegisterMap::fromJson(j, "test");
        const auto& s = m[SignalId::Position];
        std::uint16_t regs[2] = {0, 0};
        s.encode(raw, regs);
        QCOMPARE(static_cast<int>(regs[0]), reg0);
        if (reg1 >= 0) QCOMPARE(static_cast<int>(regs[1]), reg1);
        QCOMPARE(s.decode(regs), raw);
    }

    void commandsClampToTheRawRange() {
        const RegisterMap m = RegisterMap::defaultMap();
        QCOMPARE(m[SignalId::Valve].toRaw(25.0), 32000.0);
        QCOMPARE(m[SignalId::Valve].toRaw(-25.0), -32000.0);
        QCOMPARE(m[SignalId::Valve].toRaw(std::numeric_limits<double>::quiet_NaN()), 0.0);
        QCOMPARE(m[SignalId::Prv].toRaw(5.0), 16000.0);
    }

    void badMaps_data() {
        QTest::addColumn<QString>("path");   // JSON pointer of the edit
        QTest::addColumn<QString>("value");  // JSON text; "DELETE" removes the key
        QTest::addColumn<QString>("expect"); // substrings of the message, '|' separated
        QTest::newRow("unknown register type") << "/signals/p1/type" << "\"discrete\""
                                               << "signal 'p1'|unknown register type|'discrete'|holding, input, coil";
        // found by fuzz_register_map (corpus/register_map/long-register-type.json): the value was not capped
        QTest::newRow("8 kB register type") << "/signals/p1/type" << ("\"" + QString(8192, 'x') + "\"")
                                            << "signal 'p1'|unknown register type|'xxxxxxxx|...'";
        QTest::newRow("coil for a sensor") << "/signals/ps/type" << "\"coil\"" << "signal 'ps'|'coil' not allowed|holding, input";
        QTest::newRow("input register for a command") << "/signals/valve/type" << "\"input\"" << "signal 'valve'|'input' not allowed";
        QTest::newRow("zero-width raw range") << "/signals/p2/raw" << "[100, 100]" << "signal 'p2'|zero-width raw range|[100, 100]";
        QTest::newRow("zero-width eng range") << "/signals/p2/eng" << "[5, 5]" << "signal 'p2'|zero-width engineering range|bar";
        QTest::newRow("address out of range") << "/signals/position/address" << "70000"
                                              << "signal 'position'|'address' = 70000|[0, 65535]";
        QTest::newRow("negative address") << "/signals/heartbeat/address" << "-1" << "signal 'heartbeat'|'address' = -1";
        QTest::newRow("32-bit past the end") << "/signals/position" << R"({"type":"holding","address":65535,"format":"uint32","raw":[0,1],"eng":[0,1],"unit":"m"})"
                                             << "signal 'position'|65535|2 registers";
        QTest::newRow("overlap") << "/signals/p2/address" << "2" << "'p1' and 'p2' overlap|holding address 2";
        QTest::newRow("overlap of a 32-bit value") << "/signals/position" << R"({"type":"holding","address":0,"format":"float32","raw":[0,1],"eng":[0,1],"unit":"m"})"
                                                   << "'position' and 'velocity' overlap|holding address 1";
        QTest::newRow("raw beyond the format") << "/signals/p1/raw" << "[0, 70000]" << "signal 'p1'|does not fit format uint16|[0, 65535]";
        QTest::newRow("wrong unit") << "/signals/p1/unit" << "\"mm\"" << "signal 'p1'|'unit' = 'mm'|Pa, kPa, bar, MPa";
        QTest::newRow("unknown format") << "/signals/p1/format" << "\"int8\"" << "signal 'p1'|unknown 'format' = 'int8'|float32";
        QTest::newRow("unknown field") << "/signals/p1/scale" << "2" << "signal 'p1'|unknown field 'scale'";
        QTest::newRow("unknown signal") << "/signals/temperature" << R"({"type":"input","address":90})" << "unknown signal 'temperature'|position";
        QTest::newRow("missing required signal") << "/signals/ps" << "DELETE" << "required signal 'ps' is missing";
        QTest::newRow("missing address") << "/signals/valve/address" << "DELETE" << "signal 'valve'|'address' is required";
        QTest::newRow("gap in the command block") << "/signals/heartbeat/address" << "19" << "contiguous|holding address 18";
        QTest::newRow("read block too long") << "/signals/ps/address" << "300" << "span|at most 125";
        QTest::newRow("unit id") << "/unit_id" << "300" << "'unit_id' = 300|[0, 255]";
        QTest::newRow("wrong format tag") << "/format" << "\"modbus\"" << "'format'|ehss-register-map";
        QTest::newRow("raw not a pair") << "/signals/p1/raw" << "[0]" << "signal 'p1'|two-element array";
        QTest::newRow("valid band inverted") << "/signals/p1/valid" << "[10, 0]" << "signal 'p1'|'valid'|low < high";
        // Names of 8 kB are quoted capped at 80 characters (found by fuzz_register_map).
        const QString longName(8192, 'x');
        const QString capped = QString(80, 'x') + "...'";
        QTest::newRow("8 kB signal name") << "/signals/" + longName << "{}" << "unknown signal '" + capped;
        QTest::newRow("8 kB field name") << "/signals/p1/" + longName << "1" << "signal 'p1'|unknown field '" + capped;
        QTest::newRow("8 kB top-level key") << "/" + longName << "1" << "unknown top-level key '" + capped;
        QTest::newRow("plant fault value with a format")
            << "/signals/plant_fault_value/format" << "\"int16\""
            << "signal 'plant_fault_value': unknown field 'format'|allowed: type, address, word_order, description";
        QTest::newRow("plant fault value overlaps the signal")
            << "/signals/plant_fault_value/address" << "35" << "'plant_fault_signal' and 'plant_fault_value' overlap";
        QTest::newRow("plant fault kind in a coil")
            << "/signals/plant_fault_kind/type" << "\"coil\"" << "register type 'coil' not allowed here";
        // The status word's bit names.
        QTest::newRow("status bits not an object")
            << "/signals/status/bits" << "[1]" << "signal 'status': 'bits' must be an object|got [1]";
        QTest::newRow("status bit 16") << "/signals/status/bits/16" << "{\"name\": \"x\"}"
                                       << "key '16' is not a bit number|allowed: whole numbers 0..15";
        QTest::newRow("status bit with a leading zero")
            << "/signals/status/bits/01" << "{\"name\": \"x\"}" << "key '01' is not a bit number";
        QTest::newRow("status bit not a number") << "/signals/status/bits/watchdog" << "{\"name\": \"x\"}"
                                                 << "key 'watchdog' is not a bit number";
        QTest::newRow("status bit a string")
            << "/signals/status/bits/2" << "\"plant\"" << "'bits'['2'] must be an object|got \"plant\"";
        QTest::newRow("status bit without a name") << "/signals/status/bits/1/name" << "DELETE"
                                                   << "'bits'['1']: 'name' is required and must not be empty";
        QTest::newRow("status bit name not a string")
            << "/signals/status/bits/1/name" << "5" << "'bits'['1']: 'name' must be a string, got 5";
        QTest::newRow("status bit unknown field") << "/signals/status/bits/1/colour" << "\"red\""
                                                  << "unknown field 'colour'; allowed: name, remedy";
        QTest::newRow("remedy on a bit that never trips")
            << "/signals/status/bits/3/remedy" << "\"reset it\""
            << "a 'remedy' on bit 3, which 'fault_mask' = 6 does not hold|add 8 to fault_mask";
        QTest::newRow("bits on a sensor") << "/signals/p1/bits" << "{}" << "signal 'p1': unknown field 'bits'";
    }
    void badMaps() {
        QFETCH(QString, path);
        QFETCH(QString, value);
        QFETCH(QString, expect);
        json j = defaultJson();
        const json::json_pointer ptr(path.toStdString());
        if (value == "DELETE") j[ptr.parent_pointer()].erase(ptr.back());
        else j[ptr] = json::parse(value.toStdString());
        try {
            RegisterMap::fromJson(j, "bad.json");
            QFAIL("accepted a bad map");
        } catch (const rig::RegisterMapError& e) {
            const QString msg = QString::fromUtf8(e.what());
            QVERIFY2(msg.startsWith("bad.json"), qPrintable(msg));
            QVERIFY2(msg.size() < 1024, qPrintable(msg.left(300)));
            for (const QString& part : expect.split('|')) QVERIFY2(msg.contains(part), qPrintable(msg.left(300) + "  [missing: " + part + "]"));
        }
    }

    void badSafetySections_data() {
        QTest::addColumn<QString>("key");
        QTest::addColumn<QString>("value");
        QTest::addColumn<QString>("expect");
        QTest::newRow("unknown key") << "max_speed" << "1" << "unknown key 'max_speed'|position_min_mm";
        QTest::newRow("out of range") << "ps_max_bar" << "5000" << "'ps_max_bar' = 5000 bar|[1, 1000] bar";
        QTest::newRow("zero comm loss") << "comm_loss_transactions" << "0" << "'comm_loss_transactions' = 0|[1, 100]";
        QTest::newRow("inverted soft limits") << "position_min_mm" << "399" << "'position_min_mm' = 399 mm must be below";
        QTest::newRow("not a number") << "frozen_cycles" << "\"many\"" << "'frozen_cycles' must be a number";
    }
    void badSafetySections() {
        QFETCH(QString, key);
        QFETCH(QString, value);
        QFETCH(QString, expect);
        json j = defaultJson();
        j["safety"][key.toStdString()] = json::parse(value.toStdString());
        const RegisterMap m = RegisterMap::fromJson(j, "bad.json");
        try {
            rig::SafetyLimits::fromMap(m, model::ParameterSet{});
            QFAIL("accepted a bad safety section");
        } catch (const rig::RegisterMapError& e) {
            const QString msg = QString::fromUtf8(e.what());
            for (const QString& part : expect.split('|')) QVERIFY2(msg.contains(part), qPrintable(msg + "  [missing: " + part + "]"));
        }
    }

    // The default map names the virtual rig's status bits; a status word with two of them set
    // is written with its register, its hex value and both names; the fault bits' remedies
    // come in bit order; the names survive toJson() and a map without bits names none.
    void statusBitsOfTheDefaultMap() {
        const RegisterMap m = RegisterMap::defaultMap();
        const auto sw = m.statusMeaning();
        QVERIFY(sw);
        QCOMPARE(sw->address, 5);
        QCOMPARE(sw->faultMask, std::uint16_t(rig::kStatusWatchdog | rig::kStatusDeviceFault));
        QCOMPARE(sw->bits[1].name, std::string("watchdog: heartbeat not changing"));
        QVERIFY(!sw->bits[1].remedy.empty());
        const std::string text = sw->describe(rig::kStatusWatchdog | rig::kStatusFaultInjected);
        QCOMPARE(text, std::string("status word (holding register 5) = 0x000a: bit 1 watchdog: heartbeat not changing, "
                                   "bit 3 fault injection active (fault_injection register non-zero)"));
        QCOMPARE(sw->describe(0), std::string("status word (holding register 5) = 0x0000: no bit set"));
        QVERIFY(sw->describe(1u << 9).find("bit 9 (not named in the register map)") != std::string::npos);
        // Remedies of the set fault bits only (bit 3 is not a fault bit), in bit order.
        const auto r = sw->remedies(0x000e);
        QCOMPARE(r.size(), std::size_t{2});
        QCOMPARE(r[0], sw->bits[1].remedy);
        QCOMPARE(r[1], sw->bits[2].remedy);
        QVERIFY(sw->remedies(rig::kStatusFaultInjected | rig::kStatusEnabled).empty());
        const RegisterMap back = RegisterMap::fromJson(m.toJson(), "round trip");
        for (int b = 0; b < rig::kStatusBitCount; ++b) {
            QCOMPARE(back.statusBits[static_cast<std::size_t>(b)].name, m.statusBits[static_cast<std::size_t>(b)].name);
            QCOMPARE(back.statusBits[static_cast<std::size_t>(b)].remedy,
                     m.statusBits[static_cast<std::size_t>(b)].remedy);
        }
        const RegisterMap coupler =
            RegisterMap::loadFile(EHSS_SOURCE_DIR "/resources/register-maps/example-coupler-input-image.json");
        QCOMPARE(coupler.statusMeaning()->describe(0x0004),
                 std::string("status word (input register 5) = 0x0004: bit 2 (not named in the register map)"));
        const RegisterMap beckhoff =
            RegisterMap::loadFile(EHSS_SOURCE_DIR "/resources/register-maps/example-beckhoff-bk9000.json");
        QVERIFY(!beckhoff.statusMeaning());
    }

    void safetyLimitsFromTheDefaultMap() {
        const auto l = rig::SafetyLimits::fromMap(RegisterMap::defaultMap(), model::ParameterSet{});
        QCOMPARE(l.positionMin_m, 0.005);
        QCOMPARE(l.commLossTransactions, 3);
        QCOMPARE(l.p12Max_Pa, 200e5);
        // Plausibility band: the eng range widened by 1 % of its span.
        QVERIFY(std::fabs(l.validMax[2] - 252.5e5) < 1.0);
        QVERIFY(std::fabs(l.validMin[0] - -0.004) < 1e-12);
    }

    // The map carries the safety limits: a file that is not exactly one JSON value is refused
    // with its path and the position, never half-read, never a crash.
    void badFiles_data() {
        QTest::addColumn<QByteArray>("text");  // "<dir>": the path is a directory
        QTest::addColumn<QString>("expected");
        const QByteArray map = QByteArray::fromStdString(defaultJson().dump(2));
        QTest::newRow("trailing object") << map + "\n{\"safety\": {}}\n"
                                         << "line " + QString::number(map.count('\n') + 2) + ", column 1: syntax error";
        QTest::newRow("trailing garbage") << map + " x" << "syntax error while parsing value - invalid literal";
        QTest::newRow("number overflow") << QByteArray(R"({"unit_id": 1e999})")
                                         << "line 1, column 13: number '1e999' does not fit a double";
        QTest::newRow("50000 deep") << QByteArray("[").repeated(50000) << "nesting deeper than 64 levels";
        QTest::newRow("directory") << QByteArray("<dir>") << "cannot read the register map: it is a directory";
    }
    void badFiles() {
        QFETCH(QByteArray, text);
        QFETCH(QString, expected);
        QTemporaryDir dir;
        const QString path = dir.filePath("map.json");
        if (text == "<dir>") {
            QVERIFY(QDir().mkdir(path));
        } else {
            QFile f(path);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(text);
        }
        try {
            RegisterMap::loadFile(path.toStdString());
            QFAIL("accepted");
        } catch (const rig::RegisterMapError& e) {
            QVERIFY2(QString(e.what()).startsWith(path + ": ") && QString(e.what()).contains(expected), e.what());
            QVERIFY2(!QString(e.what()).contains("json.exception"), e.what());
        }
    }

    // The reply checks of the Modbus backend (rig/ModbusReply.h), on frames built by hand: the
    // request is transaction 0x0102, unit 1, FC3 reading 2 registers from address 0.
    void modbusReplyChecks_data() {
        QTest::addColumn<QByteArray>("reply");
        QTest::addColumn<int>("expectData");
        QTest::addColumn<int>("check");
        using C = rig::ReplyCheck;
        const QByteArray ok("\x01\x02\x00\x00\x00\x07\x01\x03\x04\x12\x34\xAB\xCD", 13);
        QTest::newRow("ok") << ok << 4 << int(C::Ok);
        QTest::newRow("short") << ok.left(7) << 4 << int(C::Short);
        QTest::newRow("one byte missing") << ok.left(12) << 4 << int(C::WrongLength);
        QTest::newRow("byte count 6") << QByteArray(ok).replace(8, 1, "\x06", 1) << 4 << int(C::WrongLength);
        QTest::newRow("stale") << QByteArray(ok).replace(1, 1, "\x01", 1) << 4 << int(C::Stale);
        QTest::newRow("future transaction") << QByteArray(ok).replace(1, 1, "\x03", 1) << 4 << int(C::Foreign);
        QTest::newRow("protocol 1") << QByteArray(ok).replace(3, 1, "\x01", 1) << 4 << int(C::Foreign);
        QTest::newRow("unit 2") << QByteArray(ok).replace(6, 1, "\x02", 1) << 4 << int(C::Foreign);
        QTest::newRow("function 4") << QByteArray(ok).replace(7, 1, "\x04", 1) << 4 << int(C::WrongFunction);
        QTest::newRow("exception") << QByteArray("\x01\x02\x00\x00\x00\x03\x01\x83\x02", 9) << 4
                                   << int(C::Exception);
        QTest::newRow("write echoed") << QByteArray("\x01\x02\x00\x00\x00\x06\x01\x03\x00\x00\x00\x02", 12)
                                      << -1 << int(C::Ok);
        QTest::newRow("write not echoed") << QByteArray("\x01\x02\x00\x00\x00\x06\x01\x03\x00\x00\x00\x03", 12)
                                          << -1 << int(C::NoEcho);
    }
    void modbusReplyChecks() {
        QFETCH(QByteArray, reply);
        QFETCH(int, expectData);
        QFETCH(int, check);
        const std::uint8_t request[12] = {0x01, 0x02, 0, 0, 0, 6, 1, 3, 0, 0, 0, 2};
        const auto v = rig::checkReply(reinterpret_cast<const std::uint8_t*>(reply.constData()),
                                       static_cast<int>(reply.size()), request, expectData);
        QCOMPARE(int(v.check), check);
        if (v.check == rig::ReplyCheck::Exception) QCOMPARE(v.exceptionCode, 2);
        if (v.check == rig::ReplyCheck::Ok && expectData > 0) {
            std::uint16_t regs[2] = {};
            rig::decodeRegisters(reinterpret_cast<const std::uint8_t*>(reply.constData()), 2, regs);
            QCOMPARE(regs[0], std::uint16_t(0x1234));
            QCOMPARE(regs[1], std::uint16_t(0xABCD));
        }
    }

    void missingFileNamesThePath() {
        try {
            RegisterMap::loadFile("/nonexistent/map.json");
            QFAIL("no error");
        } catch (const rig::RegisterMapError& e) {
            QVERIFY(QString(e.what()).contains("/nonexistent/map.json"));
        }
    }
};

QTEST_APPLESS_MAIN(TestRegisterMap)
#include "tst_register_map.moc"
