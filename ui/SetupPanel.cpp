#include "SetupPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QScrollBar>
#include <QStackedWidget>
#include <QStandardItemModel>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <cmath>

#include "Channels.h"
#include "CoreText.h"
#include "ParameterText.h"
#include "experiment/Experiment.h"
#include "model/PlantProfile.h"

namespace ehss::ui {

namespace {
enum CustomKind { kBuiltin = 0, kRamp = 1, kSteps = 2, kCsv = 3 };
constexpr int kProfileName = Qt::UserRole + 1;  // a profile item's own (English) name
const double kSpeeds[] = {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 0.0};
}  // namespace

std::vector<std::string> availableProfiles() {
    return {model::profileName(model::PlantProfile::Reference), model::profileName(model::PlantProfile::Nonideal)};
}

void applyPlantProfile(model::ParameterSet& params, const std::string& profile) {
    model::applyProfile(params, model::parsePlantProfile(profile));
}

QString experimentDescription(const experiment::Experiment& e, const model::ParameterSet& inForce) {
    const double alpha = inForce.get("vspc.alpha");
    QString title = QString::fromStdString(e.title);
    // A title quoting an alpha ("alpha 0.86 (paper Figs 4-7)") quotes the one in force.
    static const QRegularExpression quoted(QStringLiteral("\\balpha (\\d+(?:\\.\\d+)?)"));
    const QRegularExpressionMatch m = quoted.match(title);
    if (m.hasMatch() && std::abs(m.captured(1).toDouble() - alpha) > 1e-12) {
        title.replace(m.capturedStart(1), m.capturedLength(1), QString::number(alpha, 'g', 4));
    }
    title = coreText(title);
    QStringList facts{QCoreApplication::translate("ehss::ui::SetupPanel", "%1 s").arg(num(e.duration_s, 'g', 4))};
    if (!m.hasMatch()) facts << parameterText("vspc.alpha", alpha);
    facts << parameterText("supply.p_fix", inForce.get("supply.p_fix"));
    const std::string plant = model::describeProfile(inForce);
    const std::string own = model::describeProfile(e.applyTo(model::ParameterSet{}));
    facts << (plant == own ? QCoreApplication::translate("ehss::ui::SetupPanel", "plant %1").arg(coreText(plant))
                           : QCoreApplication::translate("ehss::ui::SetupPanel", "plant %1 (the experiment's: %2)")
                                 .arg(coreText(plant), coreText(own)));
    return title.isEmpty() ? facts.join(QStringLiteral(" · ")) : title + '\n' + facts.join(QStringLiteral(" · "));
}

SetupPanel::SetupPanel(QWidget* parent) : QWidget(parent) {
    setObjectName("setupPanel");
    experimentBox_ = new QComboBox;
    experimentBox_->setObjectName("experimentBox");
    for (const auto& id : experiment::builtinExperimentIds()) {
        const auto e = experiment::makeBuiltinExperiment(id);
        experimentBox_->addItem(QString::fromStdString(id), kBuiltin);
        experimentBox_->setItemData(experimentBox_->count() - 1, coreText(e.title), Qt::ToolTipRole);
    }
    experimentBox_->addItem(tr("Ramp (custom)"), kRamp);
    experimentBox_->addItem(tr("Step list (custom)"), kSteps);
    experimentBox_->addItem(tr("CSV reference file"), kCsv);

    custom_ = new QStackedWidget;
    custom_->addWidget(new QWidget);
    auto mkMm = [](double v, double lo, double hi, const char* suffix) {
        auto* b = new QDoubleSpinBox;
        b->setRange(lo, hi);
        b->setDecimals(1);
        b->setValue(v);
        b->setSuffix(suffix);
        return b;
    };
    {
        auto* w = new QWidget;
        auto* f = new QFormLayout(w);
        f->setContentsMargins(0, 0, 0, 0);
        rampStart_ = mkMm(50, 0, 400, " mm");
        rampEnd_ = mkMm(350, 0, 400, " mm");
        rampSpeed_ = mkMm(100, 1, 2000, " mm/s");
        rampHold_ = mkMm(1, 0, 60, " s");
        rampReturn_ = new QCheckBox(tr("return to start"));
        rampReturn_->setChecked(true);
        f->addRow(tr("from"), rampStart_);
        f->addRow(tr("to"), rampEnd_);
        f->addRow(tr("speed"), rampSpeed_);
        f->addRow(tr("hold"), rampHold_);
        f->addRow(rampReturn_);
        custom_->addWidget(w);
    }
    {
        auto* w = new QWidget;
        auto* f = new QFormLayout(w);
        f->setContentsMargins(0, 0, 0, 0);
        stepsStart_ = mkMm(50, 0, 400, " mm");
        stepsMoves_ = new QLineEdit("1 1 200; 4 1 350; 7 1.5 50");
        stepsMoves_->setObjectName("stepsMoves");
        stepsMoves_->setToolTip(tr("Moves 'start_s duration_s target_mm', separated by ';'"));
        f->addRow(tr("start"), stepsStart_);
        f->addRow(tr("moves"), stepsMoves_);
        custom_->addWidget(w);
    }
    {
        auto* w = new QWidget;
        auto* h = new QHBoxLayout(w);
        h->setContentsMargins(0, 0, 0, 0);
        csvPath_ = new QLineEdit;
        csvPath_->setObjectName("csvPath");
        csvPath_->setPlaceholderText(tr("time s, position m"));
        auto* browse = new QPushButton(tr("Browse…"));
        h->addWidget(csvPath_, 1);
        h->addWidget(browse);
        browse->setObjectName("browseReference");
        // The window's file dialog (it remembers the folder); setCsvFile() takes the answer.
        connect(browse, &QPushButton::clicked, this, &SetupPanel::browseReferenceRequested);
        connect(csvPath_, &QLineEdit::editingFinished, this, [this] {
            if (!filling_) emit experimentChanged();
        });
        custom_->addWidget(w);
    }
    for (auto* b : {rampStart_, rampEnd_, rampSpeed_, rampHold_, stepsStart_}) {
        connect(b, &QDoubleSpinBox::editingFinished, this, [this] {
            if (!filling_) emit experimentChanged();
        });
    }
    connect(rampReturn_, &QCheckBox::toggled, this, [this] {
        if (!filling_) emit experimentChanged();
    });
    connect(stepsMoves_, &QLineEdit::editingFinished, this, [this] {
        if (!filling_) emit experimentChanged();
    });

    description_ = new QLabel;
    description_->setWordWrap(true);
    description_->setStyleSheet("color: #566573;");

    controllerBox_ = new QComboBox;
    controllerBox_->setObjectName("controllerBox");
    controllerBox_->addItem(tr("ABSMC"), "absmc");
    controllerBox_->setItemData(0, tr("Adaptive backstepping sliding-mode control (the paper's)"), Qt::ToolTipRole);
    controllerBox_->addItem(tr("SMC"), "smc");
    controllerBox_->addItem(tr("PID"), "pid");

    auto* supplies = new QWidget;
    auto* sv = new QVBoxLayout(supplies);
    sv->setContentsMargins(0, 0, 0, 0);
    for (int s = 0; s < 3; ++s) {
        supplyBoxes_[s] = new QCheckBox(supplyTitle(s));
        supplyBoxes_[s]->setObjectName(QString("supply-") + model::supplyName(static_cast<model::SupplyKind>(s)));
        supplyBoxes_[s]->setChecked(true);
        supplyBoxes_[s]->setStyleSheet(QString("QCheckBox { color: %1; font-weight: bold; }").arg(supplyColor(s).darker(115).name()));
        sv->addWidget(supplyBoxes_[s]);
        connect(supplyBoxes_[s], &QCheckBox::toggled, this, [this](bool) {
            if (!filling_) emit suppliesChanged();
        });
    }
    hardwareNote_ = new QLabel(tr("A rig drives the load-sensing supply only: the fixed pump and VSPC are paper-style "
                                  "estimates from its ps trace, not runs."));
    hardwareNote_->setObjectName("hardwareSupplyNote");
    hardwareNote_->setWordWrap(true);
    hardwareNote_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);  // wraps, never widens
    hardwareNote_->setStyleSheet("color: #7f8c8d; font-style: italic;");
    hardwareNote_->hide();
    sv->addWidget(hardwareNote_);

