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

// Ticks of the fixed range [lo, hi] for an axis that can label at most `most` of them: of the
// 1-2-5 steps with `fewest` to `most` multiples in the range the one whose count is nearest to
// `target` (ties: the coarser; target below fewest: the coarsest), else (no step gives that
// many: most < fewest, or a range whose ladder skips from fewer to more) the finest with at
// most `most`. Empty when the range is empty or not finite, or most < 1.
NiceTicks boundedTicks(double lo, double hi, int fewest, int most, int target = 0);

// The value range of data [lo, hi] on an axis that labels at most `most` ticks: [lo, hi]
// widened as little as possible so that one 1-2-5 step has min(fewest, most) to `most` ticks in
// it (a step with too few is given more by widening), its ends snapped outwards to a tenth of
// the span where that keeps the count. With most >= 4 and fewest = 4 the axis shows 4 or more
// round labels for any data (the widening costs a third of the height at worst, about 5 % on
// average for most = 5). Unchanged when empty or not finite.
void fitRange(double& lo, double& hi, int fewest, int most);

}  // namespace ehss::ui
