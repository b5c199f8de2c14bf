// In-app help, About and translations under the offscreen platform: every help page the GUI
// refers to is embedded and renders; every link between pages resolves and is followed by the
// browser, in English and with German active; F1 opens the guide on its index; the context
// help opens each panel's page; the About dialog names the version and the licences; the
// German translation retranslates the menus of a freshly built window, and an unknown language
// falls back to English. Every test gets a fresh window and a temporary settings file.
#include <QAction>
#include <QLineEdit>
#include <QListWidget>
#include <QMenuBar>
#include <QTabWidget>
#include <QSet>
#include <QSettings>
#include <QSlider>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTextBrowser>
#include <QTextDocument>
#include <QToolButton>
#include <QtTest>
#include <memory>

#include "AboutDialog.h"
#include "TuningPanel.h"
#include "model/Parameters.h"
#include "HelpBrowser.h"
#include "HelpMarkdown.h"
#include "MainWindow.h"
#include "Translations.h"
#include "ehss/Version.h"

using ehss::ui::HelpBrowser;
using ehss::ui::MainWindow;
using ehss::test::anchorsOf;
using ehss::test::isExternal;
using ehss::test::linksOf;

namespace {

// The pages the window refers to: its actions and widgets carry a "helpPage" property.
QSet<QString> pagesReferencedBy(const MainWindow& w) {
    QSet<QString> pages;
    for (const QObject* o : w.findChildren<QObject*>()) {
        const QVariant p = o->property("helpPage");
        if (p.isValid()) pages.insert(p.toString());
    }
    return pages;
}

}  // namespace

class TestHelp : public QObject {
    Q_OBJECT
    std::unique_ptr<QTemporaryDir> dir_;
    std::unique_ptr<QSettings> settings_;
    std::unique_ptr<MainWindow> w_;

    MainWindow& fresh() {
        w_.reset();
        settings_.reset();
        dir_ = std::make_unique<QTemporaryDir>();
        settings_ = std::make_unique<QSettings>(dir_->filePath("settings.ini"), QSettings::IniFormat);
        w_ = std::make_unique<MainWindow>(settings_.get());
        w_->setDiscardOnClose(true);
        w_->resize(1400, 900);
        w_->show();
        return *w_;
    }

private slots:
    void cleanup() {
        w_.reset();
        settings_.reset();
        dir_.reset();
    }

    void referencedPagesExistAndRender_data() {
        QTest::addColumn<QString>("page");
        MainWindow& w = fresh();
        QSet<QString> pages = pagesReferencedBy(w);
        QVERIFY2(pages.contains("index.md") && pages.contains("charts.md") && pages.contains("supplies.md") &&
                     pages.contains("alpha.md") && pages.contains("controllers.md"),
                 "the Help menu and the context help refer to their pages");
        for (const auto& p : HelpBrowser::pages()) pages.insert(p.file);
        QStringList sorted(pages.begin(), pages.end());
        sorted.sort();
        for (const QString& p : sorted) QTest::newRow(qPrintable(p)) << p;
    }
    void referencedPagesExistAndRender() {
        QFETCH(QString, page);
        QVERIFY2(HelpBrowser::isHelpPage(HelpBrowser::pageUrl(page)), qPrintable(page + " is not embedded"));
        const QString md = HelpBrowser::pageMarkdown(page);
        QVERIFY(md.startsWith(QLatin1String("# ")));  // a title
        QTextDocument doc;
        doc.setMarkdown(md);
        QVERIFY(doc.toPlainText().trimmed().size() > 100);
        HelpBrowser b;
        QVERIFY(b.showPage(page));
        QCOMPARE(b.currentFile(), page);
        QVERIFY(b.textBrowser()->toPlainText().trimmed().size() > 100);
        QVERIFY(!b.textBrowser()->toPlainText().contains(QLatin1String("](")));  // Markdown, not raw text
    }

