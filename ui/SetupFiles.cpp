#include "SetupFiles.h"

#include <QFileInfo>
#include <QMenu>
#include <QSettings>

#include "BackendSettings.h"
#include "EventLog.h"
#include "RecentList.h"
#include "SetupController.h"
#include "SetupPanel.h"
#include "WindowMessages.h"

namespace ehss::ui {

namespace {
const char* kLastSetup = "setup/last";
const char* kRecent = "files/recent";
constexpr int kMaxRecent = 8;
}  // namespace

SetupFiles::SetupFiles(const WindowParts& parts, QObject* parent) : QObject(parent), parts_(parts) {}

void SetupFiles::addMenuEntries(QMenu* file) {
    WindowMessages* messages = parts_.messages;
    const QString setupFilter = tr("Setup (*.json)");
    auto* open = file->addAction(tr("&Open setup…"), this, [this, messages, setupFilter] {
        messages->askForFile("setup", tr("Open setup"), {}, setupFilter, false, [this](const QString& f) { loadSetupFile(f); });
    });
    open->setShortcut(QKeySequence::Open);
    auto saveAs = [this, messages, setupFilter] {
        messages->askForFile("setup", tr("Save setup"), "setup.json", setupFilter, true,
                             [this](const QString& f) { saveSetupFile(f); });
    };
    auto* save = file->addAction(tr("&Save setup…"), this, [this, saveAs] {
        if (currentSetupPath_.isEmpty()) saveAs();
        else saveSetupFile(currentSetupPath_);
    });
    save->setShortcut(QKeySequence::Save);
    file->addAction(tr("Save setup &as…"), this, saveAs);
    recentMenu_ = file->addMenu(tr("Recent setups"));
    rebuildRecentMenu();
    file->addSeparator();
    auto browseReference = [this, messages] {
        messages->askForFile("reference", tr("CSV reference"), {}, tr("CSV (*.csv);;All files (*)"), false,
                             [this](const QString& f) { parts_.setup->setCsvFile(f); });
    };
    file->addAction(tr("Import CSV reference…"), this, browseReference);
    connect(parts_.setup, &SetupPanel::browseReferenceRequested, this, browseReference);
    auto* loadParams = file->addAction(tr("Load &parameters…"), this, [this, messages] {
        messages->askForFile("parameters", tr("Load parameters"), {}, tr("Parameter files (*.json);;All files (*)"), false,
                             [this](const QString& f) { parts_.setupCtl->loadParameterFile(f); });
    });
    loadParams->setObjectName("actionLoadParameters");
}

bool SetupFiles::loadSetupFile(const QString& path) {
    session::Setup s;
    try {
        s = session::loadSetup(path.toStdString());
    } catch (const std::exception& e) {
        parts_.messages->showError(tr("Cannot load setup"), QString::fromStdString(e.what()));
        return false;  // the current setup stays untouched
    }
    if (!parts_.setupCtl->applySetup(s, "setup-file")) return false;
    parts_.setupCtl->setOrigin(QFileInfo(path).fileName());
    currentSetupPath_ = path;
    addRecent(path);
    parts_.messages->showStatus(tr("loaded %1").arg(path), 5000);
    return true;
}

bool SetupFiles::saveSetupFile(const QString& path) {
    try {
        session::saveSetup(parts_.setupCtl->currentSetup(), path.toStdString());
    } catch (const std::exception& e) {
        parts_.messages->showError(tr("Cannot save setup"), QString::fromStdString(e.what()));
        return false;
    }
    currentSetupPath_ = path;
    addRecent(path);
    parts_.messages->showStatus(tr("saved %1").arg(path), 5000);
    return true;
}

void SetupFiles::addRecent(const QString& path) {
    pushRecent(*parts_.settings, kRecent, QFileInfo(path).absoluteFilePath(), kMaxRecent);
    rebuildRecentMenu();
}

void SetupFiles::rebuildRecentMenu() {
    recentMenu_->clear();
    const QStringList r = parts_.settings->value(kRecent).toStringList();
    for (const QString& f : r) recentMenu_->addAction(f, this, [this, f] { loadSetupFile(f); });
    recentMenu_->setEnabled(!r.isEmpty());
}

void SetupFiles::saveLastSetup() {
    session::Setup s = parts_.setupCtl->currentSetup();
    s.events.clear();
    parts_.settings->setValue(kLastSetup, QString::fromStdString(session::setupToJson(s).dump()));
}

void SetupFiles::restoreLastSetup() {
    const QString last = parts_.settings->value(kLastSetup).toString();
    if (last.isEmpty()) return;
    session::Setup s;
    try {
        s = session::parseSetup(last.toStdString(), "last setup", ".");
    } catch (const std::exception&) {
        return;  // a stale or damaged stored setup is ignored: the defaults stay
    }
    // Never silently back on a rig: the first F5 after a launch must not drive hardware. The
    // last connection is offered in the backend box instead.
    const QString lastBackend = QString::fromStdString(s.backend);
    const bool lastWasRig = !session::BackendUrl::namesSimulation(s.backend);
    s.backend = "sim";
    if (lastWasRig) s.twin = false;  // the simulation's default, like the backend
    if (!parts_.setupCtl->applySetup(s, "setup-file")) return;
    parts_.setupCtl->setOrigin(tr("the last session"));
    QStringList notes;
    if (lastWasRig) {
        parts_.backend->rememberBackend(lastBackend);
        notes << tr("opened on the simulation; the last rig connection %1 is in the backend list (not connected)")
                     .arg(lastBackend);
    }
    const QStringList carried = parts_.setupCtl->differingFromDefaults();
    if (!carried.isEmpty()) notes << tr("restored from the last session (differ from the defaults): %1").arg(carried.join(", "));
    for (const QString& n : notes) parts_.log->logEvent(QStringLiteral("setup"), n);
    if (!notes.isEmpty()) parts_.messages->showStatus(notes.join("; "), 15000);
}

}  // namespace ehss::ui
