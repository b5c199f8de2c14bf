#pragma once
// Shared by the Calibrate dialog's sources: the parameter table's columns, and how values show: in the parameter's display unit (bar, mm, ms), six
// significant digits, and the fit's signals in mm and bar. Parsing accepts the locale's decimal
// separator and the C one, like the tuning panel.
#include <QColor>
#include <QLocale>
#include <QString>
#include <cmath>
#include <optional>

#include "ParameterText.h"  // displayUnit, displayValue
#include "calibrate/Calibration.h"
#include "model/Parameters.h"

namespace ehss::ui {

inline const QColor kRefusedBackground{0xf8, 0xd7, 0xda};

// Columns of the parameters-to-fit table.
enum ParameterColumn { kColFit, kColKey, kColUnit, kColNominal, kColLo, kColHi, kColCount };

inline std::optional<double> parseDisplay(const model::ParameterSpec& spec, const QString& text) {
    bool ok = false;
    const QString t = text.trimmed();
    double v = QLocale().toDouble(t, &ok);
    if (!ok) v = QLocale::c().toDouble(t, &ok);
    if (!ok || !std::isfinite(v)) return std::nullopt;
    return v / spec.displayScale;
}

// Display scale and unit of a fit signal (SI inside: m, m/s, Pa).
inline double signalScale(calibrate::FitSignal s) {
    return s == calibrate::FitSignal::Position || s == calibrate::FitSignal::Velocity ? 1e3 : 1e-5;
}
inline QString signalUnit(calibrate::FitSignal s) {
    switch (s) {
        case calibrate::FitSignal::Position: return QStringLiteral("mm");
        case calibrate::FitSignal::Velocity: return QStringLiteral("mm/s");
        default: return QStringLiteral("bar");
    }
}
inline QString signalTitle(calibrate::FitSignal s) {
    const auto name = calibrate::fitSignalName(s);
    return QStringLiteral("%1 [%2]").arg(QString::fromUtf8(name.data(), static_cast<qsizetype>(name.size())), signalUnit(s));
}

}  // namespace ehss::ui