    twinBox_ = new QCheckBox(tr("shadow twin"));
    twinBox_->setObjectName("twinBox");
    twinBox_->setToolTip(tr("Runs the model beside each lane, driven by the same commands, and charts the residuals "
                            "measured - twin of x, v, p1, p2, ps. A residual monitor raises alarms (warnings in the "
                            "event log and status bar, never a safety trip) naming the likely cause. The twin's model "
                            "is the run's parameters (File > Load parameters for a calibrated set). On by default for "
                            "a rig, off for the simulation."));

    recordFailureBox_ = new QComboBox;
    recordFailureBox_->setObjectName("recordFailureBox");
    recordFailureBox_->addItem(tr("on failure: stop the run"), static_cast<int>(session::RecordingFailure::Stop));
    recordFailureBox_->addItem(tr("on failure: continue unrecorded"), static_cast<int>(session::RecordingFailure::Continue));
    recordFailureBox_->setToolTip(tr("Every rig run is recorded. If the recording fails (a full disk, an I/O error), "
                                     "stop ends the run at once through a safety trip (valve to safe); continue "
                                     "lets the run go on unrecorded with a warning banner. Saved with the setup "
                                     "(recording.on_failure)."));
    recordFailureLabel_ = new QLabel(tr("Recording"));

    profileBox_ = new QComboBox;
    profileBox_->setObjectName("profileBox");
    // Shown in the GUI's language; the profile's own (English) name is the item's kProfileName.
    for (const auto& p : availableProfiles()) {
        profileBox_->addItem(coreText(p));
        profileBox_->setItemData(profileBox_->count() - 1, QString::fromStdString(p), kProfileName);
    }

