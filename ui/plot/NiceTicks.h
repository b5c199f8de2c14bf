#pragma once
// Round axis ticks: a 1-2-5 step (1, 2, 5, 10, 20, 50, ... times a power of ten) chosen so that
// about `target` ticks fall in the range, the ticks at whole multiples of the step (so 0 is a
// tick whenever the range holds it, and a scrolling time axis keeps its labels), and labels
// with just the decimals the step needs: "10", "20", "30"; "0.0", "0.2"; never "10.21", never
// "-2.776e-17" or "-0.0" for zero. Pure functions, no Qt Charts.
#include <QList>
#include <QString>

namespace ehss::ui {

struct NiceTicks {
    double step = 0.0;       // 0 when the range is empty or not finite
    int decimals = 0;        // digits after the point every label has
    QList<double> values;    // ascending, each k * step for a whole k, all within [lo, hi]
    QStringList labels;      // one per value
};

// The 1-2-5 step nearest to (hi - lo) / target (target < 1 counts as 1).
double niceStep(double lo, double hi, int target);

// Ticks of [lo, hi] (swapped if hi < lo) with the step of niceStep(), or a finer 1-2-5 step
// where that leaves fewer than two ticks in the range; at most ~12 * target + 2 ticks. Empty
// when the range is empty or not finite.
NiceTicks niceTicks(double lo, double hi, int target);

// [lo, hi] widened outwards to the nearest multiples of niceStep(lo, hi, target): the axis then
// begins and ends on a labelled tick. Unchanged when empty or not finite.
void niceRange(double& lo, double& hi, int target);

// The label of value k * step with the given decimals: exact zero for k = 0, no "-0".
QString niceLabel(double value, int decimals);

}  // namespace ehss::ui
