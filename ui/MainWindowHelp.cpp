// MainWindow: the Help menu (user guide, one entry per page, About), the context help of the
// panels that have a page of their own, and the About dialog.
#include <QAction>
#include <QApplication>
#include <QMenuBar>
#include <QStyle>
#include <QTabWidget>
#include <QToolButton>

#include "AboutDialog.h"
#include "AlphaExplorer.h"
#include "ChartsPanel.h"
#include "EnergyPanel.h"
#include "HelpBrowser.h"
#include "MainWindow.h"
#include "TuningPanel.h"

namespace ehss::ui {

namespace {
// The page of a HelpBrowser::pages() title, for the context help entries.
QString pageTitle(const QString& page) {
    for (const auto& p : HelpBrowser::pages()) {
        if (p.file == page) return p.title;
    }
    return page;
}
}  // namespace

void MainWindow::buildHelpMenu() {
    auto* help = menuBar()->addMenu(tr("&Help"));
    help->setObjectName("helpMenu");
    const auto pages = HelpBrowser::pages();
    auto* guide = help->addAction(style()->standardIcon(QStyle::SP_DialogHelpButton), tr("&User guide"), this,
                                  [this] { showHelp(QStringLiteral("index.md")); });
    guide->setObjectName("actionHelpGuide");
    guide->setShortcut(QKeySequence::HelpContents);  // F1
    guide->setProperty("helpPage", QStringLiteral("index.md"));
    help->addSeparator();
    for (const auto& p : pages) {
        if (p.file == QLatin1String("index.md")) continue;
        auto* a = help->addAction(p.title, this, [this, f = p.file] { showHelp(f); });
        a->setObjectName("actionHelp-" + p.file);
        a->setProperty("helpPage", p.file);
    }
    help->addSeparator();
    auto* about = help->addAction(tr("&About EHSS Lab"), this, &MainWindow::showAbout);
    about->setObjectName("actionAbout");
    about->setMenuRole(QAction::AboutRole);
    auto* aboutQt = help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);
    aboutQt->setMenuRole(QAction::AboutQtRole);

    // Context help: right-click a panel, or the "?" beside the centre tabs.
    addContextHelp(parts_.charts, QStringLiteral("charts.md"));
    addContextHelp(parts_.explorer, QStringLiteral("alpha.md"));
    addContextHelp(parts_.energy, QStringLiteral("supplies.md"));
    addContextHelp(parts_.tuning, QStringLiteral("controllers.md"));
    auto* corner = new QToolButton;
    corner->setObjectName("contextHelpButton");
    corner->setText(QStringLiteral("?"));
    corner->setAutoRaise(true);
    corner->setToolTip(tr("Help on this page"));
    corner->setProperty("helpPage", QStringLiteral("charts.md"));
    auto cornerPage = [this] {
        return parts_.centralTabs->currentWidget()->isAncestorOf(parts_.explorer) ? QStringLiteral("alpha.md") : QStringLiteral("charts.md");
    };
    connect(parts_.centralTabs, &QTabWidget::currentChanged, corner, [corner, cornerPage] {
        corner->setProperty("helpPage", cornerPage());
    });
    connect(corner, &QToolButton::clicked, this, [this, cornerPage] { showHelp(cornerPage()); });
    parts_.centralTabs->setCornerWidget(corner, Qt::TopRightCorner);
}

void MainWindow::addContextHelp(QWidget* panel, const QString& page) {
    auto* a = new QAction(style()->standardIcon(QStyle::SP_DialogHelpButton), tr("Help: %1").arg(pageTitle(page)), panel);
    a->setObjectName("contextHelp-" + page);
    a->setProperty("helpPage", page);
    connect(a, &QAction::triggered, this, [this, page] { showHelp(page); });
    panel->addAction(a);
    panel->setContextMenuPolicy(Qt::ActionsContextMenu);
}

bool MainWindow::showHelp(const QString& page) {
    if (!help_) help_ = new HelpBrowser(this);
    return help_->showPage(page);
}

AboutDialog* MainWindow::aboutDialog() const { return about_.data(); }

void MainWindow::showAbout() {
    if (!about_) {
        about_ = new AboutDialog(this);
        about_->setAttribute(Qt::WA_DeleteOnClose);
    }
    about_->show();
    about_->raise();
}

}  // namespace ehss::ui