    speedBox_ = new QComboBox;
    speedBox_->setObjectName("speedBox");
    for (double s : kSpeeds) speedBox_->addItem(s == 0.0 ? tr("as fast as possible") : QString("%1x").arg(s), s);
    speedBox_->setCurrentIndex(3);

    // Narrow enough for 1024 px windows: the boxes elide their text, the list shows it whole.
    for (QComboBox* b : {experimentBox_, controllerBox_, profileBox_, speedBox_, recordFailureBox_}) {
        b->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
        b->setMinimumContentsLength(9);
    }
    auto* form = new QFormLayout;
    form->setLabelAlignment(Qt::AlignRight);
    form->addRow(tr("Experiment"), experimentBox_);
    form->addRow(custom_);
    form->addRow(description_);
    form->addRow(tr("Controller"), controllerBox_);
    form->addRow(tr("Supplies"), supplies);
    form->addRow(tr("Twin"), twinBox_);
    twinNote_ = new QLabel;
    twinNote_->setObjectName("twinNote");
    twinNote_->setWordWrap(true);
    twinNote_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);  // wraps, never widens
    twinNote_->setToolTip(tr("Run > Commission twin… computes the twin's alarm thresholds from clean runs on this rig"));
    twinNote_->hide();
    form->addRow(twinNote_);
    form->addRow(recordFailureLabel_, recordFailureBox_);
    recordFailureLabel_->hide();  // a rig's (setHardware)
    recordFailureBox_->hide();
    form->addRow(tr("Profile"), profileBox_);
    form->addRow(tr("Speed"), speedBox_);
    // What differs from the experiment's defaults: a marker always in view, the list under the form.
    marker_ = new QLabel;
    marker_->setObjectName("setupDifferencesMarker");
    marker_->setWordWrap(true);
    marker_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);  // wraps, never widens
    marker_->setTextFormat(Qt::RichText);
    differencesTitle_ = new QLabel;
    differencesTitle_->setObjectName("setupDifferencesTitle");
    differencesTitle_->setWordWrap(true);
    differencesTitle_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    differencesTitle_->setStyleSheet("font-weight: bold;");
    differences_ = new QTreeWidget;
    differences_->setObjectName("setupDifferences");
    differences_->setColumnCount(4);
    differences_->setHeaderLabels({tr("Parameter"), tr("Value"), tr("Default"), tr("Unit")});
    differences_->setRootIsDecorated(false);
    differences_->setUniformRowHeights(true);
    differences_->setSelectionMode(QAbstractItemView::NoSelection);
    differences_->setFocusPolicy(Qt::NoFocus);
    differences_->setTextElideMode(Qt::ElideMiddle);
    differences_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);  // as tall as its rows
    differences_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    differences_->header()->setStretchLastSection(false);
    differences_->header()->setSectionResizeMode(0, QHeaderView::Stretch);
    for (int c = 1; c < 4; ++c) differences_->header()->setSectionResizeMode(c, QHeaderView::ResizeToContents);
    differences_->setMinimumWidth(120);
    connect(marker_, &QLabel::linkActivated, this, [this] { scroll_->ensureWidgetVisible(differences_); });

    // The values changed before a new experiment started from its own: offered, never applied.
    offer_ = new QFrame;
    offer_->setObjectName("restoreOffer");
    offer_->setFrameShape(QFrame::StyledPanel);
    offer_->setStyleSheet("QFrame#restoreOffer { background: #fef5e7; border: 1px solid #f0b27a; }");
    offerText_ = new QLabel;
    offerText_->setObjectName("restoreOfferText");
    offerText_->setWordWrap(true);
    offerText_->setTextFormat(Qt::RichText);
    offerText_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    offerRestore_ = new QPushButton(tr("Restore"));
    offerRestore_->setObjectName("restoreOfferRestore");
    offerRestore_->setToolTip(tr("Set these values again (each an edit in the event log)"));
    auto* dismiss = new QPushButton(tr("Dismiss"));
    dismiss->setObjectName("restoreOfferDismiss");
    dismiss->setToolTip(tr("Keep the experiment's own parameters"));
    connect(offerRestore_, &QPushButton::clicked, this, &SetupPanel::restoreRequested);
    connect(dismiss, &QPushButton::clicked, this, &SetupPanel::clearOffer);
    auto* ov = new QVBoxLayout(offer_);
    ov->setContentsMargins(6, 4, 6, 4);
    ov->addWidget(offerText_);
    auto* ob = new QHBoxLayout;
    ob->addWidget(offerRestore_);
    ob->addWidget(dismiss);
    ob->addStretch(1);
    ov->addLayout(ob);
    offer_->hide();

    // The form scrolls when the dock is short (1024x700); the offer and the marker stay in view.
    auto* inner = new QWidget;
    auto* iv = new QVBoxLayout(inner);
    iv->setContentsMargins(0, 0, 0, 6);  // the scroll bar's room is the right margin (1024 px windows)
    iv->addLayout(form);
    iv->addWidget(differencesTitle_);
    iv->addWidget(differences_);
    iv->addStretch(1);
    scroll_ = new QScrollArea;
    scroll_->setObjectName("setupScroll");
    scroll_->setWidget(inner);
    scroll_->setWidgetResizable(true);
    scroll_->setFrameShape(QFrame::NoFrame);
    scroll_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    scroll_->setMinimumWidth(inner->minimumSizeHint().width() + scroll_->verticalScrollBar()->sizeHint().width());
    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(4, 6, 0, 0);
    v->setSpacing(4);
    auto* top = new QVBoxLayout;
    top->setContentsMargins(2, 0, 6, 0);
    top->addWidget(offer_);
    top->addWidget(marker_);
    v->addLayout(top);
    v->addWidget(scroll_, 1);

    connect(experimentBox_, &QComboBox::currentIndexChanged, this, [this](int i) {
        custom_->setCurrentIndex(experimentBox_->itemData(i).toInt());
        if (!filling_) emit experimentChanged();
    });
    connect(controllerBox_, &QComboBox::currentIndexChanged, this, [this] {
        if (!filling_) emit controllerChanged();
    });
    connect(profileBox_, &QComboBox::currentIndexChanged, this, [this] {
        if (!filling_) emit profileChanged();
    });
    connect(speedBox_, &QComboBox::currentIndexChanged, this, [this] {
        if (!filling_) emit speedChanged(speed());
    });
    // Size the stack to the page shown, not to its largest page.
    connect(custom_, &QStackedWidget::currentChanged, this, [this](int cur) {
        for (int i = 0; i < custom_->count(); ++i) {
            custom_->widget(i)->setSizePolicy(i == cur ? QSizePolicy::Preferred : QSizePolicy::Ignored,
                                              i == cur ? QSizePolicy::Preferred : QSizePolicy::Ignored);
        }
        custom_->adjustSize();
    });
    custom_->setCurrentIndex(kRamp);
    custom_->setCurrentIndex(kBuiltin);
}

