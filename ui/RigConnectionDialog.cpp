#include "RigConnectionDialog.h"

#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <cmath>

namespace ehss::ui {

RigConnectionDialog::RigConnectionDialog(const QString& host, int port, const session::RigConnection& c, QWidget* parent)
    : QDialog(parent) {
    setObjectName("rigConnectionDialog");
    setWindowTitle(tr("Rig connection"));
    auto* form = new QFormLayout;
    host_ = new QLineEdit(host);
    host_->setObjectName("rigHost");
    host_->setToolTip(tr("IPv4 address or host name of the Modbus TCP server (coupler, PLC, ehss-virtual-rig)"));
    form->addRow(tr("&Host"), host_);
    port_ = new QSpinBox;
    port_->setObjectName("rigPort");
    port_->setRange(1, 65535);
    port_->setValue(port);
    port_->setToolTip(tr("TCP port, 1..65535 (Modbus: 502; ehss-virtual-rig: 1502)"));
    form->addRow(tr("&Port"), port_);
    unitId_ = new QSpinBox;
    unitId_->setObjectName("rigUnitId");
    unitId_->setRange(-1, 255);
    unitId_->setSpecialValueText(tr("from the register map"));
    unitId_->setValue(c.unitId);
    unitId_->setToolTip(tr("Modbus unit identifier, 0..255; the lowest value uses the register map's"));
    form->addRow(tr("&Unit id"), unitId_);
    timeout_ = new QSpinBox;
    timeout_->setObjectName("rigTimeout");
    timeout_->setRange(1, 1000);
    timeout_->setSuffix(tr(" ms"));
    timeout_->setValue(static_cast<int>(std::lround(c.replyTimeout_s * 1e3)));
    timeout_->setToolTip(tr("Reply timeout per transaction, 1..1000 ms; 3 failed transactions in a row trip the "
                            "communication-loss interlock"));
    form->addRow(tr("Reply &timeout"), timeout_);
    map_ = new QLineEdit(QString::fromStdString(c.registerMapFile));
    map_->setObjectName("rigRegisterMap");
    map_->setPlaceholderText(tr("built-in virtual-rig map"));
    map_->setToolTip(tr("Register map (JSON): registers, scaling, enable, heartbeat, status, safety limits"));
    auto* browse = new QPushButton(tr("&Browse…"));
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString f = QFileDialog::getOpenFileName(this, tr("Register map"), map_->text(), tr("Register map (*.json)"));
        if (!f.isEmpty()) map_->setText(f);
    });
    auto* mapRow = new QHBoxLayout;
    mapRow->addWidget(map_, 1);
    mapRow->addWidget(browse);
    auto* mapLabel = new QLabel(tr("Register &map"));
    mapLabel->setBuddy(map_);
    form->addRow(mapLabel, mapRow);

    result_ = new QLabel;
    result_->setObjectName("rigCheckResult");
    result_->setWordWrap(true);
    result_->setTextInteractionFlags(Qt::TextSelectableByMouse);

    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    auto* checkButton = buttons->addButton(tr("&Check"), QDialogButtonBox::ActionRole);
    checkButton->setObjectName("rigCheck");
    checkButton->setToolTip(tr("Validate the settings and load the register map (no connection is made)"));
    connect(checkButton, &QPushButton::clicked, this, [this] { check(); });
    connect(buttons, &QDialogButtonBox::accepted, this, &RigConnectionDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);

    setMinimumWidth(520);
    auto* lay = new QVBoxLayout(this);
    lay->addLayout(form);
    lay->addWidget(result_);
    lay->addWidget(buttons);
}

QString RigConnectionDialog::host() const { return host_->text().trimmed(); }
int RigConnectionDialog::port() const { return port_->value(); }
QString RigConnectionDialog::backendUrl() const { return QStringLiteral("modbus://%1:%2").arg(host()).arg(port()); }

session::RigConnection RigConnectionDialog::connection() const {
    session::RigConnection c;
    c.registerMapFile = map_->text().trimmed().toStdString();
    c.replyTimeout_s = timeout_->value() * 1e-3;
    c.unitId = unitId_->value();
    return c;
}

QString RigConnectionDialog::check() {
    QString error;
    if (host().isEmpty()) {
        error = tr("host is empty; give an IPv4 address or a host name");
    } else {
        try {
            session::BackendUrl::parse(backendUrl().toStdString());
            error = QString::fromStdString(session::checkRigConnection(connection()));
        } catch (const std::exception& e) {
            error = QString::fromStdString(e.what());
        }
    }
    if (error.isEmpty()) {
        result_->setStyleSheet("color: #1e8449");
        result_->setText(tr("Settings are valid; the register map loads. The connection is made when a run starts."));
    } else {
        result_->setStyleSheet("color: #c0392b");
        result_->setText(error);
    }
    adjustSize();  // room for the message
    return error;
}

void RigConnectionDialog::accept() {
    if (check().isEmpty()) QDialog::accept();
}

}  // namespace ehss::ui
