#pragma once
// The shadow twin commissioned on the rig it watches (issue 20, item 4). The built-in thresholds
// (rig::MonitorConfig) fit only a rig that is the model; on any other rig the operator records
// clean runs (ehss-lab records every rig run), ticks them in the commissioning dialog (Run >
// Commission twin…) and computes the baseline with the code of `ehss-cli twin-baseline`
// (calibrate::loadTwinBaselineRecording + calibrate::twinBaseline on the runs' recordings).
// The baseline is kept per rig (the settings, by backend URL) and with the setup
// (Setup::twinBaseline, "twin_baseline"), and every run on that rig uses it. A twin without one
// says so where the operator looks: under the setup dock's twin box, in the status bar for the
// whole run, in the event log at the start, and in every alarm it raises.
// Parts read: settings, backend, library, setup, messages, window.
#include <QObject>
#include <QString>

#include <nlohmann/json.hpp>

#include "WindowParts.h"
#include "experiment/ExperimentRunner.h"

class QDialog;

namespace ehss::ui {

class TwinCommissioning : public QObject {
    Q_OBJECT
public:
    TwinCommissioning(const WindowParts& parts, QObject* parent);

    // The baseline kept for a rig (the object `ehss-cli twin-baseline --out` writes), or null.
    nlohmann::json baselineFor(const QString& url) const;
    // Keeps (a valid baseline; throws std::invalid_argument naming the field otherwise) or
    // forgets (null) the baseline of a rig; the setup dock follows.
    void keep(const QString& url, const nlohmann::json& baseline);
    // A run on url with a twin: its thresholds and where they come from (TwinOptions::baseline;
    // empty: uncommissioned).
    void applyTo(const QString& url, experiment::TwinOptions& twin) const;
    // "commissioned on 2 runs (factor 3)" / "uncommissioned: built-in thresholds", for url.
    QString describe(const QString& url) const;
    // The setup dock's note under its twin box, for the backend in force.
    void refresh();

    // The baseline of recordings (ehss-cli twin-baseline's code): throws std::invalid_argument
    // naming the file or the option.
    static nlohmann::json compute(const std::vector<std::string>& recordings, double factor);

    // Window-modal, returns at once: the rig's recorded runs, the factor, Compute, Keep.
    QDialog* openDialog();

private:
    const WindowParts& parts_;
};

}  // namespace ehss::ui