void SetupPanel::setSpeed(double speed) {
    filling_ = true;
    int i = speedBox_->findData(speed);
    if (i < 0) {
        speedBox_->addItem(QString("%1x").arg(speed), speed);
        i = speedBox_->count() - 1;
    }
    speedBox_->setCurrentIndex(i);
    filling_ = false;
}

bool SetupPanel::twin() const { return twinBox_->isChecked(); }

void SetupPanel::setTwinNote(const QString& text, bool warn) {
    twinNote_->setText(text);
    twinNote_->setStyleSheet(warn ? QStringLiteral("color: #b9770e; font-weight: bold;")
                                  : QStringLiteral("color: #7f8c8d; font-style: italic;"));
    twinNote_->setVisible(!text.isEmpty());
}

QString SetupPanel::twinNote() const { return twinNote_->isVisible() ? twinNote_->text() : QString(); }

session::RecordingFailure SetupPanel::recordOnFailure() const {
    return static_cast<session::RecordingFailure>(recordFailureBox_->currentData().toInt());
}

void SetupPanel::setTwin(bool on) {
    filling_ = true;
    twinBox_->setChecked(on);
    filling_ = false;
}

void SetupPanel::setDescription(const QString& text) { description_->setText(text); }

QString SetupPanel::description() const { return description_->text(); }