    void unknownPageIsRefused() {
        HelpBrowser b;
        QVERIFY(!b.showPage("no-such-page.md"));
        QVERIFY(!HelpBrowser::isHelpPage(QUrl("qrc:/help/no-such-page.md")));
        QVERIFY(HelpBrowser::pageMarkdown("no-such-page.md").isEmpty());
    }

    // Crawl from the index, in English and with German active: every link resolves to an
    // embedded page of the same language (and to an anchor in it, where it names one), and
    // clicking it in the browser shows that page. Every page of the contents is reachable.
    void linksResolveAndAreFollowed_data() {
        QTest::addColumn<QString>("lang");
        QTest::newRow("en") << "en";
        QTest::newRow("de") << "de";
    }
    void linksResolveAndAreFollowed() {
        QFETCH(QString, lang);
        ehss::ui::Translations t;
        QVERIFY(t.install(lang));
        QCOMPARE(HelpBrowser::language(), lang);
        HelpBrowser b;
        QStringList queue{"index.md"};
        QSet<QString> seen{"index.md"};
        int followed = 0;
        while (!queue.isEmpty()) {
            const QString page = queue.takeFirst();
            const QUrl from = HelpBrowser::pageUrl(page);
            QCOMPARE(from, HelpBrowser::pageUrl(page, lang));
            for (const QUrl& link : linksOf(HelpBrowser::pageMarkdown(page))) {
                if (isExternal(link)) continue;
                const QUrl target = HelpBrowser::localized(HelpBrowser::resolveLink(from, link));
                const QUrl file = target.adjusted(QUrl::RemoveFragment);
                const QString name = file.fileName();
                QVERIFY2(file == HelpBrowser::pageUrl(name, lang) && HelpBrowser::isHelpPage(file),
                         qPrintable(QString("%1/%2 links to %3, which does not exist").arg(lang, page, link.toString())));
                if (target.hasFragment()) {
                    QVERIFY2(anchorsOf(HelpBrowser::pageMarkdown(name, lang)).contains(target.fragment()),
                             qPrintable(QString("%1/%2: no anchor %3").arg(lang, page, link.toString())));
                }
                QVERIFY(b.showPage(page));
                emit b.textBrowser()->anchorClicked(link);  // what a click on the link does
                QCOMPARE(b.currentUrl().adjusted(QUrl::RemoveFragment), file);
                QVERIFY(!b.textBrowser()->toPlainText().trimmed().isEmpty());
                ++followed;
                if (!seen.contains(name)) {
                    seen.insert(name);
                    queue << name;
                }
            }
        }
        QVERIFY(followed >= 6);
        for (const auto& p : HelpBrowser::pages()) QVERIFY2(seen.contains(p.file), qPrintable(p.file + " is not linked"));
    }

    void backForwardHome() {
        HelpBrowser b;
        auto* back = b.findChild<QToolButton*>("helpBack");
        auto* forward = b.findChild<QToolButton*>("helpForward");
        auto* home = b.findChild<QToolButton*>("helpHome");
        QVERIFY(back && forward && home);
        QVERIFY(b.showPage("index.md"));
        emit b.textBrowser()->anchorClicked(QUrl("charts.md"));
        QCOMPARE(b.currentFile(), QString("charts.md"));
        QVERIFY(back->isEnabled());
        back->click();
        QCOMPARE(b.currentFile(), QString("index.md"));
        QVERIFY(forward->isEnabled());
        forward->click();
        QCOMPARE(b.currentFile(), QString("charts.md"));
        home->click();
        QCOMPARE(b.currentFile(), QString("index.md"));
        // The contents list follows the page shown.
        auto* contents = b.findChild<QListWidget*>("helpContents");
        QVERIFY(contents);
        QCOMPARE(contents->currentItem()->data(Qt::UserRole).toString(), QString("index.md"));
        emit contents->itemClicked(contents->item(3));
        QCOMPARE(b.currentFile(), HelpBrowser::pages()[3].file);
    }

