#include "CalibrateFormat.h"

#include <QCoreApplication>
#include <QHeaderView>
#include <QScrollBar>
#include <QTextBlock>
#include <QTextDocument>
#include <QTextLayout>
#include <QTableWidget>
#include <QLocale>
#include <QStringList>
#include <array>
#include <algorithm>
#include <cmath>

#include "Channels.h"
#include "model/Parameters.h"

namespace ehss::ui {

namespace {

QString tr(const char* text) { return QCoreApplication::translate("ehss::ui::CalibrateDialog", text); }

constexpr double kLitrePerMinute = 1.0 / 60000.0;  // m^3/s
constexpr double kBar = 1e5;                       // Pa

// Presentation of the parameters a rig calibration fits, where the registry's display unit
// does not suit the values (bar for a bulk modulus, m^2/V for a flow gain) or a short label
// reads better than the description.
struct Entry {
    const char* key;
    const char* label;  // translated in the CalibrateDialog context
    const char* unit;
    double scale;
};
const std::array<Entry, 26> kEntries{{
    {"plant.bulk_modulus", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Bulk modulus"), "GPa", 1e-9},
    {"plant.mass", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Moving mass"), "kg", 1.0},
    {"plant.viscous_damping", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Viscous damping"), "N·s/m", 1.0},
    {"plant.load_force", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Load force"), "N", 1.0},
    {"plant.coulomb_friction", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Coulomb friction"), "N", 1.0},
    {"plant.friction_velocity", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Friction velocity scale"), "mm/s", 1e3},
    {"plant.leakage_internal", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Internal leakage"), "L/(min·bar)",
     kBar / kLitrePerMinute},
    {"plant.leakage_external", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "External leakage"), "L/(min·bar)",
     kBar / kLitrePerMinute},
    {"plant.dead_volume_1", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Dead volume, chamber 1"), "cm³", 1e6},
    {"plant.dead_volume_2", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Dead volume, chamber 2"), "cm³", 1e6},
    {"plant.end_stop_stiffness", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "End-stop stiffness"), "kN/mm", 1e-6},
    {"plant.end_stop_damping", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "End-stop damping"), "kN·s/m", 1e-3},
    {"valve.flow_gain", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Valve flow gain"), "mm²/V", 1e6},
    {"supply.tau_pump", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Pump time constant"), "ms", 1e3},
    {"supply.tau_prv", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Relief valve time constant"), "ms", 1e3},
    {"supply.k_rv", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Relief valve gain"), "bar/V", 1.0 / kBar},
    {"supply.p_margin", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Load-sensing margin"), "bar", 1.0 / kBar},
    {"supply.pressure_deficit", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Supply pressure deficit"), "bar",
     1.0 / kBar},
    {"supply.ls_bulk_modulus", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "LS pump oil bulk modulus"), "GPa", 1e-9},
    {"supply.ls_prv_gain", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "LS pump relief flow gain"), "L/(min·bar)",
     kBar / kLitrePerMinute},
    {"supply.ls_throttle_coeff", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "LS pump throttle coefficient"),
     "L/(min·√bar)", 316.22776601683796 / kLitrePerMinute},  // sqrt(1e5 Pa/bar)
    {"supply.ls_swash_gain", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "LS pump swash-plate gain"), "1/(bar·s)",
     kBar},
    {"profile.spool_time_constant", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Valve spool time constant"), "ms",
     1e3},
    {"profile.valve_deadband", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Valve deadband"), "V", 1.0},
    {"profile.valve_hysteresis", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "Valve hysteresis"), "V", 1.0},
    {"vspc.alpha", QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "VSPC valve opening α"), "", 1.0},
}};

// The description's first clause ("Oil density rho (eq 1)." -> "Oil density rho"), or the key
// where that is long.
QString labelFromDescription(const model::ParameterSpec& spec) {
    QString d = QString::fromStdString(spec.description);
    for (const char* stop : {" (", ";", ":", ",", ". "}) {
        const auto at = d.indexOf(QLatin1String(stop));
        if (at > 0) d.truncate(at);
    }
    if (d.endsWith(QLatin1Char('.'))) d.chop(1);
    return d.isEmpty() || d.size() > 32 ? QString::fromStdString(spec.key) : d;
}

// To the millisecond (a rig's rows carry the time of a late reply); below a second in ms.
QString seconds(double s) {
    const double ms = std::round(s * 1e3);
    if (ms != 0.0 && std::abs(ms) < 1e3) return formatNumber(ms, 3) + QStringLiteral(" ms");
    return formatNumber(ms / 1e3, 4) + QStringLiteral(" s");
}

}  // namespace

QString formatNumber(double v, int digits) {
    if (std::isnan(v)) return QStringLiteral("NaN");
    if (std::isinf(v)) return v > 0 ? QStringLiteral("∞") : QStringLiteral("-∞");
    if (v == 0.0) return QStringLiteral("0");
    const double a = std::abs(v);
    // Rounded to the digits first, so 999.96 (4 digits) counts as 1000.
    const double rounded = QString::number(a, 'e', digits - 1).toDouble();
    if (rounded >= 1e-3 && rounded < 1e6) {
        const int magnitude = static_cast<int>(std::floor(std::log10(rounded)));
        QString s = QString::number(v, 'f', std::max(0, digits - 1 - magnitude));
        if (s.contains(QLatin1Char('.'))) {
            while (s.endsWith(QLatin1Char('0'))) s.chop(1);
            if (s.endsWith(QLatin1Char('.'))) s.chop(1);
        }
        return s;
    }
    QString s = QString::number(v, 'e', digits - 1);  // "1.200e-07" -> "1.2e-07"
    const auto e = s.indexOf(QLatin1Char('e'));
    QString mantissa = s.left(e);
    if (mantissa.contains(QLatin1Char('.'))) {
        while (mantissa.endsWith(QLatin1Char('0'))) mantissa.chop(1);
        if (mantissa.endsWith(QLatin1Char('.'))) mantissa.chop(1);
    }
    return mantissa + s.mid(e);
}

QString formatInterval(double lo, double hi) {
    int digits = 4;
    while (digits < 8 && formatNumber(lo, digits) == formatNumber(hi, digits)) ++digits;
    return QStringLiteral("[%1, %2]").arg(formatNumber(lo, digits), formatNumber(hi, digits));
}

std::optional<double> ParameterLook::parse(const QString& shown) const {
    bool ok = false;
    const QString t = shown.trimmed();
    double v = QLocale().toDouble(t, &ok);
    if (!ok) v = QLocale::c().toDouble(t, &ok);
    if (!ok || !std::isfinite(v)) return std::nullopt;
    return v / scale;
}

QString ParameterLook::details() const {
    const auto& spec = model::ParameterRegistry::instance().spec(key);
    const QString u = unit.isEmpty() ? QString() : QLatin1Char(' ') + unit;
    return QStringLiteral("%1 (%2)\n%3\n%4")
        .arg(label, QString::fromStdString(key), QString::fromStdString(spec.description),
             tr("range %1 to %2%3").arg(text(spec.min), text(spec.max), u));
}

ParameterLook parameterLook(const std::string& key) {
    const auto& spec = model::ParameterRegistry::instance().spec(key);
    for (const Entry& e : kEntries) {
        if (key == e.key) return {key, tr(e.label), QString::fromUtf8(e.unit), e.scale};
    }
    const QString unit = spec.displayUnit == "1" ? QString() : QString::fromStdString(spec.displayUnit);
    return {key, labelFromDescription(spec), unit, spec.displayScale};
}

double signalScale(calibrate::FitSignal s) {
    return s == calibrate::FitSignal::Position || s == calibrate::FitSignal::Velocity ? 1e3 : 1e-5;
}

QString signalUnit(calibrate::FitSignal s) {
    switch (s) {
        case calibrate::FitSignal::Position: return QStringLiteral("mm");
        case calibrate::FitSignal::Velocity: return QStringLiteral("mm/s");
        default: return QStringLiteral("bar");
    }
}

QString signalTitle(calibrate::FitSignal s) {
    const auto name = calibrate::fitSignalName(s);
    return QStringLiteral("%1 [%2]").arg(QString::fromUtf8(name.data(), static_cast<qsizetype>(name.size())), signalUnit(s));
}

BoundedText::BoundedText(int maxLines, QWidget* parent) : QTextEdit(parent), maxLines_(maxLines) {
    setReadOnly(true);
    setFrameShape(QFrame::NoFrame);
    setLineWrapMode(QTextEdit::WidgetWidth);
    setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setVerticalScrollBarPolicy(Qt::ScrollBarAsNeeded);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    document()->setDocumentMargin(1);
    QPalette p = palette();
    p.setColor(QPalette::Base, Qt::transparent);
    setPalette(p);
    viewport()->setAutoFillBackground(false);
    fitHeight();
}

void BoundedText::setContent(const QString& plain) {
    setPlainText(plain);
    fitHeight();
    moveCursor(QTextCursor::Start);
    verticalScrollBar()->setValue(0);
}

void BoundedText::setTextColour(const QColor& c) {
    QPalette p = palette();
    p.setColor(QPalette::Text, c);
    setPalette(p);
}

void BoundedText::resizeEvent(QResizeEvent* e) {
    QTextEdit::resizeEvent(e);
    fitHeight();
}

void BoundedText::fitHeight() {
    QTextDocument* doc = document();
    doc->setTextWidth(viewport()->width());
    const double text = doc->size().height();  // lays the document out
    // The bottom of the maxLines_-th line as laid out (wrapped lines count one each).
    double cap = text;
    int lines = 0;
    for (QTextBlock b = doc->begin(); b.isValid() && lines < maxLines_; b = b.next()) {
        const QTextLayout* layout = b.layout();
        for (int i = 0; i < layout->lineCount() && lines < maxLines_; ++i, ++lines) {
            cap = layout->position().y() + layout->lineAt(i).y() + layout->lineAt(i).height() + doc->documentMargin();
        }
    }
    const int h = (toPlainText().isEmpty() ? 0 : static_cast<int>(std::ceil(std::min(text, cap)))) + 2 * frameWidth();
    if (h != height()) setFixedHeight(h);
}

void fitRowsHeight(QTableWidget* table, int maxRows) {
    int h = table->horizontalHeader()->height() + 2 * table->frameWidth();
    for (int r = 0; r < std::min(table->rowCount(), maxRows); ++r) h += table->rowHeight(r);
    table->setMinimumHeight(h);
}

QString durationText(const io::RecordingSummary& s) { return seconds(s.duration_s); }

QString suppliesText(const io::RecordingInfo& info) {
    QStringList names;
    for (const auto k : info.supplies) names << supplyTitle(static_cast<int>(k));
    return names.join(QStringLiteral(", "));
}

bool hasEvents(const io::RecordingSummary& s) {
    return !s.tripped.empty() || !s.held.empty() || !s.gaps.empty() || !s.complete;
}

QString eventsText(const io::RecordingSummary& s) {
    // Short for the table's cell (the tooltip has every span): where, or how many.
    QStringList parts;
    if (!s.tripped.empty()) {
        parts << (s.tripped.size() == 1 ? tr("trip at %1").arg(seconds(s.tripped[0].t_s)) : tr("%1 trips").arg(s.tripped.size()));
    }
    if (!s.gaps.empty()) parts << tr("gaps");
    if (!s.held.empty()) parts << (s.held.size() == 1 ? tr("hold") : tr("%1 holds").arg(s.held.size()));
    if (!s.complete) parts << tr("cut short");
    return parts.isEmpty() ? tr("none") : parts.join(QStringLiteral(", "));
}

QString eventsToolTip(const io::RecordingSummary& s) {
    // Per kind a heading, then its first spans: a loaded rig loop can skip ticks a hundred times.
    constexpr std::size_t kListed = 5;
    QStringList lines;
    auto list = [&](const std::vector<io::RecordingSpan>& spans, const QString& heading, const char* span) {
        if (spans.empty()) return;
        lines << heading;
        double total = 0.0;
        for (std::size_t i = 0; i < spans.size(); ++i) {
            total += spans[i].duration_s;
            if (i < kListed) {
                lines << QStringLiteral("  ") + tr(span).arg(seconds(spans[i].t_s), seconds(spans[i].duration_s)).arg(spans[i].rows);
            }
        }
        if (spans.size() > kListed) {
            lines << QStringLiteral("  ") + tr("and %1 more, %2 in all").arg(spans.size() - kListed).arg(seconds(total));
        }
    };
    list(s.tripped, tr("Tripped (left out of the fit):"), QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "at t = %1 for %2 (%3 rows)"));
    list(s.gaps, tr("Ticks without rows (a communication fault or skipped ticks; kept in the fit):"),
         QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "after t = %1 for %2 (%3 ticks)"));
    list(s.held, tr("Paused, holding (kept in the fit):"), QT_TRANSLATE_NOOP("ehss::ui::CalibrateDialog", "at t = %1 for %2 (%3 rows)"));
    if (!s.complete) lines << tr("Cut short: the recording has no end marker.");
    if (lines.isEmpty()) lines << tr("No trip, hold or missing rows.");
    return lines.join(QLatin1Char('\n'));
}

}  // namespace ehss::ui