void SetupPanel::showProfile(const std::string& inForce) {
    filling_ = true;
    const QString custom = QString::fromStdString(inForce);
    int i = profileBox_->findData(custom, kProfileName);
    // A profile no named one matches ("custom") is shown, never offered as a choice.
    for (int k = profileBox_->count(); k-- > 0;) {
        if (k != i && profileBox_->itemData(k).toString() == QLatin1String("in-force")) profileBox_->removeItem(k);
    }
    i = profileBox_->findData(custom, kProfileName);
    if (i < 0) {
        profileBox_->addItem(coreText(custom), QStringLiteral("in-force"));
        i = profileBox_->count() - 1;
        profileBox_->setItemData(i, custom, kProfileName);
        if (auto* m = qobject_cast<QStandardItemModel*>(profileBox_->model())) m->item(i)->setEnabled(false);
    }
    profileBox_->setCurrentIndex(i);
    profileBox_->setToolTip(
        profileBox_->itemData(i).toString() == QLatin1String("in-force")
            ? tr("The parameters' plant factors (profile.*, sensor.*, load.profile) match no named profile; "
                 "the setup's difference list names them. Choose a profile to set its factors.")
            : tr("The plant profile the parameters describe (MODEL.md section 7); choosing one sets its factors."));
    filling_ = false;
}

