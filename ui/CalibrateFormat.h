#pragma once
// Shared by the Calibrate dialog's sources: the tables' columns, and how values show. A
// parameter shows with a label and in a unit that suits the values a rig has (the bulk
// modulus in GPa, the valve flow gain in mm²/V, a leakage in L/(min·bar)), not always the
// registry's display unit (bar would give "10000 bar"); keys without an entry of their own use
// the registry's display unit and the first clause of its description. Numbers show with four
// significant digits, without an exponent from 0.001 to a million. Parsing accepts the locale's
// decimal separator and the C one, like the tuning panel. The fit's signals show in mm and bar.
#include <QColor>
#include <QString>
#include <QTextEdit>
class QTableWidget;
#include <optional>
#include <string>

#include "ParameterText.h"  // displayUnit, displayValue
#include "calibrate/Calibration.h"
#include "io/Recording.h"

namespace ehss::ui {

inline const QColor kRefusedBackground{0xf8, 0xd7, 0xda};

// Columns of the parameters-to-fit table.
enum ParameterColumn { kColFit, kColKey, kColUnit, kColNominal, kColLo, kColHi, kColCount };
// Columns of the results table.
enum ResultColumn { kResParameter, kResUnit, kResStart, kResFitted, kResInterval, kResIdentifiable, kResCount };
// Columns of the recordings table.
enum RecordingColumn { kRecFile, kRecDuration, kRecSupply, kRecEvents, kRecCount };

// v with `digits` significant digits: fixed notation (trailing zeros dropped) for
// 0.001 <= |v| < 1e6, else an exponent ("1.2e-07").
QString formatNumber(double v, int digits = 4);
// "[lo, hi]" with the digits it takes for the two to differ (4 at least, 8 at most).
QString formatInterval(double lo, double hi);

// How the dialog shows one parameter.
struct ParameterLook {
    std::string key;
    QString label;  // "Bulk modulus" (translated)
    QString unit;   // "GPa"; empty for a number without a unit
    double scale = 1.0;  // shown = SI * scale

    QString text(double si) const { return formatNumber(si * scale); }
    QString withUnit(double si) const { return unit.isEmpty() ? text(si) : text(si) + QLatin1Char(' ') + unit; }
    std::optional<double> parse(const QString& shown) const;  // SI; nullopt if not a finite number
    // The key, the description, the range in this unit: for tooltips.
    QString details() const;
};
ParameterLook parameterLook(const std::string& key);  // throws like ParameterRegistry::spec

// Read-only wrapped text that looks like a label: as tall as its text at its width, up to
// maxLines, beyond which it scrolls (the fit's summary and warnings: many recordings must not
// push the results out of the dialog).
class BoundedText : public QTextEdit {
public:
    explicit BoundedText(int maxLines, QWidget* parent = nullptr);
    void setContent(const QString& plain);
    void setTextColour(const QColor& c);

protected:
    void resizeEvent(QResizeEvent* e) override;

private:
    void fitHeight();
    int maxLines_;
};
// A table's minimum height set to show its header and every row (at most maxRows) without
// scrolling.
void fitRowsHeight(QTableWidget* table, int maxRows);

// Display scale and unit of a fit signal (SI inside: m, m/s, Pa).
double signalScale(calibrate::FitSignal s);
QString signalUnit(calibrate::FitSignal s);
QString signalTitle(calibrate::FitSignal s);

// The recordings table's words for a recording: "12.5 s", "VSPC, Load sensing", and its trips,
// holds and ticks without rows ("trip at 3.2 s, gaps, hold"; "none"). The tooltip lists every
// span with its length.
QString durationText(const io::RecordingSummary& s);
QString suppliesText(const io::RecordingInfo& info);
QString eventsText(const io::RecordingSummary& s);
QString eventsToolTip(const io::RecordingSummary& s);
bool hasEvents(const io::RecordingSummary& s);

}  // namespace ehss::ui
