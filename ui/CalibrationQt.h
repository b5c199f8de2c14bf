#pragma once
// core/calibrate/Calibration.h for Qt code. Its FitOptions has a member named `signals`, and
// Qt's keyword macro `signals` (Q_SIGNALS, "public") would rewrite that name: the header is
// read with the macro lifted, and the member reached through compared().
#include <QtCore/qobjectdefs.h>

#pragma push_macro("signals")
#undef signals
#include "calibrate/Calibration.h"

namespace ehss::ui {
inline std::vector<calibrate::FitSignal>& compared(calibrate::FitOptions& o) { return o.signals; }
inline const std::vector<calibrate::FitSignal>& compared(const calibrate::FitOptions& o) { return o.signals; }
}  // namespace ehss::ui
#pragma pop_macro("signals")