void SetupPanel::showDifferences(const QString& experimentId, const model::ParameterSet& inForce,
                                 const model::ParameterSet& defaults) {
    const auto& reg = model::ParameterRegistry::instance();
    differing_ = ui::differingKeys(inForce, defaults);
    differences_->clear();
    QStringList labels;
    for (const auto& key : differing_) {
        const auto& spec = reg.spec(key);
        auto* it = new QTreeWidgetItem(differences_, {parameterLabel(key), displayValueWithUnit(spec, inForce.get(key)),
                                                      displayValueWithUnit(spec, defaults.get(key)), displayUnit(spec)});
        // The unit is in its own column: the value cells without it (a switch keeps its name).
        if (spec.choices.empty()) {
            it->setText(1, displayValue(spec, inForce.get(key)));
            it->setText(2, displayValue(spec, defaults.get(key)));
        }
        it->setTextAlignment(1, Qt::AlignRight | Qt::AlignVCenter);
        it->setTextAlignment(2, Qt::AlignRight | Qt::AlignVCenter);
        it->setToolTip(0, QString::fromStdString(key + ": " + spec.description));
        labels << parameterLabel(key);
    }
    const int n = static_cast<int>(differing_.size());
    bool anyUnit = false;
    for (const auto& key : differing_) anyUnit = anyUnit || !displayUnit(reg.spec(key)).isEmpty();
    differences_->setColumnHidden(3, !anyUnit);  // no empty Unit column for dimensionless ones
    if (n == 0) {
        marker_->setText(tr("<span style='color:#7f8c8d;'>✓ %1's own parameters</span>").arg(experimentId.toHtmlEscaped()));
        marker_->setToolTip(tr("Every parameter has the experiment's default"));
    } else {
        QStringList shown = labels.mid(0, 4);
        if (n > 4) shown << tr("+%1 more").arg(n - 4);
        const QString count = n == 1 ? tr("1 parameter differs") : tr("%1 parameters differ").arg(n);
        marker_->setText(tr("<span style='color:#d35400;'>●</span> <b>%1</b> from %2's defaults: %3 (<a href='list'>list</a>)")
                             .arg(count, experimentId.toHtmlEscaped(), shown.join(QStringLiteral(", ")).toHtmlEscaped()));
        marker_->setToolTip(labels.join(QStringLiteral(", ")));
    }
    differencesTitle_->setText(tr("Differs from %1's defaults").arg(experimentId));
    differencesTitle_->setVisible(n > 0);
    differences_->setVisible(n > 0);
    if (n > 0) {
        const int row = differences_->sizeHintForRow(0);
        differences_->setFixedHeight(differences_->header()->sizeHint().height() + n * row + 2 * differences_->frameWidth());
    }
}

void SetupPanel::offerRestore(const QString& origin, const std::vector<std::pair<std::string, double>>& values,
                              const model::ParameterSet& defaults) {
    const auto& reg = model::ParameterRegistry::instance();
    offered_.clear();
    QStringList lines;
    for (const auto& [key, value] : values) {
        if (value == defaults.get(key)) continue;  // the new experiment has it already
        offered_.emplace_back(key, value);
        const auto& spec = reg.spec(key);
        lines << tr("%1 %2 (now %3)")
                     .arg(parameterLabel(key), displayValueWithUnit(spec, value), displayValueWithUnit(spec, defaults.get(key)))
                     .toHtmlEscaped();
    }
    offerOrigin_ = offered_.empty() ? QString() : origin;
    if (offered_.empty()) {
        offer_->hide();
        return;
    }
    const int n = static_cast<int>(offered_.size());
    const QString question = n == 1 ? tr("Restore the value changed on %1?").arg(origin)
                                    : tr("Restore the %1 values changed on %2?").arg(n).arg(origin);
    offerText_->setText("<b>" + question.toHtmlEscaped() + "</b><br>" + lines.join(QStringLiteral("<br>")));
    offer_->setToolTip(tr("The experiment started from its own parameters; these values from before are not applied "
                          "unless restored."));
    offer_->show();
}

void SetupPanel::clearOffer() {
    offered_.clear();
    offerOrigin_.clear();
    offer_->hide();
}

