#pragma once
// The signals the charts show, with the display unit (this file speaks bar, mm, L/min, V).
#include <QColor>
#include <QString>

#include "experiment/Sample.h"

namespace ehss::ui {

using SampleGetter = double (*)(const experiment::Sample&);

struct Channel {
    QString name;    // legend text
    QString unit;    // display unit
    SampleGetter get;  // display value of a sample
    QColor color;
    Qt::PenStyle style = Qt::SolidLine;
};

inline constexpr double kMm = 1e3;        // m -> mm
inline constexpr double kBarPerPa = 1e-5;  // Pa -> bar
inline constexpr double kLpmPerM3s = 60000.0;  // m^3/s -> L/min

namespace ch {
inline double xd(const experiment::Sample& s) { return s.xd_m * kMm; }
inline double x(const experiment::Sample& s) { return s.x_m * kMm; }
// Tracking error e = x - x_d (MODEL.md, as the metrics): positive where x is above x_d.
inline double error(const experiment::Sample& s) { return (s.x_m - s.xd_m) * kMm; }
inline double p1(const experiment::Sample& s) { return s.p1_Pa * kBarPerPa; }
inline double p2(const experiment::Sample& s) { return s.p2_Pa * kBarPerPa; }
inline double ps(const experiment::Sample& s) { return s.ps_Pa * kBarPerPa; }
inline double psd(const experiment::Sample& s) { return s.psd_Pa * kBarPerPa; }
inline double margin(const experiment::Sample& s) { return s.margin_Pa * kBarPerPa; }
inline double u(const experiment::Sample& s) { return s.u_V; }
inline double urv(const experiment::Sample& s) { return s.urv_V; }
inline double flow(const experiment::Sample& s) { return s.pumpFlow_m3_s * kLpmPerM3s; }
}  // namespace ch

// Per supply kind (fixed, vspc, load_sensing): one colour everywhere in the application.
QColor supplyColor(int supply);
QString supplyTitle(int supply);

}  // namespace ehss::ui
