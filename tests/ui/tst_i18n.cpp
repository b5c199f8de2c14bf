// German under the offscreen platform: Translations installs Qt's own qtbase_de.qm beside the
// application's translation, so QMessageBox and QFileDialog show German texts, and says so
// (English for Qt's strings) when that file is missing; every help page has a German page with
// the same links, anchors and headings; with German active the main window's help shows the
// German pages, and a page without a German version falls back to English, page by page (the
// German links are crawled by tst_ui_help's linksResolveAndAreFollowed); the tabified docks'
// tab titles are not elided.
#include <QAbstractButton>
#include <QAction>
#include <QDockWidget>
#include <QDir>
#include <QFileDialog>
#include <QLabel>
#include <QMessageBox>
#include <QSettings>
#include <QStyle>
#include <QTabBar>
#include <QTemporaryDir>
#include <QTextBrowser>
#include <QTextDocument>
#include <QtTest>
#include <QRegularExpression>
#include <memory>

#include "ChartsPanel.h"
#include "EnergyPanel.h"
#include "HelpBrowser.h"
#include "LoopBridge.h"
#include "HelpMarkdown.h"
#include "MainWindow.h"
#include "Translations.h"
#include "TwinCauses.h"
#include "CoreText.h"
#include "plot/NiceTicks.h"
#include "rig/SafetySupervisor.h"
#include "session/RunState.h"
#include "rig/ResidualMonitor.h"

using ehss::ui::HelpBrowser;
using ehss::ui::MainWindow;
using ehss::ui::Translations;
using ehss::ui::twinCauseSources;
using ehss::ui::twinCauseText;
namespace rig = ehss::rig;
namespace session = ehss::session;
using ehss::ui::coreTemplates;
using ehss::ui::coreText;
using ehss::ui::localNumber;
using ehss::ui::niceLabel;
using ehss::ui::num;
using namespace ehss::test;

namespace {

const QString kHelpSourceDir = QStringLiteral(EHSS_SOURCE_DIR "/resources/help");

QStringList markdownFiles(const QString& dir) {
    return QDir(dir).entryList({QStringLiteral("*.md")}, QDir::Files, QDir::Name);
}

// The tabs of the main window's tabified docks whose title does not fit: a QMainWindow elides
// dock tab titles (Qt::ElideRight) when the dock column is narrower than the tabs.
QStringList elidedDockTabs(const QMainWindow& w, int* tabsSeen) {
    QStringList elided;
    for (const QTabBar* bar : w.findChildren<QTabBar*>(Qt::FindDirectChildrenOnly)) {  // not the centre tabs
        if (!bar->isVisible()) continue;
        const int frame = bar->style()->pixelMetric(QStyle::PM_TabBarTabHSpace, nullptr, bar);
        for (int i = 0; i < bar->count(); ++i) {
            ++*tabsSeen;
            const int needed = bar->fontMetrics().size(Qt::TextShowMnemonic, bar->tabText(i)).width() + frame;
            if (bar->tabRect(i).width() < needed) {
                elided << QStringLiteral("'%1' %2 of %3 px").arg(bar->tabText(i)).arg(bar->tabRect(i).width()).arg(needed);
            }
        }
    }
    return elided;
}

QString buttonText(const QMessageBox& box, QMessageBox::StandardButton b) {
    const QAbstractButton* button = box.button(b);
    return button ? button->text() : QStringLiteral("(no button)");
}

}  // namespace

class TestI18n : public QObject {
    Q_OBJECT

private slots:
    void initTestCase() {
        Q_INIT_RESOURCE(ehss_lab);  // ehss_ui is static: its help pages need registering
        QVERIFY(Translations::available().contains("de"));
        QCOMPARE(Translations::current(), QString("en"));
    }

    void cleanup() { QCOMPARE(Translations::current(), QString("en")); }  // each test removes its own

