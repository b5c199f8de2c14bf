#pragma once
// The signals the charts show: a signal of the core catalogue (experiment/SignalCatalogue.h,
// which names it, gives its SI unit and reads it from a sample) with what the GUI adds: the
// display unit (this file speaks mm, bar, L/min, V), the legend text, colour and pen style.
#include <QColor>
#include <QString>
#include <array>
#include <cstddef>
#include <string_view>
#include <utility>
#include <vector>

#include "experiment/SignalCatalogue.h"
#include "model/PlantParams.h"
#include "session/RunState.h"

namespace ehss::ui {

using SampleGetter = double (*)(const experiment::Sample&);

inline constexpr double kMm = 1e3;        // m -> mm
inline constexpr double kBarPerPa = 1e-5;  // Pa -> bar
inline constexpr double kLpmPerM3s = 60000.0;  // m^3/s -> L/min

// Display unit and factor of an SI unit: m -> mm, m/s -> mm/s, Pa -> bar, m^3/s -> L/min; any
// other unit is shown as it is.
struct DisplayUnit {
    std::string_view unit;
    double scale;
};
constexpr DisplayUnit displayUnit(std::string_view si) noexcept {
    if (si == "m") return {"mm", kMm};
    if (si == "m/s") return {"mm/s", kMm};
    if (si == "Pa") return {"bar", kBarPerPa};
    if (si == "m^3/s") return {"L/min", kLpmPerM3s};
    return {si, 1.0};
}

namespace detail {
template <std::size_t I>
double displayValue(const experiment::Sample& s) {
    constexpr const experiment::SignalDef& d = experiment::kSignals[I];
    return d.get(s) * displayUnit(d.unit).scale;
}
template <std::size_t... I>
constexpr std::array<SampleGetter, sizeof...(I)> displayGetters(std::index_sequence<I...>) noexcept {
    return {&displayValue<I>...};
}
inline constexpr auto kDisplayGetters = displayGetters(std::make_index_sequence<experiment::kSignals.size()>());
}  // namespace detail

// The display value of a catalogue signal as a plain function (the decimators group traces by
// it): e.g. x in mm, ps in bar, e = x - x_d in mm.
constexpr SampleGetter displayGetter(experiment::SignalId id) noexcept {
    return detail::kDisplayGetters[experiment::signalIndex(id)];
}

struct Channel {
    experiment::SignalId signal = experiment::SignalId::Position;
    QString name;      // legend text
    QString unit;      // display unit
    SampleGetter get = nullptr;  // display value of a sample
    QColor color;
    Qt::PenStyle style = Qt::SolidLine;
};

// A chart channel of a catalogue signal: unit and getter from the catalogue, legend, colour and
// pen from the caller.
Channel chartChannel(experiment::SignalId signal, const QString& legend, const QColor& color,
                     Qt::PenStyle style = Qt::SolidLine);

// Per supply kind (fixed, vspc, load_sensing): one colour everywhere in the application.
QColor supplyColor(int supply);
QString supplyTitle(int supply);
// "Fixed pump, VSPC, Load sensing"
QString suppliesText(const std::vector<model::SupplyKind>& supplies);
// The run state in the operator's words ("running", "approach to x_d(0)", "paused, holding the
// rig", "finished (incomplete)", ...).
QString runStateText(session::RunState state);

}  // namespace ehss::ui
