#pragma once
// How a parameter reads in the GUI: its value in its display unit (bar, mm, L/min; six
// significant digits), its short label ("alpha" for vspc.alpha, "p_fix" for supply.p_fix; the
// full key where two groups share a name) and which keys differ between two parameter sets.
// The setup dock's difference list, the runs table's columns and the overlay labels use these.
#include <QString>
#include <string>
#include <vector>

#include "CoreText.h"
#include "model/Parameters.h"

namespace ehss::ui {

inline QString displayUnit(const model::ParameterSpec& spec) {
    return spec.displayUnit == "1" ? QString() : QString::fromStdString(spec.displayUnit);
}

inline QString displayValue(const model::ParameterSpec& spec, double si) {
    return num(si * spec.displayScale, 'g', 6);
}

// The value and its unit ("80 bar", "0.75"); a switch by its choice name ("physical").
QString displayValueWithUnit(const model::ParameterSpec& spec, double si);
QString parameterLabel(const std::string& key);
// "alpha 0.75", "p_fix 80 bar".
QString parameterText(const std::string& key, double si);
// Registry order.
std::vector<std::string> differingKeys(const model::ParameterSet& a, const model::ParameterSet& b);

}  // namespace ehss::ui