    void f1OpensTheGuideOnItsIndex() {
        MainWindow& w = fresh();
        auto* guide = w.findChild<QAction*>("actionHelpGuide");
        QVERIFY(guide);
        QCOMPARE(guide->shortcut(), QKeySequence(Qt::Key_F1));
        QVERIFY(!w.helpBrowser());
        guide->trigger();
        QTRY_VERIFY(w.helpBrowser() && w.helpBrowser()->isVisible());
        QCOMPARE(w.helpBrowser()->currentFile(), QString("index.md"));
        QVERIFY(w.helpBrowser()->textBrowser()->toPlainText().contains("EHSS Lab user guide"));
        // One menu entry per page.
        for (const auto& p : HelpBrowser::pages()) {
            if (p.file == "index.md") continue;
            auto* a = w.findChild<QAction*>("actionHelp-" + p.file);
            QVERIFY2(a, qPrintable(p.file));
            a->trigger();
            QCOMPARE(w.helpBrowser()->currentFile(), p.file);
        }
    }

    void contextHelpOpensThePanelsPage_data() {
        QTest::addColumn<QString>("page");
        for (const char* p : {"charts.md", "alpha.md", "supplies.md", "controllers.md"}) QTest::newRow(p) << QString(p);
    }
    void contextHelpOpensThePanelsPage() {
        QFETCH(QString, page);
        MainWindow& w = fresh();
        auto* a = w.findChild<QAction*>("contextHelp-" + page);
        QVERIFY(a);
        auto* panel = qobject_cast<QWidget*>(a->parent());
        QVERIFY(panel && panel->contextMenuPolicy() == Qt::ActionsContextMenu && panel->actions().contains(a));
        a->trigger();
        QTRY_VERIFY(w.helpBrowser() && w.helpBrowser()->isVisible());
        QCOMPARE(w.helpBrowser()->currentFile(), page);
    }

    void cornerButtonFollowsTheTab() {
        MainWindow& w = fresh();
        auto* b = w.findChild<QToolButton*>("contextHelpButton");
        auto* tabs = w.findChild<QTabWidget*>("centralTabs");
        QVERIFY(b && tabs);
        b->click();
        QTRY_VERIFY(w.helpBrowser());
        QCOMPARE(w.helpBrowser()->currentFile(), QString("charts.md"));
        tabs->setCurrentIndex(1);
        b->click();
        QCOMPARE(w.helpBrowser()->currentFile(), QString("alpha.md"));
    }

    // Tooltips from the metadata: every row of the all-parameters table (key and value cells)
    // and every live-tuning row say what the parameter does, its SI unit and its range.
    void everyParameterHasAMetadataTooltip() {
        MainWindow& w = fresh();
        QTableWidget* table = w.tuning()->table();
        const auto& specs = ehss::model::ParameterRegistry::instance().specs();
        QCOMPARE(table->rowCount(), static_cast<int>(specs.size()));
        for (int r = 0; r < table->rowCount(); ++r) {
            const auto& spec = specs[static_cast<std::size_t>(r)];
            QCOMPARE(table->item(r, 0)->text(), QString::fromStdString(spec.key));
            for (int c : {0, 1}) {
                const QString tip = table->item(r, c)->toolTip();
                QVERIFY2(tip.contains(QString::fromStdString(spec.description)), (spec.key + ": " + tip.toStdString()).c_str());
                QVERIFY2(tip.contains("unit: " + QString::fromStdString(spec.unit)), spec.key.c_str());
                QVERIFY2(tip.contains("range: " + QString::fromStdString(spec.rangeText())), spec.key.c_str());
            }
        }
        int sliders = 0;
        for (auto* slider : w.tuning()->findChildren<QSlider*>()) {
            const std::string key = slider->objectName().mid(QString("slider-").size()).toStdString();
            const auto& spec = ehss::model::ParameterRegistry::instance().spec(key);
            QVERIFY2(slider->toolTip().contains("range: " + QString::fromStdString(spec.rangeText())), key.c_str());
            auto* edit = w.tuning()->findChild<QLineEdit*>(QString::fromStdString("edit-" + key));
            QVERIFY2(edit && edit->toolTip() == QString::fromStdString(spec.description) + "\nunit: " +
                                                     QString::fromStdString(spec.unit) + "\nrange: " +
                                                     QString::fromStdString(spec.rangeText()) +
                                                     (spec.displayUnit != spec.unit
                                                          ? "\nshown in " + QString::fromStdString(spec.displayUnit)
                                                          : QString()),
                     key.c_str());
            ++sliders;
        }
        QVERIFY(sliders >= 9);  // alpha, sigma1, sigma2, p_margin and the five ABSMC gains
    }

