// Parameter metadata, validation and JSON files: each class of bad input gives an error that
// names the key, the value, the unit and the allowed range, and leaves the set unchanged.
#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

#include <nlohmann/json.hpp>

#include "model/Number.h"
#include "model/Parameters.h"

using ehss::model::ParameterError;
using ehss::model::ParameterRegistry;
using ehss::model::ParameterSet;

class TestParameters : public QObject {
    Q_OBJECT
private slots:
    void everySpecIsConsistent() {
        const auto& specs = ParameterRegistry::instance().specs();
        QVERIFY(specs.size() > 40);
        for (const auto& s : specs) {
            QVERIFY2(s.min <= s.defaultValue && s.defaultValue <= s.max, s.key.c_str());
            QVERIFY2(!s.unit.empty() && !s.description.empty(), s.key.c_str());
            QVERIFY2(s.key.find('.') != std::string::npos, s.key.c_str());
            QCOMPARE(ParameterRegistry::instance().indexOf(s.key),
                     static_cast<std::size_t>(&s - specs.data()));
        }
        ParameterSet defaults;
        defaults.validate();  // the reference configuration is valid
        QVERIFY(defaults.changedKeys().empty());
    }

    void paperValues() {
        ParameterSet p;
        QCOMPARE(p.get("plant.bulk_modulus"), 1e9);
        QCOMPARE(p.get("valve.flow_gain"), 8.8e-7);
        QCOMPARE(p.get("absmc.k3"), 135.0);
        QCOMPARE(p.get("vspc.sigma2"), 0.05);
        QCOMPARE(p.get("supply.k_rv") * p.get("supply.u_rv_max"), 50e5);  // 10 V -> 50 bar
    }

    void badSet_data() {
        QTest::addColumn<QString>("key");
        QTest::addColumn<double>("value");
        QTest::addColumn<QString>("expected");
        QTest::newRow("below range") << "plant.mass" << -1.0 << "'plant.mass' = -1 kg is out of range; allowed range [0.1, 10000] kg";
        QTest::newRow("above range") << "vspc.alpha" << 1.5 << "'vspc.alpha' = 1.5 is out of range; allowed range [0.05, 1]";
        QTest::newRow("nan") << "absmc.k1" << std::nan("") << "'absmc.k1' = NaN 1/s is not a finite number";
        QTest::newRow("inf") << "plant.bulk_modulus" << HUGE_VAL << "'plant.bulk_modulus' = Inf Pa is not a finite number";
        QTest::newRow("not integer") << "valve.check_valve" << 0.5 << "must be a whole number in [0, 1]";
        QTest::newRow("unknown key") << "plant.masss" << 1.0 << "unknown parameter 'plant.masss'";
        QTest::newRow("unknown with hint") << "absmc.alpha" << 1.0 << "did you mean 'vspc.alpha'";
    }
    void badSet() {
        QFETCH(QString, key);
        QFETCH(double, value);
        QFETCH(QString, expected);
        ParameterSet p;
        try {
            p.set(key.toStdString(), value);
            QFAIL("no error");
        } catch (const ParameterError& e) {
            QVERIFY2(QString(e.what()).contains(expected), e.what());
        }
        QVERIFY(p == ParameterSet{});
    }

    void assignParsesNumbersOnly_data() {
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("expected");
        QTest::newRow("no equals") << "vspc.alpha" << "expected KEY=VALUE";
        QTest::newRow("not a number") << "vspc.alpha=high" << "'vspc.alpha' = 'high' is not a number";
        QTest::newRow("trailing text") << "plant.mass=15kg" << "'plant.mass' = '15kg' is not a number";
        QTest::newRow("empty value") << "plant.mass=" << "is not a number";
    }
    void assignParsesNumbersOnly() {
        QFETCH(QString, text);
        QFETCH(QString, expected);
        ParameterSet p;
        try {
            p.assign(text.toStdString());
            QFAIL("no error");
        } catch (const ParameterError& e) {
            QVERIFY2(QString(e.what()).contains(expected), e.what());
        }
        p.assign("vspc.alpha=0.7");
        QCOMPARE(p.get("vspc.alpha"), 0.7);
    }

