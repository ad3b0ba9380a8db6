#pragma once
// The testing machine's own travel under load, from a blank test (the piston pressed on the
// empty base, same machine and load cell), and its subtraction from a specimen's curve: what
// an Instron user does to correct for the frame's compliance.
#include <string>

#include "core/curve.hpp"

namespace graincal {

// x_frame(F) = compliance * F + toe * (1 - exp(-F / toe_force)): a linear frame with a seating
// toe (the platens bedding in) that is spent by a few toe forces; toe = 0 for a linear frame.
struct FrameCompliance {
  double compliance_m_per_n = 0;
  double toe_m = 0;
  double toe_force_n = 0;
  double max_force_n = 0;     // the blank run's highest load
  double rms_residual_m = 0;  // of the fit on the loading branch
  bool with_toe = false;      // the toe model beat the linear one (AICc)
  double travel_m(double force_n) const;
};

// Fits the loading branch of a blank run (from its first positive load to its peak). Both
// models are least squares with a free zero offset, the toe force on a log grid; the toe model is kept when its AICc
// is lower. Throws ConfigError "<file>: not a blank test: <why>" when the mean displacement of
// a tenth of the loading points falls below an earlier tenth's by more than 10 % of the travel
// (a blank run is monotonic), or when it has fewer than 10 loading points.
FrameCompliance fit_blank_test(const Curve& blank, const std::string& file);

// The specimen's own curve: each displacement less the frame's travel at its force.
Curve subtract_frame(const Curve& test, const FrameCompliance& frame);

}  // namespace graincal