    void aboutShowsVersionAndLicences() {
        MainWindow& w = fresh();
        auto* a = w.findChild<QAction*>("actionAbout");
        QVERIFY(a);
        a->trigger();
        QTRY_VERIFY(w.aboutDialog() && w.aboutDialog()->isVisible());
        auto* text = w.aboutDialog()->findChild<QTextBrowser*>("aboutText");
        QVERIFY(text);
        const QString t = text->toPlainText();
        QVERIFY2(t.contains(QStringLiteral("EHSS Lab " EHSS_VERSION)), qPrintable(t));
        QVERIFY(t.contains(QString::fromLatin1(qVersion())));
        for (const char* s : {"LGPL-3.0", "GPL-3.0", "BSD-3-Clause", "MPL-2.0", "MIT", "LGPL-2.1-or-later", "BSD-2-Clause",
                              "SUNDIALS", "Eigen", "nlohmann-json", "libmodbus", "matio", "Qt Charts"}) {
            QVERIFY2(t.contains(QLatin1String(s)), s);
        }
        for (const auto& d : ehss::ui::AboutDialog::dependencies()) {
            QVERIFY2(!d.version.isEmpty() && d.version.front().isDigit(), qPrintable(d.name + ": " + d.version));
        }
        w.aboutDialog()->close();
    }

    void germanTranslationRetranslates() {
        QVERIFY(ehss::ui::Translations::available().contains("de"));
        QCOMPARE(QCoreApplication::translate("ehss::ui::MainWindow", "&Help"), QString("&Help"));
        {
            ehss::ui::Translations t;
            QVERIFY(t.install("de"));
            QCOMPARE(t.language(), QString("de"));
            QCOMPARE(QCoreApplication::translate("ehss::ui::MainWindow", "&Help"), QString("&Hilfe"));
            MainWindow& w = fresh();
            QStringList menus;
            for (QAction* a : w.menuBar()->actions()) menus << a->text();
            QVERIFY2(menus.contains("&Hilfe") && menus.contains("&Datei"), qPrintable(menus.join(", ")));
            QCOMPARE(w.findChild<QAction*>("actionStart")->text(), QString("&Start"));
            QCOMPARE(w.findChild<QAction*>("actionReset")->text(), QString("&Zurücksetzen"));
            QCOMPARE(w.findChild<QAction*>("actionHelpGuide")->text(), QString("&Benutzerhandbuch"));
            w_.reset();
            QVERIFY(t.install("de_AT"));  // the language's file serves its regions
        }
        QCOMPARE(QCoreApplication::translate("ehss::ui::MainWindow", "&Help"), QString("&Help"));  // removed
    }

    void unknownLanguageFallsBackToEnglish_data() {
        QTest::addColumn<QString>("code");
        QTest::newRow("unknown-code") << "xx";
        QTest::newRow("no-translation") << "fr";
        QTest::newRow("empty") << "";
    }
    void unknownLanguageFallsBackToEnglish() {
        QFETCH(QString, code);
        ehss::ui::Translations t;
        QVERIFY(t.install("de"));
        QString warning;
        QVERIFY(!t.install(code, &warning));
        QVERIFY2(warning.contains("'" + code + "'") && warning.contains("en, de") && warning.contains("English"),
                 qPrintable(warning));
        QCOMPARE(t.language(), QString("en"));
        QCOMPARE(QCoreApplication::translate("ehss::ui::MainWindow", "&Help"), QString("&Help"));
        QVERIFY(t.install("en"));
    }
};

QTEST_MAIN(TestHelp)
#include "tst_help.moc"