    // A switch with named values takes the name on --set and in JSON; a wrong name is refused
    // with the list of names, and nothing changes.
    // The one strict number parser: what it accepts, and the one message for what it does not.
    void strictNumber_data() {
        QTest::addColumn<QString>("text");
        QTest::addColumn<double>("value");    // when accepted
        QTest::addColumn<QString>("message");  // empty: accepted
        QTest::newRow("integer") << "42" << 42.0 << "";
        QTest::newRow("plus sign") << "+0.5" << 0.5 << "";
        QTest::newRow("leading point") << "-.25" << -0.25 << "";
        QTest::newRow("exponent") << "1e-3" << 1e-3 << "";
        QTest::newRow("spaces around") << " 7\t" << 7.0 << "";
        QTest::newRow("at the upper bound") << "100" << 100.0 << "";
        QTest::newRow("empty") << "" << 0.0 << "gain = '' is not a number";
        QTest::newRow("blank") << "  " << 0.0 << "gain = '  ' is not a number";
        QTest::newRow("trailing unit") << "15kg" << 0.0 << "gain = '15kg' is not a number";
        QTest::newRow("decimal comma") << "1,5" << 0.0 << "gain = '1,5' is not a number";
        QTest::newRow("hexadecimal") << "0x10" << 0.0 << "gain = '0x10' is not a number";
        QTest::newRow("two signs") << "+-1" << 0.0 << "gain = '+-1' is not a number";
        QTest::newRow("exponent only") << "1e" << 0.0 << "gain = '1e' is not a number";
        QTest::newRow("inf") << "inf" << 0.0 << "gain = 'inf' is out of range; allowed [-1, 100] V";
        QTest::newRow("nan") << "nan" << 0.0 << "gain = 'nan' is out of range; allowed [-1, 100] V";
        QTest::newRow("overflow") << "1e999" << 0.0 << "gain = '1e999' is out of range; allowed [-1, 100] V";
        QTest::newRow("above") << "100.5" << 0.0 << "gain = '100.5' is out of range; allowed [-1, 100] V";
        QTest::newRow("below") << "-2" << 0.0 << "gain = '-2' is out of range; allowed [-1, 100] V";
        QTest::newRow("long value capped") << QString(5000, QLatin1Char('9')) + "x" << 0.0
                                           << "gain = '" + QString(80, QLatin1Char('9')) + "...' is not a number";
    }
    void strictNumber() {
        QFETCH(QString, text);
        QFETCH(double, value);
        QFETCH(QString, message);
        const std::string t = text.toStdString();
        try {
            const double v = ehss::model::parseNumber(t, "gain", "V", -1.0, 100.0);
            QVERIFY2(message.isEmpty(), "accepted a bad number");
            QCOMPARE(v, value);
        } catch (const std::invalid_argument& e) {
            QCOMPARE(QString(e.what()), message);
        }
    }
    void strictNumberNonFiniteForRecordings() {
        double v = 0.0;
        using ehss::model::NonFinite;
        using ehss::model::NumberStatus;
        QCOMPARE(ehss::model::toNumber("nan", v), NumberStatus::OutOfRange);
        QCOMPARE(ehss::model::toNumber("-inf", v, NonFinite::Accept), NumberStatus::Ok);
        QVERIFY(std::isinf(v) && v < 0);
        QCOMPARE(ehss::model::toNumber("nan", v, NonFinite::Accept), NumberStatus::Ok);
        QVERIFY(std::isnan(v));
        QCOMPARE(ehss::model::toNumber("1e999", v, NonFinite::Accept), NumberStatus::OutOfRange);
        QCOMPARE(ehss::model::toNumber("nanx", v, NonFinite::Accept), NumberStatus::NotANumber);
    }

