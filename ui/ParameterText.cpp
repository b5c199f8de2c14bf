#include "ParameterText.h"

#include <cmath>

namespace ehss::ui {

QString displayValueWithUnit(const model::ParameterSpec& spec, double si) {
    if (!spec.choices.empty()) {
        const double i = std::round(si);
        if (i == si && i >= 0 && i < static_cast<double>(spec.choices.size())) {
            return QString::fromStdString(spec.choices[static_cast<std::size_t>(i)]);
        }
    }
    const QString unit = displayUnit(spec);
    return unit.isEmpty() ? displayValue(spec, si) : displayValue(spec, si) + ' ' + unit;
}

QString parameterLabel(const std::string& key) {
    const std::string name = key.substr(key.find('.') + 1);
    for (const auto& s : model::ParameterRegistry::instance().specs()) {
        if (s.key != key && s.key.substr(s.key.find('.') + 1) == name) return QString::fromStdString(key);
    }
    return QString::fromStdString(name);
}

QString parameterText(const std::string& key, double si) {
    return parameterLabel(key) + ' ' + displayValueWithUnit(model::ParameterRegistry::instance().spec(key), si);
}

std::vector<std::string> differingKeys(const model::ParameterSet& a, const model::ParameterSet& b) {
    std::vector<std::string> out;
    for (const auto& s : model::ParameterRegistry::instance().specs()) {
        if (a.get(s.key) != b.get(s.key)) out.push_back(s.key);
    }
    return out;
}

}  // namespace ehss::ui
