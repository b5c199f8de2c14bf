#pragma once
// Live tuning, generated from the parameter metadata (Hopsan's way): a slider with a numeric
// field per tuning parameter (VSPC alpha, sigma1, sigma2, the load-sensing margin p_m, and the
// gains of the selected controller), and a table of every parameter. Display units and
// scales, tooltips (description, unit, range) and validation all come from ParameterSpec.
// An entry that does not validate is refused: the message names key, value, unit and range,
// and the previous value stays. During a run the structural parameters (liveTunable false)
// are greyed out and refused. Each row and table row can be restored to its default (context
// menu), all at once with "Restore all defaults" (asks first); restored values are edits like any
// other, and every edit can be undone (Ctrl+Z, ParameterUndo).
//
// Layout: the rows scroll; each has a slider of at least kMinSliderWidth px and a value box
// wide enough for six significant digits, on one line when there is room and on two (name
// above slider and value) when the dock is narrow; the panel never gets narrower than that.
// The refusal banner sits below the rows, so showing it never moves a row under the pointer.
#include <QWidget>
#include <map>
#include <vector>

#include "control/Controller.h"
#include "model/Parameters.h"

class QAction;
class QLabel;
class QLineEdit;
class QMenu;
class QMessageBox;
class QPushButton;
class QScrollArea;
class QSlider;
class QTableWidget;
class QTableWidgetItem;
class QGridLayout;
class QGroupBox;

namespace ehss::ui {

class ParameterUndo;

class TuningPanel : public QWidget {
    Q_OBJECT
public:
    explicit TuningPanel(QWidget* parent = nullptr);

    void setParameters(const model::ParameterSet& params);
    const model::ParameterSet& parameters() const { return params_; }
    void setController(control::ControllerKind kind);
    // What "restore default" restores (the experiment's defaults on the plant profile).
    void setDefaults(const model::ParameterSet& defaults);
    const model::ParameterSet& defaults() const { return defaults_; }
    // While running, structural parameters are read-only (greyed, refused with a message).
    void setRunning(bool running);
    bool isRunning() const { return running_; }
    // Programmatic entry in display units, as if typed; returns false if refused.
    bool enter(const std::string& key, const QString& displayText);
    bool restoreDefault(const std::string& key);
    // Every parameter that may change now back to its default; returns how many changed, -1
    // if refused (the combination does not validate).
    int restoreAllDefaults();
    // "Restore all defaults" as the button and the table menu do it: asks first (window-modal
    // question "restoreAllDialog" listing what changes; returns at once, Restore restores) and
    // returns the dialog; nullptr, with a message, when every value is at its default already.
    QMessageBox* askRestoreAllDefaults();
    // Sets several values as one edit (validated together; refused as a whole, with a message,
    // if one does not validate or is structural during a run). One undo step.
    bool applyValues(const std::vector<std::pair<std::string, double>>& values);
    ParameterUndo* undoHistory() const { return undo_; }
    QString message() const;
    QTableWidget* table() const { return table_; }
    QWidget* allParametersWidget() const { return allPage_; }

    static std::vector<std::string> tuningKeys(control::ControllerKind kind);
    static constexpr int kMinSliderWidth = 100;
    QSize sizeHint() const override { return {340, 360}; }

signals:
    // The set changed (already validated): key, old and new SI values.
    void parameterEdited(const QString& key, double oldValue, double newValue);

private:
    struct Row {
        std::string key;
        QWidget* container = nullptr;
        QSlider* slider = nullptr;
        QLineEdit* edit = nullptr;
        QLabel* label = nullptr;
        QAction* restore = nullptr;  // "Restore default (value)"
        double lo = 0, hi = 1;  // slider span, SI
        bool log = false;
    };
    void buildRows();
    void layRows(bool twoLines);
    bool eventFilter(QObject* watched, QEvent* e) override;
    void buildTable();
    bool apply(const std::string& key, double value);
    void refresh(const std::string& key);
    void refuse(const QString& text);
    bool refuseIfStructural(const std::string& key);
    void showTableMenu(const QPoint& pos);
    void updateRestoreTexts();
    int sliderPos(const Row& r, double v) const;
    double sliderValue(const Row& r, int pos) const;
    QString displayText(const std::string& key, double si) const;

    model::ParameterSet params_;
    model::ParameterSet defaults_;
    control::ControllerKind controller_ = control::ControllerKind::Absmc;
    std::vector<Row> rows_;
    QLabel* message_ = nullptr;
    QTableWidget* table_ = nullptr;
    QWidget* allPage_ = nullptr;
    QScrollArea* scroll_ = nullptr;
    QGridLayout* grid_ = nullptr;
    int oneLineWidth_ = 0, twoLineWidth_ = 0;
    bool twoLines_ = false;
    QMenu* tableMenu_ = nullptr;
    std::map<std::string, int> tableRow_;
    bool updating_ = false;
    bool running_ = false;
    ParameterUndo* undo_ = nullptr;
};

}  // namespace ehss::ui
