#pragma once
// Named parameters with metadata (Hopsan's way): every value of MODEL.md is an entry with a
// key, SI unit, description, default and valid range, so the CLI, parameter files and the GUI
// list, validate and edit them without hand-written per-field code.
//
// A ParameterSet is a plain value type (a vector of doubles indexed like the registry): cheap
// to copy, so it doubles as the snapshot the control loop picks up at the next tick.
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace ehss::model {

// Bad user input: the message names the field, the value, the unit and the allowed range.
class ParameterError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

struct ParameterSpec {
    std::string key;          // "group.name", e.g. "plant.mass"
    std::string unit;         // SI unit, "1" for dimensionless
    std::string description;  // one sentence, with the MODEL.md equation where there is one
    double defaultValue = 0.0;
    double min = 0.0;  // inclusive
    double max = 0.0;  // inclusive
    // How the UI shows it (bar, mm, L/min): displayValue = value * displayScale.
    std::string displayUnit;
    double displayScale = 1.0;
    bool integer = false;  // 0/1 switches and counts
    // Names of the values 0, 1, ... of a switch ("lumped", "physical"): accepted wherever a
    // value is (--set KEY=NAME, a JSON string), and shown in messages and listings.
    std::vector<std::string> choices;
    // Takes effect when changed during a run (at the next tick). Structural parameters
    // (the supply model, the spool state, the control period, the safety limits, ...) are
    // read when a run starts: editors refuse them while a run is active.
    bool liveTunable = true;

    // Index of a choice name, or -1.
    int choiceIndex(std::string_view name) const;
    std::string choicesText() const;  // "0 = lumped, 1 = physical" (empty without choices)

    std::string group() const { return key.substr(0, key.find('.')); }
    // " bar", " m/s", ...; empty for a dimensionless value (unit "1").
    std::string unitSuffix() const;
    std::string rangeText() const;  // "[min, max] unit"
};

// The one table of every parameter. Ordered by group; indices are stable within a build.
class ParameterRegistry {
public:
    static const ParameterRegistry& instance();

    const std::vector<ParameterSpec>& specs() const { return specs_; }
    std::size_t size() const { return specs_.size(); }
    // Index of key, or nullopt.
    std::optional<std::size_t> find(std::string_view key) const;
    // Index of key; throws ParameterError naming the key (with a close match if any).
    std::size_t indexOf(std::string_view key) const;
    const ParameterSpec& spec(std::string_view key) const { return specs_[indexOf(key)]; }

private:
    ParameterRegistry();
    std::vector<ParameterSpec> specs_;
};

class ParameterSet {
public:
    // All defaults (the "paper rig" reference configuration of MODEL.md).
    ParameterSet();

    double get(std::string_view key) const;
    double at(std::size_t index) const { return values_[index]; }
    // Validates value against the spec (finite, in range, integer if required); throws
    // ParameterError. Cross-field rules are checked by validate().
    void set(std::string_view key, double value);
    // "key=value" as given on a command line; value in SI units.
    void assign(std::string_view assignment);

    // Cross-field consistency (rod smaller than piston, bounds ordered, ...); throws.
    void validate() const;

    // Keys whose value differs from the default.
    std::vector<std::string> changedKeys() const;

    // JSON: a flat object {"plant.mass": 15.0, ...}. Nested objects {"plant": {"mass": 15}}
    // are accepted too. Unknown keys, wrong types, NaN/Inf and out-of-range values throw
    // ParameterError naming key, value, unit and range; the set is unchanged on error.
    nlohmann::json toJson() const;
    void mergeJson(const nlohmann::json& json, const std::string& sourceName = "parameters");
    void loadFile(const std::string& path);  // mergeJson of a file; errors name the file
    void saveFile(const std::string& path) const;

    bool operator==(const ParameterSet& other) const { return values_ == other.values_; }

private:
    std::vector<double> values_;
};

// Formats a double compactly for messages ("1e+09", "0.86").
std::string formatValue(double value);

}  // namespace ehss::model
