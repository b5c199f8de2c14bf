#include "BackendSettings.h"

#include "TwinCommissioning.h"

#include <QComboBox>
#include <QMainWindow>
#include <QSettings>

#include "LoopBridge.h"
#include "RecentList.h"
#include "RigConnectionDialog.h"
#include "RunLibrary.h"
#include "SetupPanel.h"
#include "StatusView.h"
#include "WindowMessages.h"

namespace ehss::ui {

namespace {
const char* kRecentBackends = "backend/recent";
constexpr int kMaxRecentBackends = 5;
}  // namespace

BackendSettings::BackendSettings(const WindowParts& parts, QObject* parent) : QObject(parent), parts_(parts) {}

QComboBox* BackendSettings::backendBox() {
    if (box_) return box_;
    box_ = new QComboBox;
    box_->setObjectName("backendBox");
    box_->setEditable(true);
    box_->setMinimumWidth(200);
    box_->setInsertPolicy(QComboBox::NoInsert);
    box_->setToolTip(tr("sim (simulated rig) or modbus://HOST:PORT (hardware rig); the list offers the "
                        "recent rig connections. The window always opens on sim."));
    rebuildBackendBox();
    connect(box_, &QComboBox::textActivated, this, [this](const QString& t) { setUrl(t); });
    return box_;
}

bool BackendSettings::setRigConnection(const session::RigConnection& c) {
    const std::string bad = session::checkRigConnection(c);
    if (!bad.empty()) {
        parts_.messages->showError(tr("Rig connection"), QString::fromStdString(bad));
        return false;
    }
    rig_ = c;
    parts_.status->update();
    return true;
}

RigConnectionDialog* BackendSettings::openRigConnectionDialog() {
    QString host = QStringLiteral("127.0.0.1");
    int port = 1502;
    try {
        const auto u = session::BackendUrl::parse(url_.toStdString());
        if (u.scheme == "modbus") {
            host = QString::fromStdString(u.host);
            port = u.port;
        }
    } catch (const std::exception&) {
        // the defaults
    }
    auto* d = new RigConnectionDialog(host, port, rig_, parts_.window);
    d->setAttribute(Qt::WA_DeleteOnClose);
    connect(d, &QDialog::accepted, this, [this, d] {
        if (setUrl(d->backendUrl())) setRigConnection(d->connection());
    });
    d->open();
    return d;
}

bool BackendSettings::setUrl(const QString& url) {
    try {
        session::BackendUrl::parse(url.trimmed().toStdString());
    } catch (const std::exception& e) {
        parts_.messages->showError(tr("Backend"), QString::fromStdString(e.what()));
        if (box_) box_->setCurrentText(url_);
        return false;
    }
    url_ = url.trimmed();
    applied();
    const auto parsed = session::BackendUrl::parse(url_.toStdString());
    if (!session::isBackendSchemeAvailable(parsed.scheme)) {
        parts_.messages->showStatus(tr("hardware backend '%1' is not available in this build; runs will refuse to start")
                                        .arg(QString::fromStdString(parsed.scheme)),
                                    8000);
    }
    parts_.status->update();
    return true;
}

void BackendSettings::applied() {
    // Asked of the parsed URL (sim:// is the simulation too); validated where it was set.
    const bool hardware = !session::BackendUrl::namesSimulation(url_.toStdString());
    if (hardware) rememberBackend(url_);
    if (box_ && box_->currentText() != url_) box_->setCurrentText(url_);
    parts_.setup->setHardware(hardware);
    if (parts_.twin) parts_.twin->refresh();  // the twin's commissioning on this rig
    if (!parts_.library->shownRun() && !parts_.bridge->isActive()) parts_.library->setIdleLanes(parts_.setup->supplies());
    parts_.status->update();
}

QStringList BackendSettings::recentBackends() const { return parts_.settings->value(kRecentBackends).toStringList(); }

void BackendSettings::rememberBackend(const QString& url) {
    const QStringList r = recentBackends();
    if (!r.isEmpty() && r.front() == url) return;
    pushRecent(*parts_.settings, kRecentBackends, url, kMaxRecentBackends);
    rebuildBackendBox();
}

void BackendSettings::rebuildBackendBox() {
    if (!box_) return;
    const QSignalBlocker block(box_);
    box_->clear();
    box_->addItem(QStringLiteral("sim"));
    const QStringList recent = recentBackends();
    for (const QString& u : recent) {
        box_->addItem(u);
        box_->setItemData(box_->count() - 1, tr("recent rig connection"), Qt::ToolTipRole);
    }
    if (recent.isEmpty()) box_->addItem(QStringLiteral("modbus://127.0.0.1:1502"));
    box_->setCurrentText(url_);
}

}  // namespace ehss::ui
