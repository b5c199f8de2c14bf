#include "Channels.h"

#include <QCoreApplication>

#include "model/PlantParams.h"

namespace ehss::ui {

Channel chartChannel(experiment::SignalId signal, const QString& legend, const QColor& color, Qt::PenStyle style) {
    const auto& d = experiment::signal(signal);
    const auto u = displayUnit(d.unit);
    return {signal, legend, QString::fromUtf8(u.unit.data(), static_cast<qsizetype>(u.unit.size())),
            displayGetter(signal), color, style};
}

QColor supplyColor(int supply) {
    switch (static_cast<model::SupplyKind>(supply)) {
        case model::SupplyKind::Fixed: return QColor(0xc0, 0x39, 0x2b);        // brick red
        case model::SupplyKind::Vspc: return QColor(0xe6, 0x7e, 0x22);         // amber
        case model::SupplyKind::LoadSensing: return QColor(0x27, 0xae, 0x60);  // green
    }
    return Qt::gray;
}

QString supplyTitle(int supply) {
    switch (static_cast<model::SupplyKind>(supply)) {
        case model::SupplyKind::Fixed: return QCoreApplication::translate("ehss::ui::Channels", "Fixed pump");
        case model::SupplyKind::Vspc: return QCoreApplication::translate("ehss::ui::Channels", "VSPC");
        case model::SupplyKind::LoadSensing: return QCoreApplication::translate("ehss::ui::Channels", "Load sensing");
    }
    return QStringLiteral("?");
}

}  // namespace ehss::ui
