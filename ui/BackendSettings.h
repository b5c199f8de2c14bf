#pragma once
// What the runs connect to: the backend URL ("sim" or modbus://HOST:PORT), the rig connection
// (register map, reply timeout, unit id), the toolbar's backend box with the recent rig
// connections, and the rig connection dialog. A hardware URL is remembered as a recent
// connection; the window always opens on "sim". Parts read: setup, library, bridge, status,
// messages, settings, window.
#include <QObject>
#include <QString>
#include <QStringList>

#include "WindowParts.h"
#include "session/SetupFile.h"

class QComboBox;

namespace ehss::ui {

class RigConnectionDialog;

class BackendSettings : public QObject {
    Q_OBJECT
public:
    BackendSettings(const WindowParts& parts, QObject* parent);

    // The toolbar's editable box (sim, the recent connections); made once.
    QComboBox* backendBox();
    QString url() const { return url_; }
    const session::RigConnection& rig() const { return rig_; }

    // Error dialog (and the box back to the URL in force) on a URL that does not parse.
    bool setUrl(const QString& url);
    // False (error dialog, the previous settings kept) if a field is out of range.
    bool setRigConnection(const session::RigConnection& connection);
    // Window-modal, returns at once; OK applies it.
    RigConnectionDialog* openRigConnectionDialog();
    QStringList recentBackends() const;
    void rememberBackend(const QString& url);

    // A setup's backend and rig, taken as they are (validated by the setup); applied() after.
    void assign(const QString& url, const session::RigConnection& rig) {
        url_ = url;
        rig_ = rig;
    }
    // The backend in force changed: a hardware one is remembered; the box, the setup dock's
    // supplies and the status follow.
    void applied();

private:
    void rebuildBackendBox();

    const WindowParts& parts_;
    QString url_ = QStringLiteral("sim");
    session::RigConnection rig_;
    QComboBox* box_ = nullptr;
};

}  // namespace ehss::ui