    // Item 1: Qt's own strings follow --lang de (the standard buttons of every dialog).
    void qtStandardButtonsAreGerman() {
        {
            Translations t;
            QString warning;
            QVERIFY(t.install("de", &warning));
            QVERIFY2(warning.isEmpty(), qPrintable(warning));
            QVERIFY2(t.hasQtTranslation(), qPrintable("no qtbase_de.qm in " + Translations::defaultQtTranslationsDir()));
            QMessageBox box(QMessageBox::Warning, "EHSS Lab", "Save the setup?",
                            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
            QCOMPARE(buttonText(box, QMessageBox::Save), QString("Speichern"));
            QCOMPARE(buttonText(box, QMessageBox::Discard), QString("Verwerfen"));
            QCOMPARE(buttonText(box, QMessageBox::Cancel), QString("Abbrechen"));
            // Qt's own file dialog (the one used where the platform has no native dialog).
            QFileDialog dialog(nullptr, "Open setup");
            dialog.setOption(QFileDialog::DontUseNativeDialog);
            auto* lookIn = dialog.findChild<QLabel*>("lookInLabel");
            QVERIFY(lookIn);
            QCOMPARE(lookIn->text(), QString("Suchen in:"));
        }
        QMessageBox english(QMessageBox::Warning, "EHSS Lab", "Save the setup?", QMessageBox::Save);
        QCOMPARE(buttonText(english, QMessageBox::Save), QString("Save"));  // removed with the translation
    }

    // The shadow twin's causes (core English text) are the ones lupdate extracts, and each has
    // its German text.
    void twinCausesAreTranslated() {
        const auto core = rig::twinCauses();
        const auto ui = twinCauseSources();
        QCOMPARE(ui.size(), core.size());
        for (std::size_t i = 0; i < core.size(); ++i) QCOMPARE(QString(ui[i]), QString(core[i]));
        Translations t;
        QVERIFY(t.install("de"));
        for (const char* cause : core) {
            const QString de = twinCauseText(cause);
            QVERIFY2(!de.isEmpty() && de != QString::fromUtf8(cause), cause);
        }
    }

    // Item 16: core's messages (Qt-free, English) are shown in German by template. Every
    // template has its German text (a few read the same in German: listed), and a text built
    // from a template is matched by its own template, none hiding another.
    void everyCoreTemplateIsGermanAndMatchesItsOwnText() {
        Translations t;
        QVERIFY(t.install("de"));
        const QStringList sameInGerman{"t = %1 s", "%1 (VSPC)", "modbus://%1: %2", "alpha = %1"};
        static const QRegularExpression placeholder("%([1-9])");
        int checked = 0;
        for (const QString& tmpl : coreTemplates()) {
            const QString de = QCoreApplication::translate("ehss::core", tmpl.toUtf8().constData());
            if (!sameInGerman.contains(tmpl)) QVERIFY2(de != tmpl, qPrintable("no German for: " + tmpl));
            // Variable parts no template matches (upper-case tokens).
            auto fill = [](QString s) {
                for (int n = 1; n <= 9; ++n) s.replace(QStringLiteral("%%1").arg(n), QStringLiteral("QX%1Q").arg(n));
                return s;
            };
            if (tmpl == "run %1") {  // a number only
                QCOMPARE(coreText(QString("run 3")), QString("Lauf 3"));
                QCOMPARE(coreText(QString("run QX1Q")), QString("run QX1Q"));
                continue;
            }
            const QString english = fill(tmpl);
            QCOMPARE(coreText(english), fill(de));
            ++checked;
        }
        QVERIFY(checked > 100);
    }

    // Issue 20 items 12-14: the new trip texts as core writes them read in German end to end.
    void rigTripsWithTheBackendsWordsAreGerman() {
        Translations t;
        QVERIFY(t.install("de"));
        rig::TripInfo other;
        other.cause = rig::TripCause::OtherMaster;
        other.experimentTime_s = 1.25;
        std::snprintf(other.detail.data(), other.detail.size(), "%s",
                      "modbus://127.0.0.1:1502: another client controls the rig: function 23 refused with exception 6 "
                      "(server device busy)");
        QCOMPARE(coreText(QString::fromStdString(other.describe())),
                 QString("Prüfstand von einem anderen Master belegt bei t = 1,250 s: modbus://127.0.0.1:1502: ein "
                         "anderer Client steuert den Prüfstand: Funktion 23 mit Ausnahme 6 abgelehnt (Gerät "
                         "beschäftigt)"));
        rig::TripInfo slow;
        slow.cause = rig::TripCause::Overload;
        slow.experimentTime_s = 1.902;
        slow.value = 0.31;
        slow.limit = 0.25;
        slow.replyTime_s = 5.14e-3;
        slow.replyMax_s = 5.32e-3;
        slow.replyCount = 100;
        slow.period_s = 1e-3;
        QCOMPARE(coreText(QString::fromStdString(slow.describe())),
                 QString("Regelkreis überlastet: 31 % der Takte übersprungen (Grenze 25 %); Antwortzeit des Prüfstands 5,14 ms "
                         "(Median der letzten 100 Transaktionen, längste 5,32 ms) bei 1,00 ms Regeltakt bei t = 1,902 s"));
    }

    // What core really writes, translated: a run that trips on following error on its VSPC
    // lane and is re-armed; German words, German numbers, no English left.
    void runEventsAndTripsReadInGerman() {
        Translations t;
        QVERIFY(t.install("de"));
        rig::TripInfo trip;
        trip.cause = rig::TripCause::FollowingError;
        trip.lane = 1;
        trip.value = 5.27e-3;
        trip.limit = 5e-3;
        trip.limitTime_s = 0.1;
        trip.experimentTime_s = 5.828;
        const std::string cause = trip.describe({"fixed pump", "VSPC", "load sensing"});
        QCOMPARE(coreText(cause), QString("Schleppfehler: |x - x_d| = 5,3 mm über 5,0 mm länger als 100 ms bei "
                                          "t = 5,828 s (VSPC)"));
        session::RunStateMachine m(true);
        session::RunClock c;
        c.experimentTime_s = -1.25;
        c.approach = true;
        QVERIFY(m.apply(session::RunInput::Start, c).accepted);
        QVERIFY(m.apply(session::RunInput::Activated, c).accepted);
        QVERIFY(!m.apply(session::RunInput::Resume, c).accepted);  // refused: not paused
        QVERIFY(m.apply(session::RunInput::ApproachDone, c).accepted);
        c.experimentTime_s = 5.828;
        c.approach = false;
        QVERIFY(m.apply(session::RunInput::Pause, c).accepted);
        QVERIFY(m.apply(session::RunInput::Trip, c, cause).accepted);
        QVERIFY(m.apply(session::RunInput::Fault, c, "communication loss (timeout) at t = 5.830 s").accepted);
        QVERIFY(m.apply(session::RunInput::Rearm, c).accepted);
        QVERIFY(m.events().size() >= 8);
        if (qEnvironmentVariableIsSet("EHSS_SHOW")) {
            for (const auto& e : m.events()) qInfo("%s | %s", qPrintable(coreText(e.kind)), qPrintable(coreText(e.text)));
        }
        static const QRegularExpression english("\\b(the|run|trip|at|stop|while|rig|approach)\\b");
        for (const auto& e : m.events()) {
            const QString de = coreText(e.text);
            QVERIFY2(!english.match(de).hasMatch(), qPrintable(QString::fromStdString(e.text) + " -> " + de));
            QVERIFY2(coreText(e.kind) != QString::fromStdString(e.kind) || e.kind == "start" || e.kind == "pause",
                     e.kind.c_str());
            QVERIFY2(!de.contains(QRegularExpression("\\d\\.\\d")), qPrintable(de));  // no English decimal point
        }
        QCOMPARE(coreText(m.incompleteReason()), coreText(std::string("tripped: ") + m.tripCause()));
        QVERIFY(coreText(m.incompleteReason()).startsWith("abgeschaltet: Schleppfehler"));
        // Connect failures carry the C library's text.
        QCOMPARE(coreText(std::string("connect failed: Connection refused")),
                 QString("Verbindung fehlgeschlagen: Verbindung abgelehnt"));
        // Numbers the GUI writes itself (axis ticks, parameters) follow the locale too.
        QCOMPARE(niceLabel(1000.25, 2), QString("1000,25"));
        QCOMPARE(num(0.86), QString("0,86"));
        QCOMPARE(localNumber("1502"), QString("1502"));  // no group separators (ports, years)
        QCOMPARE(num(12482.2), QString("12482,2"));
        // A text no template knows stays as it is.
        QCOMPARE(coreText(std::string("rig says: 3.5 bar")), QString("rig says: 3.5 bar"));
    }

    // In English nothing changes: core's text is shown as written.
    void englishShowsCoreTextAsWritten() {
        QCOMPARE(coreText(std::string("safety trip: following error at t = 5.828 s; the run has ended, the output is held safe")),
                 QString("safety trip: following error at t = 5.828 s; the run has ended, the output is held safe"));
        QCOMPARE(niceLabel(1000.25, 2), QString("1000.25"));
    }

    // Without qtbase_de.qm the application is German, Qt's buttons English, and the warning
    // (printed once by ehss-lab on stderr) names the file and the folder.
    void missingQtTranslationWarnsAndKeepsQtStringsEnglish() {
        QTemporaryDir empty;
        QVERIFY(empty.isValid());
        Translations t(empty.path());
        QString warning;
        QVERIFY(t.install("de", &warning));
        QCOMPARE(t.language(), QString("de"));
        QVERIFY(!t.hasQtTranslation());
        QVERIFY2(warning.contains("qtbase_de.qm") && warning.contains(QDir::toNativeSeparators(empty.path())) &&
                     warning.contains("English"),
                 qPrintable(warning));
        QCOMPARE(QCoreApplication::translate("ehss::ui::MainWindow", "&Help"), QString("&Hilfe"));
        QMessageBox box(QMessageBox::Warning, "EHSS Lab", "Save the setup?", QMessageBox::Save | QMessageBox::Cancel);
        QCOMPARE(buttonText(box, QMessageBox::Save), QString("Save"));
        QCOMPARE(buttonText(box, QMessageBox::Cancel), QString("Cancel"));
        QVERIFY(t.install("en", &warning));  // English needs no file and warns about none
        QVERIFY(warning.isEmpty());
    }

    // Item 2: every page of resources/help/ has its German page in resources/help/de/, embedded,
    // with the same links (file names and anchors) and the same headings, and translated.
    void everyPageHasAGermanPage_data() {
        QTest::addColumn<QString>("page");
        const QStringList english = markdownFiles(kHelpSourceDir);
        QVERIFY(english.size() >= 7);
        QCOMPARE(markdownFiles(kHelpSourceDir + "/de"), english);  // no German page without an English one
        for (const QString& p : english) QTest::newRow(qPrintable(p)) << p;
    }
    void everyPageHasAGermanPage() {
        QFETCH(QString, page);
        const QString en = HelpBrowser::pageMarkdown(page, "en");
        const QString de = HelpBrowser::pageMarkdown(page, "de");
        QVERIFY2(!en.isEmpty(), qPrintable(page + " is not embedded"));
        QVERIFY2(!de.isEmpty(), qPrintable("de/" + page + " is not embedded"));
        QVERIFY(de.startsWith(QLatin1String("# ")));
        QVERIFY2(de.section('\n', 0, 0) != en.section('\n', 0, 0), qPrintable(de.section('\n', 0, 0)));  // translated
        QCOMPARE(linksOf(de), linksOf(en));
        QCOMPARE(anchorsOf(de), anchorsOf(en));
        QCOMPARE(headingsOf(de), headingsOf(en));
        QTextDocument doc;
        doc.setMarkdown(de);
        QVERIFY(doc.toPlainText().trimmed().size() > 100);
    }

    // The main window's help (F1, the Help menu, the context help) in German, English again
    // once the translation is removed.
    void showHelpShowsTheGermanPage() {
        QTemporaryDir dir;
        QSettings settings(dir.filePath("settings.ini"), QSettings::IniFormat);
        {
            Translations t;
            QVERIFY(t.install("de"));
            MainWindow w(&settings);
            w.setDiscardOnClose(true);
            w.show();
            QVERIFY(w.showHelp("index.md"));
            QVERIFY(w.helpBrowser() && w.helpBrowser()->isVisible());
            QCOMPARE(w.helpBrowser()->currentUrl(), QUrl("qrc:/help/de/index.md"));
            QCOMPARE(w.helpBrowser()->currentFile(), QString("index.md"));
            const QString text = w.helpBrowser()->textBrowser()->toPlainText();
            QVERIFY2(text.contains("EHSS Lab Benutzerhandbuch") && text.contains("Differentialzylinder"), qPrintable(text));
            QVERIFY(w.helpBrowser()->windowTitle().contains("Benutzerhandbuch"));
            auto* context = w.findChild<QAction*>("contextHelp-charts.md");
            QVERIFY(context);
            context->trigger();
            QCOMPARE(w.helpBrowser()->currentUrl(), QUrl("qrc:/help/de/charts.md"));
            QVERIFY(w.helpBrowser()->textBrowser()->toPlainText().contains("Die Diagramme"));
        }
        HelpBrowser b;
        QVERIFY(b.showPage("index.md"));
        QCOMPARE(b.currentUrl(), QUrl("qrc:/help/index.md"));
        QVERIFY(b.textBrowser()->toPlainText().contains("EHSS Lab user guide"));
    }

    // Item 3: the tabified docks ("Live-Abstimmung" | "Alle Parameter") show their titles in
    // full, at the size ehss-lab opens with on first start (no --size, no saved geometry: the
    // window's size hint) and at 1600x1000 (the screenshot size).
    void dockTabsAreNotElided_data() {
        QTest::addColumn<QString>("lang");
        QTest::addColumn<QSize>("size");
        QTest::newRow("de-first-start") << "de" << QSize();
        QTest::newRow("en-first-start") << "en" << QSize();
        QTest::newRow("de-1600x1000") << "de" << QSize(1600, 1000);
    }
    void dockTabsAreNotElided() {
        QFETCH(QString, lang);
        QFETCH(QSize, size);
        QTemporaryDir dir;
        QSettings settings(dir.filePath("settings.ini"), QSettings::IniFormat);
        Translations t;
        QVERIFY(t.install(lang));
        MainWindow w(&settings);
        w.setDiscardOnClose(true);
        if (size.isValid()) w.resize(size);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        int tabs = 0;
        const QStringList elided = elidedDockTabs(w, &tabs);
        QVERIFY(tabs >= 2);  // the tuning and all-parameters docks are tabified
        // MainWindow::buildDocks gives the tabified docks' column the width of their tabs (it
        // was 167 px at the first-start size, and both languages elided).
        QVERIFY2(elided.isEmpty(), qPrintable(elided.join(", ")));
    }

    // Item 8/16: in German the window still fits 1024x700 after a trip (the banner, the energy
    // panel's TRIPPED line and the status bar's cause are the longest texts it shows).
    void germanTripFitsAt1024x700() {
        QTemporaryDir dir;
        QSettings settings(dir.filePath("settings.ini"), QSettings::IniFormat);
        Translations t;
        QVERIFY(t.install("de"));
        MainWindow w(&settings);
        w.setDiscardOnClose(true);
        w.resize(1024, 700);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        w.setSpeed(0.0);
        QVERIFY(w.startRun());
        QTRY_VERIFY(w.bridge()->status().experimentTime_s > 1.0);
        w.findChild<QAction*>("actionEmergencyStop")->trigger();
        QTRY_VERIFY(!w.energy()->coverage().isEmpty());
        QVERIFY(w.energy()->coverage().startsWith("ABGESCHALTET (Not-Halt)"));
        QTest::qWait(100);
        QStringList wide;
        for (QWidget* c : w.findChildren<QWidget*>()) {
            // (on failure: the docks, the central widget and the chart row's widgets, with their minimum widths)
            if (c->isVisible() && (qobject_cast<QDockWidget*>(c) || c == w.centralWidget() || c->parentWidget() == w.charts())) {
                wide << QString("%1(%2) %3").arg(c->metaObject()->className(), c->objectName()).arg(c->minimumSizeHint().width());
            }
        }
        QVERIFY2(w.minimumSizeHint().width() <= 1024 && w.width() <= 1024,
                 qPrintable(QString("window %1 (min %2): ").arg(w.width()).arg(w.minimumSizeHint().width()) + wide.join(", ")));
        w.findChild<QAction*>("actionRearm")->trigger();
        QTRY_VERIFY(!w.bridge()->isActive());
    }

    // A page with no German version shows in English while German is active, and its links
    // lead back to the German pages; anchors are kept.
    void fallsBackToEnglishPerPage() {
        Translations t;
        QVERIFY(t.install("de"));
        QVERIFY(HelpBrowser::pageMarkdown("english-only.md", "de").isEmpty());
        QCOMPARE(HelpBrowser::pageUrl("english-only.md"), QUrl("qrc:/help/english-only.md"));
        QCOMPARE(HelpBrowser::localized(QUrl("qrc:/help/de/english-only.md")), QUrl("qrc:/help/english-only.md"));
        QCOMPARE(HelpBrowser::localized(QUrl("qrc:/help/charts.md#lane")), QUrl("qrc:/help/de/charts.md#lane"));
        QCOMPARE(HelpBrowser::localized(QUrl("https://example.org/a.md")), QUrl("https://example.org/a.md"));
        HelpBrowser b;
        QVERIFY(b.showPage("english-only.md"));
        QCOMPARE(b.currentUrl(), QUrl("qrc:/help/english-only.md"));
        QVERIFY(b.textBrowser()->toPlainText().contains("English-only test page"));
        emit b.textBrowser()->anchorClicked(QUrl("index.md"));
        QCOMPARE(b.currentUrl(), QUrl("qrc:/help/de/index.md"));
        QVERIFY(!b.showPage("no-such-page.md"));  // in neither language
        QVERIFY(!HelpBrowser::isHelpPage(QUrl("qrc:/help/de")));  // a folder is no page
    }
};

QTEST_MAIN(TestI18n)
#include "tst_i18n.moc"
