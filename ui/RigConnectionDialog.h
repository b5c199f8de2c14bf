#pragma once
// Rig connection settings: host, port, unit id, reply timeout and register map file (issue 5).
// "Check" validates the fields and loads the register map without connecting; OK refuses
// invalid settings and names the field, value, unit and allowed range.
#include <QDialog>

#include "session/BackendFactory.h"

class QLabel;
class QLineEdit;
class QSpinBox;

namespace ehss::ui {

class RigConnectionDialog : public QDialog {
    Q_OBJECT
public:
    RigConnectionDialog(const QString& host, int port, const session::RigConnection& connection, QWidget* parent = nullptr);

    QString host() const;
    int port() const;
    QString backendUrl() const;  // modbus://HOST:PORT
    session::RigConnection connection() const;
    // Empty if the settings are usable, else the message (also shown in the dialog).
    QString check();

    void accept() override;

private:
    QLineEdit* host_;
    QSpinBox* port_;
    QSpinBox* unitId_;
    QSpinBox* timeout_;
    QLineEdit* map_;
    QLabel* result_;
};

}  // namespace ehss::ui
