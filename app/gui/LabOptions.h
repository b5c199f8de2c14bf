#pragma once
// ehss-lab command line. Bad values throw LabUsageError (exit code 2) naming the option,
// the value and what is allowed.
#include <optional>
#include <stdexcept>
#include <string>

#include "session/BackendFactory.h"

namespace ehss::lab {

class LabUsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct LabOptions {
    std::optional<std::string> experiment;  // built-in id, experiment .json, reference .csv
    std::optional<std::string> controller;  // absmc | smc | pid
    std::optional<std::string> backend;     // sim | modbus://HOST:PORT
    std::optional<session::RigConnection> rig;   // --register-map, --reply-timeout-ms, --unit-id
    std::optional<std::string> setup;       // setup .json
    std::optional<double> speed;            // 0.1..10, or 0 ("max")
    bool autostart = false;
    std::optional<std::string> screenshot;  // PNG path
    double after_s = 5.0;                   // simulated seconds before the screenshot
    bool afterGiven = false;
    int width = 1600, height = 1000;
    bool sizeGiven = false;
    std::optional<std::string> settingsFile;  // INI file instead of the user's settings
    std::optional<std::string> lang;          // UI language code ("de"); default: the system locale
    bool help = false;
    bool version = false;
};

LabOptions parseLabOptions(int argc, char** argv);
extern const char* kLabHelp;

}  // namespace ehss::lab