    void choiceNames() {
        ParameterSet p;
        p.assign("supply.model=physical");
        QCOMPARE(p.get("supply.model"), 1.0);
        p.assign("supply.model=lumped");
        QCOMPARE(p.get("supply.model"), 0.0);
        p.assign("supply.model=1");
        QCOMPARE(p.get("supply.model"), 1.0);
        try {
            p.assign("supply.model=hydrostatic");
            QFAIL("no error");
        } catch (const ParameterError& e) {
            QVERIFY2(QString(e.what()).contains("'supply.model' = 'hydrostatic' is not a number or a choice name"), e.what());
            QVERIFY2(QString(e.what()).contains("0 = lumped, 1 = physical"), e.what());
        }
        QCOMPARE(p.get("supply.model"), 1.0);
        ParameterSet j;
        j.mergeJson(nlohmann::json::parse(R"({"supply": {"model": "physical"}})"), "setup.json");
        QCOMPARE(j.get("supply.model"), 1.0);
        try {
            j.mergeJson(nlohmann::json::parse(R"({"supply": {"model": "Physical"}})"), "setup.json");
            QFAIL("no error");
        } catch (const ParameterError& e) {
            QVERIFY2(QString(e.what()).contains("setup.json: parameter 'supply.model'"), e.what());
            QVERIFY2(QString(e.what()).contains("0 = lumped, 1 = physical"), e.what());
        }
        // Names are only for switches that have them.
        QVERIFY_THROWS_EXCEPTION(ParameterError, p.assign("vspc.alpha=physical"));
    }

    void crossFieldRules() {
        ParameterSet p;
        p.set("plant.rod_diameter", 0.045);
        QVERIFY_THROWS_EXCEPTION(ParameterError, p.validate());
        ParameterSet q;
        q.set("absmc.theta2_init", 250);
        try {
            q.validate();
            QFAIL("no error");
        } catch (const ParameterError& e) {
            QVERIFY2(QString(e.what()).contains("absmc.theta2_init"), e.what());
        }
    }

    void jsonRoundTrip() {
        ParameterSet p;
        p.set("vspc.alpha", 0.7);
        p.set("plant.load_force", -250.0);
        QTemporaryDir dir;
        const std::string path = dir.filePath("p.json").toStdString();
        p.saveFile(path);
        ParameterSet q;
        q.loadFile(path);
        QVERIFY(q == p);
        // nested form is accepted too
        ParameterSet r;
        r.mergeJson(nlohmann::json::parse(R"({"vspc": {"alpha": 0.7}, "plant": {"load_force": -250}})"));
        QVERIFY(r == p);
    }

    void badJson_data() {
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("expected");
        QTest::newRow("unknown key") << R"({"vspc.alpha": 0.8, "plant.colour": 3})" << "unknown parameter 'plant.colour'";
        QTest::newRow("wrong type") << R"({"vspc.alpha": "0.8"})" << "'vspc.alpha' must be a number in 1, got string \"0.8\"";
        QTest::newRow("out of range") << R"({"supply.p_fix": 1e9})" << "'supply.p_fix' = 1e+09 Pa is out of range; allowed range [100000, 3.5e+07] Pa";
        QTest::newRow("not an object") << R"([1, 2])" << "expected a JSON object";
        QTest::newRow("cross field") << R"({"absmc.theta1_min": 400})" << "must be smaller than 'absmc.theta1_max'";
    }
    void badJson() {
        QFETCH(QString, text);
        QFETCH(QString, expected);
        ParameterSet p;
        p.set("vspc.alpha", 0.9);
        const ParameterSet before = p;
        try {
            p.mergeJson(nlohmann::json::parse(text.toStdString()), "setup.json");
            QFAIL("no error");
        } catch (const ParameterError& e) {
            QVERIFY2(QString(e.what()).contains(expected), e.what());
            QVERIFY2(QString(e.what()).startsWith("setup.json"), e.what());
        }
        QVERIFY(p == before);  // all or nothing
    }

