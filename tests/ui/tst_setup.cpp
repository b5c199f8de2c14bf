// The GUI tells the truth about the setup and the runs (issue "The GUI tells the truth", items
// 6 and 7): an experiment named at launch (or chosen) runs its own parameters and the last
// session's changes are only offered; the setup dock marks and lists what differs from the
// experiment's defaults; the Profile box, the description and the export header follow the
// parameters in force; the runs table has alpha and a column per differing parameter; overlay
// labels name the difference (another experiment's marked); the status bar's time is the shown
// run's. Offscreen, a fresh window and a temporary settings file per test (WindowFixture).
#include <QComboBox>
#include <QFrame>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QStandardItemModel>
#include <QTabWidget>
#include <QTableWidget>
#include <QTreeWidget>
#include <QtTest>

#include <fstream>

#include "RunsPanel.h"
#include "SetupPanel.h"
#include "TuningPanel.h"
#include "WindowFixture.h"
#include "experiment/Experiment.h"
#include "io/Recording.h"
#include "model/PlantProfile.h"

using namespace ehss;
using ui::MainWindow;

namespace {
model::ParameterSet ownParameters(const std::string& builtin) {
    return experiment::makeBuiltinExperiment(builtin).applyTo(model::ParameterSet{});
}
QString differenceCell(const QTreeWidget* list, const QString& label, int column) {
    for (int i = 0; i < list->topLevelItemCount(); ++i) {
        if (list->topLevelItem(i)->text(0) == label) return list->topLevelItem(i)->text(column);
    }
    return QStringLiteral("(no row %1)").arg(label);
}
// A short experiment on alpha-study's plant (its non-ideal factors, p_fix, Q_fix), so a test
// runs it to the end in well under a second of simulated time.
void writeShortExperiment(const QString& path, const std::string& id, double duration_s) {
    std::ofstream(path.toStdString())
        << R"({"id": ")" << id << R"(", "duration_s": )" << duration_s
        << R"(, "reference": {"type": "steps", "start_m": 0.05, "moves": [[0.05, 0.1, 0.06]]},
              "parameters": {"vspc.alpha": 0.86, "supply.p_fix": 8000000,
                             "profile.bulk_modulus_factor": 0.8, "profile.flow_gain_factor": 0.95,
                             "profile.coulomb_friction_factor": 3, "profile.spool_time_constant": 0.004,
                             "sensor.velocity_from_position": 1, "sensor.velocity_filter_tau": 0.002}})";
}
}  // namespace

class TestSetup : public uitest::WindowFixture {
    Q_OBJECT
private slots:
    // Item 6: a session on alpha-study with alpha 0.75, quit; the next launch names harmonic
    // (as ehss-lab --experiment harmonic does after restoring the last setup): harmonic's own
    // parameters are in force and go to the run; alpha 0.75 is offered, applied only on Restore.
    void launchWithExperimentRunsItsOwnParameters() {
        MainWindow& w = window();
        QVERIFY(w.selectExperiment("alpha-study"));
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.75"));
        QVERIFY(w.close());

        MainWindow& w2 = fresh();
        // Without --experiment: the last setup, with its difference in view.
        QCOMPARE(w2.experiment().id, std::string("alpha-study"));
        QCOMPARE(w2.parameters().get("vspc.alpha"), 0.75);
        QCOMPARE(w2.setupPanel()->differingKeys(), std::vector<std::string>{"vspc.alpha"});
        QVERIFY(w2.findChild<QFrame*>("restoreOffer")->isHidden());

        QVERIFY(w2.selectExperiment("harmonic"));  // main.cpp: --experiment harmonic
        const model::ParameterSet harmonic = ownParameters("harmonic");
        QVERIFY(w2.parameters() == harmonic);
        QVERIFY(w2.setupPanel()->differingKeys().empty());
        QCOMPARE(w2.findChild<QComboBox*>("profileBox")->currentText(), QString("reference"));
        QVERIFY2(w2.setupPanel()->description().contains("alpha 0.86"), qPrintable(w2.setupPanel()->description()));
        auto* offer = w2.findChild<QFrame*>("restoreOffer");
        QVERIFY(!offer->isHidden());
        const QString offerText = w2.findChild<QLabel*>("restoreOfferText")->text();
        QVERIFY2(offerText.contains("alpha 0.75") && offerText.contains("last session"), qPrintable(offerText));
        // Only what the user changed is offered, not alpha-study's own p_fix or plant.
        const auto offered = w2.setupPanel()->offeredValues();
        QCOMPARE(offered.size(), std::size_t{1});
        QCOMPARE(offered.front().first, std::string("vspc.alpha"));
        QCOMPARE(offered.front().second, 0.75);

        // The run takes what is in force.
        w2.setSpeed(10.0);
        QVERIFY(w2.startRun());
        QVERIFY(w2.shownRun());
        QVERIFY(w2.shownRun()->params == harmonic);
        QCOMPARE(w2.shownRun()->experiment.id, std::string("harmonic"));
        w2.stopRun();
        QTRY_VERIFY_WITH_TIMEOUT(!w2.bridge()->isActive(), 30000);

        // Restore: an edit like a typed one; the marker, the list and the description follow.
        w2.findChild<QPushButton*>("restoreOfferRestore")->click();
        QCOMPARE(w2.parameters().get("vspc.alpha"), 0.75);
        QVERIFY(offer->isHidden());
        QCOMPARE(w2.setupPanel()->differingKeys(), std::vector<std::string>{"vspc.alpha"});
        QVERIFY2(w2.setupPanel()->description().contains("alpha 0.75"), qPrintable(w2.setupPanel()->description()));
        QVERIFY(w2.eventLogLines().join("\n").contains("vspc.alpha: 0.86 → 0.75"));
    }