nlohmann::json SetupPanel::experimentSpec() const {
    const int kind = experimentBox_->currentData().toInt();
    switch (kind) {
        case kBuiltin:
            return {{"reference", {{"type", "builtin"}, {"id", experimentBox_->currentText().toStdString()}}}};
        case kRamp:
            return {{"id", "ramp"},
                    {"reference",
                     {{"type", "ramp"},
                      {"start_m", rampStart_->value() / 1e3},
                      {"end_m", rampEnd_->value() / 1e3},
                      {"speed_m_s", rampSpeed_->value() / 1e3},
                      {"hold_s", rampHold_->value()},
                      {"returning", rampReturn_->isChecked()}}}};
        case kSteps: {
            nlohmann::json moves = nlohmann::json::array();
            const QStringList parts = stepsMoves_->text().split(';', Qt::SkipEmptyParts);
            int i = 0;
            for (const QString& part : parts) {
                const QStringList f = part.simplified().split(' ');
                bool ok0 = false, ok1 = false, ok2 = false;
                const double t0 = f.value(0).toDouble(&ok0), d = f.value(1).toDouble(&ok1), x = f.value(2).toDouble(&ok2);
                if (f.size() != 3 || !ok0 || !ok1 || !ok2) {
                    throw session::SetupError("step list: move " + std::to_string(i + 1) + " '" + part.trimmed().toStdString() +
                                     "' must be 'start_s duration_s target_mm'");
                }
                moves.push_back({t0, d, x / 1e3});
                ++i;
            }
            if (moves.empty()) throw session::SetupError("step list: at least one move 'start_s duration_s target_mm' is required");
            return {{"id", "steps"}, {"reference", {{"type", "steps"}, {"start_m", stepsStart_->value() / 1e3}, {"moves", moves}}}};
        }
        case kCsv:
            if (csvPath_->text().trimmed().isEmpty()) throw session::SetupError("CSV reference: choose a file (time s, position m)");
            return {{"reference", {{"type", "csv"}, {"file", csvPath_->text().trimmed().toStdString()}}}};
    }
    return {};
}

std::string SetupPanel::controller() const { return controllerBox_->currentData().toString().toStdString(); }

std::vector<model::SupplyKind> SetupPanel::supplies() const {
    std::vector<model::SupplyKind> out;
    for (int s = 0; s < 3; ++s) {
        if (supplyBoxes_[s]->isChecked()) out.push_back(static_cast<model::SupplyKind>(s));
    }
    return out;
}

std::vector<model::SupplyKind> SetupPanel::chosenSupplies() const {
    if (!hardware_) return supplies();
    std::vector<model::SupplyKind> out;
    for (int s = 0; s < 3; ++s) {
        if (simTicks_[s]) out.push_back(static_cast<model::SupplyKind>(s));
    }
    return out;
}

std::string SetupPanel::profile() const { return profileBox_->currentData(kProfileName).toString().toStdString(); }

double SetupPanel::speed() const { return speedBox_->currentData().toDouble(); }

void SetupPanel::setCsvFile(const QString& path) {
    filling_ = true;
    experimentBox_->setCurrentIndex(experimentBox_->findData(kCsv));
    custom_->setCurrentIndex(kCsv);
    csvPath_->setText(path);
    filling_ = false;
    emit experimentChanged();
}

void SetupPanel::selectSpec(const nlohmann::json& spec) {
    const auto& r = spec.value("reference", nlohmann::json::object());
    const std::string type = r.value("type", "");
    if (type == "builtin") {
        const int i = experimentBox_->findText(QString::fromStdString(r.value("id", "")));
        if (i >= 0) experimentBox_->setCurrentIndex(i);
    } else if (type == "ramp") {
        experimentBox_->setCurrentIndex(experimentBox_->findData(kRamp));
        rampStart_->setValue(r.value("start_m", 0.05) * 1e3);
        rampEnd_->setValue(r.value("end_m", 0.35) * 1e3);
        rampSpeed_->setValue(r.value("speed_m_s", 0.1) * 1e3);
        rampHold_->setValue(r.value("hold_s", 1.0));
        rampReturn_->setChecked(r.value("returning", true));
    } else if (type == "steps") {
        experimentBox_->setCurrentIndex(experimentBox_->findData(kSteps));
        stepsStart_->setValue(r.value("start_m", 0.05) * 1e3);
        QStringList parts;
        for (const auto& m : r.value("moves", nlohmann::json::array())) {
            parts << QString("%1 %2 %3").arg(m[0].get<double>()).arg(m[1].get<double>()).arg(m[2].get<double>() * 1e3);
        }
        stepsMoves_->setText(parts.join("; "));
    } else if (type == "csv") {
        experimentBox_->setCurrentIndex(experimentBox_->findData(kCsv));
        csvPath_->setText(QString::fromStdString(r.value("file", "")));
    }
    custom_->setCurrentIndex(experimentBox_->currentData().toInt());
}

