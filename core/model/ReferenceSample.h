#pragma once
// One sample of a position reference x_d(t) with its analytic derivatives up to the third
// (MODEL.md section 5): what a controller reads at each tick. The references that produce it
// live in experiment/Reference.h; the controllers (control/) see only this struct.

namespace ehss::model {

struct ReferenceSample {
    double position_m = 0.0;     // x_d
    double velocity_m_s = 0.0;   // x_d'
    double accel_m_s2 = 0.0;     // x_d''
    double jerk_m_s3 = 0.0;      // x_d'''
};

}  // namespace ehss::model
