#pragma once
// The quintic smoothstep of MODEL.md section 5, q(s) = 10 s^3 - 15 s^4 + 6 s^5 on s in [0, 1]
// (q = 0 at 0 and 1 at 1, its first and second derivatives zero at both ends), with its time
// derivatives for s = (t - t0) / T. Peak speed 1.875 / T, peak acceleration 5.7735 / T^2 (per
// unit of travel). Used by the re-arm blend and the approach to x_d(0).
#include <algorithm>

namespace ehss::model {

struct Quintic {
    double q = 0.0;     // 1
    double dq = 0.0;    // 1/s
    double ddq = 0.0;   // 1/s^2
    double dddq = 0.0;  // 1/s^3
};

inline Quintic quintic(double s, double T) noexcept {
    const double c = std::clamp(s, 0.0, 1.0);
    Quintic r;
    r.q = c * c * c * (10.0 - 15.0 * c + 6.0 * c * c);
    if (s > 0.0 && s < 1.0) {
        r.dq = 30.0 * c * c * (1.0 - 2.0 * c + c * c) / T;
        r.ddq = 60.0 * c * (1.0 - 3.0 * c + 2.0 * c * c) / (T * T);
        r.dddq = 60.0 * (1.0 - 6.0 * c + 6.0 * c * c) / (T * T * T);
    }
    return r;
}

}  // namespace ehss::model
