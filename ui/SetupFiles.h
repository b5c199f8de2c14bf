#pragma once
// The setup on disk: setup files (open, save, save as), the recent setups, the File menu's
// entries for them (and for a CSV reference and a parameter file), and the last session's setup,
// restored at start on the simulation. Parts read: setupCtl, setup, backend, log, messages,
// settings.
#include <QObject>
#include <QString>

#include "WindowParts.h"

class QMenu;

namespace ehss::ui {

class SetupFiles : public QObject {
    Q_OBJECT
public:
    SetupFiles(const WindowParts& parts, QObject* parent);

    // Open, save, save as, recent setups; a CSV reference, parameters from a file.
    void addMenuEntries(QMenu* file);
    // Errors open an error dialog and leave the setup as it was.
    bool loadSetupFile(const QString& path);
    bool saveSetupFile(const QString& path);
    // The last session's setup (never on a rig: its connection is offered in the backend box).
    void restoreLastSetup();
    void saveLastSetup();

private:
    void addRecent(const QString& path);
    void rebuildRecentMenu();

    const WindowParts& parts_;
    QString currentSetupPath_;  // File > Save writes here (empty: asks)
    QMenu* recentMenu_ = nullptr;
};

}  // namespace ehss::ui