    // Choosing another experiment in the setup dock: its own parameters, the edits offered;
    // Dismiss keeps the experiment's own.
    void choosingAnExperimentOffersTheEdits() {
        MainWindow& w = window();
        QVERIFY(w.tuning()->enter("vspc.sigma1", "0.9"));
        auto* box = w.findChild<QComboBox*>("experimentBox");
        box->setCurrentIndex(box->findText("multistep"));
        QCOMPARE(w.experiment().id, std::string("multistep"));
        QVERIFY(w.parameters() == ownParameters("multistep"));
        QCOMPARE(w.setupPanel()->offeredValues().size(), std::size_t{1});
        QVERIFY2(w.eventLogLines().last().contains("not applied") && w.eventLogLines().last().contains("sigma1"),
                 qPrintable(w.eventLogLines().last()));
        w.findChild<QPushButton*>("restoreOfferDismiss")->click();
        QVERIFY(w.findChild<QFrame*>("restoreOffer")->isHidden());
        QVERIFY(w.parameters() == ownParameters("multistep"));
    }

    // The marker and the list follow each edit: label, value, default and unit.
    void differenceListFollowsEdits() {
        MainWindow& w = window();
        auto* marker = w.findChild<QLabel*>("setupDifferencesMarker");
        auto* list = w.findChild<QTreeWidget*>("setupDifferences");
        QVERIFY(marker && list);
        QVERIFY2(marker->text().contains("own parameters"), qPrintable(marker->text()));
        QVERIFY(list->isHidden());
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.8"));
        QVERIFY(w.tuning()->enter("supply.p_fix", "80"));
        QVERIFY2(marker->text().contains("2 parameters differ"), qPrintable(marker->text()));
        QVERIFY(!list->isHidden());
        QCOMPARE(list->topLevelItemCount(), 2);
        QCOMPARE(differenceCell(list, "alpha", 1), QString("0.8"));
        QCOMPARE(differenceCell(list, "alpha", 2), QString("0.86"));
        QCOMPARE(differenceCell(list, "p_fix", 1), QString("80"));
        QCOMPARE(differenceCell(list, "p_fix", 2), QString("50"));
        QCOMPARE(differenceCell(list, "p_fix", 3), QString("bar"));
        QVERIFY2(w.setupPanel()->description().contains("p_fix 80 bar"), qPrintable(w.setupPanel()->description()));
        w.tuning()->restoreAllDefaults();
        QCOMPARE(list->topLevelItemCount(), 0);
        QVERIFY(marker->text().contains("own parameters"));
    }

    // The Profile box names the plant the parameters describe: alpha-study's factors are the
    // non-ideal profile, one factor changed is "custom" (shown, not choosable); the export
    // header's "profile" says the same.
    void profileInForceAndExportHeaderAgree() {
        MainWindow& w = window();
        auto* profile = w.findChild<QComboBox*>("profileBox");
        QVERIFY(w.selectExperiment("alpha-study"));
        QCOMPARE(profile->currentText(), QString("nonideal"));
        QVERIFY2(w.setupPanel()->description().contains("plant nonideal"), qPrintable(w.setupPanel()->description()));
        const QString shortExp = tmp("short-nonideal.json");
        writeShortExperiment(shortExp, "short-nonideal", 0.3);
        QVERIFY(w.selectExperiment(shortExp));
        QCOMPARE(profile->currentText(), QString("nonideal"));
        QVERIFY(runToEnd(w));
        QVERIFY(w.exportCsv(tmp("nonideal.csv")));
        QVERIFY(w.tuning()->enter("profile.coulomb_friction_factor", "2"));
        QCOMPARE(profile->currentText(), QString("custom"));
        auto* model = qobject_cast<QStandardItemModel*>(profile->model());
        QVERIFY(model && !model->item(profile->currentIndex())->isEnabled());
        QVERIFY(runToEnd(w));
        QVERIFY(w.exportCsv(tmp("custom.csv")));
        auto header = [](const QString& path) {
            return io::readRecording(path.toStdString(), [](const std::vector<std::string>&, const double*) {});
        };
        const auto nonideal = header(tmp("nonideal.csv"));
        QCOMPARE(nonideal.info.profile, std::string("nonideal"));
        QCOMPARE(nonideal.info.params.get("profile.flow_gain_factor"), 0.95);
        QCOMPARE(header(tmp("custom.csv")).info.profile, std::string("custom"));
        // Choosing the reference profile sets its factors: a difference from this experiment.
        profile->setCurrentIndex(profile->findText("reference"));
        QCOMPARE(model::describeProfile(w.parameters()), std::string("reference"));
        QCOMPARE(profile->findText("custom"), -1);
        QVERIFY2(w.setupPanel()->description().contains("plant reference (the experiment's: nonideal)"),
                 qPrintable(w.setupPanel()->description()));
    }

