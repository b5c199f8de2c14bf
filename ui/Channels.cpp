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

QString suppliesText(const std::vector<model::SupplyKind>& supplies) {
    QStringList names;
    for (const auto k : supplies) names << supplyTitle(static_cast<int>(k));
    return names.join(QStringLiteral(", "));
}

QString runStateText(session::RunState state) {
    const char* ctx = "ehss::ui::RunState";
    switch (state) {
        case session::RunState::Idle: return QCoreApplication::translate(ctx, "ready");
        case session::RunState::Connecting: return QCoreApplication::translate(ctx, "connecting to the rig");
        case session::RunState::Approaching: return QCoreApplication::translate(ctx, "approach to x_d(0)");
        case session::RunState::Running: return QCoreApplication::translate(ctx, "running");
        case session::RunState::Paused: return QCoreApplication::translate(ctx, "paused");
        case session::RunState::Holding: return QCoreApplication::translate(ctx, "paused, holding the rig");
        case session::RunState::Tripped: return QCoreApplication::translate(ctx, "tripped");
        case session::RunState::FinishedComplete: return QCoreApplication::translate(ctx, "finished (complete)");
        case session::RunState::FinishedIncomplete: return QCoreApplication::translate(ctx, "finished (incomplete)");
    }
    return QStringLiteral("?");
}

}  // namespace ehss::ui