    // Bad parameter files: the message names the file, the position or key and the problem
    // (never a raw library message), and nothing deeper than a few levels is walked.
    void badFiles_data() {
        QTest::addColumn<QString>("text");  // "<dir>": the path is a directory
        QTest::addColumn<QString>("expected");
        QTest::newRow("number overflows a double") << R"({"vspc.alpha": 1e999})"
                                                   << "line 1, column 16: number '1e999' does not fit a double";
        QTest::newRow("negative overflow") << "{\n \"plant.load_force\": -2e400}"
                                           << "line 2, column 22: number '-2e400' does not fit a double";
        QTest::newRow("directory") << "<dir>" << "cannot read the parameter file: it is a directory";
        QTest::newRow("object 50000 deep") << QString("{\"a\":").repeated(50000) + "1" + QString("}").repeated(50000)
                                           << "nesting deeper than 64 levels";
        QTest::newRow("array 50000 deep") << QString("[").repeated(50000) + QString("]").repeated(50000)
                                          << "line 1, column 65: nesting deeper than 64 levels";
        QTest::newRow("parameters nested 6 deep") << R"({"a": {"b": {"c": {"d": {"e": {"f": 1}}}}}})"
                                                  << "parameter object 'a.b.c.d' is nested 5 levels deep; at most 4";
        QTest::newRow("long value capped") << "{\"vspc.alpha\": \"" + QString("x").repeated(8000) + "\"}"
                                           << "got string \"" + QString("x").repeated(79) + "...;";
        QTest::newRow("trailing content") << R"({"vspc.alpha": 0.8} {"vspc.alpha": 0.9})"
                                          << "line 1, column 21: syntax error while parsing value - unexpected";
    }
    void badFiles() {
        QFETCH(QString, text);
        QFETCH(QString, expected);
        QTemporaryDir dir;
        const QString path = dir.filePath("p.json");
        if (text == "<dir>") {
            QVERIFY(QDir().mkdir(path));
        } else {
            QFile f(path);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(text.toUtf8());
        }
        ParameterSet p;
        try {
            p.loadFile(path.toStdString());
            QFAIL("no error");
        } catch (const ParameterError& e) {
            const QString m = e.what();
            QVERIFY2(m.startsWith(path + ": ") && m.contains(expected), e.what());
            QVERIFY2(!m.contains("json.exception") && m.size() < 400, e.what());
        }
    }

    // A parameter object nested 50,000 levels (built, not parsed) is refused before it is walked.
    void deepObjectRefused() {
        nlohmann::json j = nlohmann::json::object();
        nlohmann::json* leaf = &j;
        for (int i = 0; i < 50000; ++i) leaf = &((*leaf)["plant"] = nlohmann::json::object());
        ParameterSet p;
        try {
            p.mergeJson(j, "deep.json");
            QFAIL("no error");
        } catch (const ParameterError& e) {
            QVERIFY2(QString(e.what()).startsWith("deep.json: parameter object 'plant.plant.plant.plant"), e.what());
        }
    }

    void unreadableFiles() {
        QTemporaryDir dir;
        ParameterSet p;
        try {
            p.loadFile(dir.filePath("missing.json").toStdString());
            QFAIL("no error");
        } catch (const ParameterError& e) {
            QVERIFY(QString(e.what()).contains("cannot open"));
        }
        const QString bad = dir.filePath("bad.json");
        QFile f(bad);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("{\"vspc.alpha\": 0.8,");
        f.close();
        try {
            p.loadFile(bad.toStdString());
            QFAIL("no error");
        } catch (const ParameterError& e) {
            QVERIFY(QString(e.what()).contains("not valid JSON"));
        }
    }
};

QTEST_GUILESS_MAIN(TestParameters)
#include "tst_parameters.moc"
