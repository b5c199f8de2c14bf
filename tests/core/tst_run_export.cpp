// A run's export header names the plant its own parameters describe (issue "The GUI tells
// the truth", item 6): alpha-study's factors are "nonideal" and one factor changed is "custom",
// whatever profile name the run record carries (a setup box once said "reference" there); a
// hardware run's plant is the rig's own.
#include <QTemporaryDir>
#include <QtTest>

#include "experiment/Experiment.h"
#include "io/Recording.h"
#include "model/PlantProfile.h"
#include "session/RunExport.h"
#include "session/RunHistory.h"

using namespace ehss;

class TestRunExport : public QObject {
    Q_OBJECT
private slots:
    void headerProfileFollowsTheParameters_data() {
        QTest::addColumn<QString>("backend");
        QTest::addColumn<double>("coulombFactor");  // NaN: alpha-study's own
        QTest::addColumn<QString>("profile");
        QTest::newRow("alpha-study's factors") << "sim" << std::nan("") << "nonideal";
        QTest::newRow("one factor changed") << "sim" << 2.0 << "custom";
        QTest::newRow("reference factors") << "sim" << -1.0 << "reference";
        QTest::newRow("rig") << "modbus://127.0.0.1:1502" << std::nan("") << "hardware modbus://127.0.0.1:1502";
    }
    void headerProfileFollowsTheParameters() {
        QFETCH(QString, backend);
        QFETCH(double, coulombFactor);
        QFETCH(QString, profile);
        session::RunRecord run;
        run.id = 1;
        run.label = "run 1";
        run.experiment = experiment::makeBuiltinExperiment("alpha-study");
        run.controller = "absmc";
        run.backend = backend.toStdString();
        run.profile = "reference";  // a stale name: the header must not repeat it
        run.params = run.experiment.applyTo(model::ParameterSet{});
        if (coulombFactor > 0) run.params.set("profile.coulomb_friction_factor", coulombFactor);
        if (coulombFactor < 0) model::applyProfile(run.params, model::PlantProfile::Reference);
        run.store.setLanes({static_cast<int>(model::SupplyKind::LoadSensing)});
        for (int k = 0; k < 3; ++k) {
            experiment::Sample s;
            s.tick = static_cast<std::uint64_t>(k);
            s.supply = static_cast<int>(model::SupplyKind::LoadSensing);
            s.t_s = 1e-3 * k;
            run.store.append(s);
        }
        QTemporaryDir dir;
        const std::string path = dir.filePath("run.csv").toStdString();
        session::exportRunCsv(path, run);
        const auto rec = io::readRecording(path, [](const std::vector<std::string>&, const double*) {});
        QCOMPARE(QString::fromStdString(rec.info.profile), profile);
        QCOMPARE(rec.info.params.get("profile.flow_gain_factor"), run.params.get("profile.flow_gain_factor"));
    }
};

QTEST_MAIN(TestRunExport)
#include "tst_run_export.moc"