    // Item 7: alpha and every differing parameter in the runs table; overlays labelled by the
    // difference; another experiment's overlay marked; the status time is the shown run's.
    void runsLabelledByWhatDiffers() {
        MainWindow& w = window();
        const QString a = tmp("a.json"), b = tmp("b.json");
        writeShortExperiment(a, "short-a", 0.3);
        writeShortExperiment(b, "short-b", 0.6);
        QVERIFY(w.selectExperiment(a));
        QVERIFY(runToEnd(w));
        const int first = w.shownRun()->id;
        QVERIFY(w.tuning()->enter("vspc.alpha", "0.75"));
        QVERIFY(w.tuning()->enter("supply.p_fix", "60"));
        QVERIFY(runToEnd(w));
        const int second = w.shownRun()->id;
        ui::RunsPanel* panel = w.runsPanel();
        QTableWidget* t = panel->table();
        QCOMPARE(t->horizontalHeaderItem(ui::RunsPanel::kAlpha)->text(), QString("alpha"));
        QCOMPARE(panel->differingColumns(), std::vector<std::string>{"supply.p_fix"});
        const int pfix = panel->parameterColumn("supply.p_fix");
        QCOMPARE(pfix, int(ui::RunsPanel::kColumnCount));
        QCOMPARE(t->horizontalHeaderItem(pfix)->text(), QString("p_fix [bar]"));
        QCOMPARE(t->horizontalHeader()->visualIndex(pfix), ui::RunsPanel::kAlpha + 1);  // beside alpha
        QCOMPARE(panel->runAt(0), second);
        QCOMPARE(t->item(0, ui::RunsPanel::kAlpha)->text(), QString("0.75"));
        QCOMPARE(t->item(0, pfix)->text(), QString("60"));
        const int firstRow = t->rowCount() - 1;
        QCOMPARE(panel->runAt(firstRow), first);
        QCOMPARE(t->item(firstRow, ui::RunsPanel::kAlpha)->text(), QString("0.86"));
        QCOMPARE(t->item(firstRow, pfix)->text(), QString("80"));

        // The first run over the second: named by what differs, alpha first.
        QVERIFY(w.overlayRun(first));
        auto* overlay = w.findChild<QLabel*>("overlayLabel");
        QCOMPARE(overlay->text(), QString("overlay: alpha 0.86, p_fix 80 bar · run %1").arg(first));

        // The status bar: the shown run's time and duration, whatever ran or was chosen since.
        QVERIFY(w.selectExperiment(b));
        QVERIFY(runToEnd(w));
        const int third = w.shownRun()->id;
        QVERIFY(w.findChild<QLabel*>("statusTime")->text().endsWith("/ 0.6 s"));
        QVERIFY(w.showRun(first));
        const QString time = w.findChild<QLabel*>("statusTime")->text();
        QVERIFY2(time.endsWith("/ 0.3 s") && time.startsWith("t = 0.3"), qPrintable(time));

        // Another experiment's run overlaid: marked as such.
        QVERIFY(w.overlayRun(third));
        QVERIFY2(overlay->text().startsWith("overlay: other experiment short-b"), qPrintable(overlay->text()));
        QVERIFY(w.overlayRun(second));
        QCOMPARE(overlay->text(), QString("overlay: alpha 0.75, p_fix 60 bar · run %1").arg(second));
        // EHSS_SCREENSHOT_DIR: the charts with the overlay and the runs page, to look at.
        if (const QString dir = qEnvironmentVariable("EHSS_SCREENSHOT_DIR"); !dir.isEmpty()) {
            w.redrawNow();
            QTest::qWait(100);  // the legends and the overlay label laid out
            w.grab().save(dir + "/setup-overlay-charts.png");
            auto* tabs = w.findChild<QTabWidget*>("centralTabs");
            tabs->setCurrentWidget(panel);
            QTest::qWait(50);
            w.grab().save(dir + "/setup-runs-table.png");
        }
    }
};

QTEST_MAIN(TestSetup)
#include "tst_setup.moc"