void SetupPanel::apply(const session::Setup& s) {
    filling_ = true;
    selectSpec(s.experiment);
    controllerBox_->setCurrentIndex(std::max(0, controllerBox_->findData(QString::fromStdString(s.controller))));
    for (int k = 0; k < 3; ++k) {
        const bool want =
            std::find(s.supplies.begin(), s.supplies.end(), static_cast<model::SupplyKind>(k)) != s.supplies.end();
        if (hardware_) simTicks_[k] = want;  // shown again when back on the simulation
        else supplyBoxes_[k]->setChecked(want);
    }
    const int p = profileBox_->findData(QString::fromStdString(s.profile), kProfileName);
    if (p >= 0) profileBox_->setCurrentIndex(p);
    twinBox_->setChecked(s.twin);
    recordFailureBox_->setCurrentIndex(std::max(0, recordFailureBox_->findData(static_cast<int>(s.recordOnFailure))));
    filling_ = false;
    setSpeed(s.speed);
}

void SetupPanel::setRunning(bool running) {
    running_ = running;
    experimentBox_->setEnabled(!running);
    custom_->setEnabled(!running);
    controllerBox_->setEnabled(!running);
    for (int s = 0; s < 3; ++s) supplyBoxes_[s]->setEnabled(!running && !(hardware_ && s != 2));
    profileBox_->setEnabled(!running);
    offerRestore_->setEnabled(!running);  // structural values among them: restored between runs
    twinBox_->setEnabled(!running);  // the twin is built when a run starts
    recordFailureBox_->setEnabled(!running);
    // A rig runs in real time: the speed is the simulation's only.
    speedBox_->setEnabled(!hardware_);
    speedBox_->setToolTip(hardware_ ? tr("A rig runs in real time (1x); the speed applies to the simulation only")
                                    : tr("Simulated seconds per wall second"));
}

void SetupPanel::setHardware(bool hardware) {
    if (hardware == hardware_) return;
    filling_ = true;
    if (hardware) {
        for (int s = 0; s < 3; ++s) simTicks_[s] = supplyBoxes_[s]->isChecked();
    }
    hardware_ = hardware;
    for (int s = 0; s < 3; ++s) {
        const bool estimated = hardware && s != static_cast<int>(model::SupplyKind::LoadSensing);
        supplyBoxes_[s]->setChecked(hardware ? !estimated : simTicks_[s]);
        supplyBoxes_[s]->setText(estimated ? tr("≈ %1").arg(supplyTitle(s)) : supplyTitle(s));  // the note says why
        supplyBoxes_[s]->setToolTip(estimated ? tr("The rig drives the load-sensing supply only; this one is estimated "
                                                   "from its ps trace (paper-style), not run")
                                              : QString());
        QFont f = supplyBoxes_[s]->font();
        f.setItalic(estimated);
        supplyBoxes_[s]->setFont(f);
    }
    hardwareNote_->setVisible(hardware);
    recordFailureLabel_->setVisible(hardware);
    recordFailureBox_->setVisible(hardware);
    twinBox_->setChecked(hardware);  // the default of the backend; the user may change it
    filling_ = false;
    setRunning(running_);
    emit suppliesChanged();
}

}  // namespace ehss::ui
