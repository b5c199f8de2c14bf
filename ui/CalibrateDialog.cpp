// CalibrateDialog: the layout, the buttons and the worker's stop. The inputs and the start of
// the fit are CalibrateInputs.cpp; the outcome side (progress, results, overlay, apply) is
// CalibrateResults.cpp.
#include "CalibrateDialog.h"

#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <functional>

#include "CalibrateFormat.h"
#include "LoopBridge.h"
#include "MainWindow.h"
#include "plot/Plot.h"

namespace ehss::ui {

namespace {
// The parameters a rig calibration usually needs: what the engineers fit first.
const std::vector<std::string>& typicalKeys() {
    static const std::vector<std::string> keys{"plant.bulk_modulus",     "valve.flow_gain",  "plant.coulomb_friction",
                                               "plant.viscous_damping",  "plant.leakage_internal",
                                               "plant.load_force",       "supply.tau_pump"};
    return keys;
}

constexpr int kPollMs = 40;  // 25 Hz: the charts redraw once per batch of evaluations
// Lines the summary and the warnings show each before they scroll.
constexpr int kReportLines = 4;
}  // namespace

CalibrateDialog::CalibrateDialog(MainWindow* window) : QDialog(window), window_(window) {
    setObjectName("calibrateDialog");
    setWindowTitle(tr("Calibrate the model to recordings"));
    setSizeGripEnabled(true);

    auto* splitter = new QSplitter(Qt::Horizontal);
    splitter->setObjectName("calibrateSplitter");
    splitter->setChildrenCollapsible(false);
    splitter->addWidget(buildInputs());
    splitter->addWidget(buildOutputs());
    splitter->setStretchFactor(0, 0);
    splitter->setStretchFactor(1, 1);
    // The results need the width (seven columns beside each other); the inputs' numbers do not.
    splitter->setSizes({465, 515});

    // Below this the content scrolls instead of squeezing tables and charts to nothing.
    auto* content = new QWidget;
    auto* contentLayout = new QVBoxLayout(content);
    contentLayout->setContentsMargins(0, 0, 0, 0);
    contentLayout->addWidget(splitter);
    content->setMinimumSize(960, 600);
    auto* scroll = new QScrollArea;
    scroll->setObjectName("calibrateScroll");
    scroll->setWidget(content);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);

    start_ = new QPushButton(tr("&Start"));
    start_->setObjectName("calibrateStart");
    start_->setDefault(true);
    cancel_ = new QPushButton(tr("Ca&ncel fit"));
    cancel_->setObjectName("calibrateCancel");
    cancel_->setToolTip(tr("Stop the fit at the next evaluation; its best point so far is kept"));
    apply_ = new QPushButton(tr("&Apply to model"));
    apply_->setObjectName("calibrateApply");
    apply_->setToolTip(tr("Set the fitted values in the window's parameters (saved with File > Save setup)"));
    save_ = new QPushButton(tr("Sa&ve fitted values…"));
    save_->setObjectName("calibrateSave");
    save_->setToolTip(tr("Write the values Apply would set as a parameter file (File > Load parameters, "
                         "ehss-cli run --params, the virtual rig)"));
    auto* close = new QPushButton(tr("Close"));
    close->setObjectName("calibrateClose");
    connect(start_, &QPushButton::clicked, this, [this] { start(); });
    connect(cancel_, &QPushButton::clicked, this, &CalibrateDialog::cancel);
    connect(apply_, &QPushButton::clicked, this, [this] { applyToModel(); });
    connect(save_, &QPushButton::clicked, this, [this] {
        window_->askForFile(QStringLiteral("parameters"), tr("Save fitted values"), QStringLiteral("fitted.json"),
                            tr("Parameter files (*.json);;All files (*)"), true,
                            [this](const QString& f) { saveFittedValues(f); });
    });
    connect(close, &QPushButton::clicked, this, &QDialog::close);
    status_ = new QLabel;
    status_->setObjectName("calibrateStatus");
    status_->setWordWrap(true);
    status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(status_, 1);
    buttons->addWidget(start_);
    buttons->addWidget(cancel_);
    buttons->addWidget(apply_);
    buttons->addWidget(save_);
    buttons->addWidget(close);

    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(6, 6, 6, 6);
    layout->addWidget(scroll, 1);
    layout->addLayout(buttons);

    poll_ = new QTimer(this);
    poll_->setInterval(kPollMs);
    connect(poll_, &QTimer::timeout, this, &CalibrateDialog::poll);

    // "Add shown run" follows the window: a run that ends or starts changes what it can add.
    connect(window_, &MainWindow::runStateChanged, this, &CalibrateDialog::updateButtons);
    setStatus(tr("Add recordings, tick the parameters to fit, then Start."));
    updateButtons();
    resize(1000, 680);
}

CalibrateDialog::~CalibrateDialog() {
    abandon_ = true;
    stopWorker();
}

void CalibrateDialog::stopWorker() {
    stop_ = true;
    if (worker_.joinable()) worker_.join();
}

void CalibrateDialog::closeEvent(QCloseEvent* e) {
    // A hidden dialog's fit would go on unseen: closing cancels it (not waiting for it; the
    // timer takes its end, shown when the dialog is opened again).
    if (isRunning()) cancel();
    QDialog::closeEvent(e);
}

QWidget* CalibrateDialog::buildInputs() {
    auto* files = new QGroupBox(tr("Recordings"));
    recordings_ = new QTableWidget(0, kRecCount);
    recordings_->setObjectName("calibrateRecordings");
    recordings_->setHorizontalHeaderLabels({tr("File"), tr("Duration"), tr("Supply"), tr("Trips, holds")});
    recordings_->horizontalHeaderItem(kRecEvents)->setToolTip(
        tr("Trips (left out of the fit), holds and ticks without rows (kept) in the recording"));
    recordings_->verticalHeader()->hide();
    recordings_->verticalHeader()->setDefaultSectionSize(fontMetrics().height() + 8);
    recordings_->setWordWrap(false);
    recordings_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    recordings_->setSelectionBehavior(QAbstractItemView::SelectRows);
    recordings_->setSelectionMode(QAbstractItemView::ExtendedSelection);
    recordings_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    recordings_->horizontalHeader()->setSectionResizeMode(kRecFile, QHeaderView::Stretch);
    recordings_->horizontalHeader()->setTextElideMode(Qt::ElideMiddle);
    recordings_->setTextElideMode(Qt::ElideMiddle);  // a long file name keeps its start and its end
    recordings_->setMinimumHeight(60);
    recordings_->setMaximumHeight(110);  // the parameter table needs the height more
    addFile_ = new QPushButton(tr("Add…"));
    addFile_->setObjectName("calibrateAddFile");
    addRun_ = new QPushButton(tr("Add shown run"));
    addRun_->setObjectName("calibrateAddRun");
    addRun_->setToolTip(tr("Fit the run the window shows (exported to a temporary file)"));
    remove_ = new QPushButton(tr("Remove"));
    remove_->setObjectName("calibrateRemove");
    connect(addFile_, &QPushButton::clicked, this, [this] {
        auto* d = window_->askForFile(QStringLiteral("calibrate"), tr("Add recordings"), {},
                                      tr("Recordings (*.mat *.csv);;All files (*)"), false, [this](const QString& f) {
                                          addRecording(f);
                                      });
        d->setFileMode(QFileDialog::ExistingFiles);
        // Where the rig runs are recorded (File > Open recordings folder).
        const QString folder = window_->recordingsFolder();
        if (QDir().mkpath(folder)) d->setDirectory(folder);
        // QFileDialog emits fileSelected (done() above) only for a single file.
        connect(d, &QFileDialog::filesSelected, this, [this](const QStringList& list) {
            if (list.size() > 1) {
                for (const QString& f : list) addRecording(f);
            }
        });
    });
    connect(addRun_, &QPushButton::clicked, this, [this] { addShownRun(); });
    connect(remove_, &QPushButton::clicked, this, [this] {
        QList<int> rows;
        for (const QModelIndex& i : recordings_->selectionModel()->selectedRows()) rows << i.row();
        std::sort(rows.begin(), rows.end(), std::greater<>());
        for (int r : rows) recordings_->removeRow(r);
        updateButtons();
    });
    connect(recordings_, &QTableWidget::itemSelectionChanged, this, &CalibrateDialog::updateButtons);
    auto* fileButtons = new QHBoxLayout;
    fileButtons->addWidget(addFile_);
    fileButtons->addWidget(addRun_);
    fileButtons->addWidget(remove_);
    fileButtons->addStretch(1);
    auto* filesLayout = new QVBoxLayout(files);
    filesLayout->addWidget(recordings_);
    filesLayout->addLayout(fileButtons);

    auto* fitted = new QGroupBox(tr("Parameters to fit"));
    params_ = new QTableWidget(0, kColCount);
    params_->setObjectName("calibrateParameters");
    // The tick column's header is a mark, not a word: a translated one would widen it.
    params_->setHorizontalHeaderLabels({QStringLiteral("✓"), tr("Parameter"), tr("Unit"), tr("Nominal"), tr("Low"), tr("High")});
    params_->horizontalHeaderItem(kColFit)->setToolTip(tr("Fit this parameter"));
    params_->verticalHeader()->hide();
    params_->verticalHeader()->setDefaultSectionSize(fontMetrics().height() + 8);
    params_->setWordWrap(false);
    params_->setSelectionMode(QAbstractItemView::SingleSelection);
    // The key and unit as wide as their text; the numbers share the rest.
    params_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    for (int c : {kColNominal, kColLo, kColHi}) params_->horizontalHeader()->setSectionResizeMode(c, QHeaderView::Stretch);
    params_->horizontalHeader()->setMinimumSectionSize(24);
    params_->setMinimumHeight(150);
    connect(params_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
        if (filling_) return;
        if (item->column() == kColLo || item->column() == kColHi) validateRow(item->row());
        if (item->column() == kColFit) updateButtons();
    });
    for (const auto& key : typicalKeys()) addParameterRow(key, false);
    // Every other parameter that can be fitted (a number with a range, not a switch).
    moreKeys_ = new QComboBox;
    moreKeys_->setObjectName("calibrateMoreKeys");
    for (const auto& s : model::ParameterRegistry::instance().specs()) {
        if (parameterRow(s.key) >= 0 || s.integer || !s.choices.empty()) continue;
        try {
            (void)calibrate::parseFitParameter(s.key, window_->parameters());
        } catch (const std::exception&) {
            continue;
        }
        const ParameterLook look = parameterLook(s.key);
        moreKeys_->addItem(QStringLiteral("%1 (%2)").arg(look.label, QString::fromStdString(s.key)),
                           QString::fromStdString(s.key));
        moreKeys_->setItemData(moreKeys_->count() - 1, look.details(), Qt::ToolTipRole);
    }
    auto* addKey = new QPushButton(tr("Add parameter"));
    addKey->setObjectName("calibrateAddParameter");
    connect(addKey, &QPushButton::clicked, this, [this] {
        if (moreKeys_->count() > 0) setParameterChecked(moreKeys_->currentData().toString().toStdString(), true);
    });
    auto* more = new QHBoxLayout;
    more->addWidget(moreKeys_, 1);
    more->addWidget(addKey);
    auto* fittedLayout = new QVBoxLayout(fitted);
    fittedLayout->addWidget(params_, 1);
    fittedLayout->addLayout(more);

    auto* options = new QGroupBox(tr("Fit"));
    method_ = new QComboBox;
    method_->setObjectName("calibrateMethod");
    method_->addItem(tr("local (BOBYQA from the nominal values)"), static_cast<int>(calibrate::FitMethod::Local));
    method_->addItem(tr("global (CRS2 over the bounds, then BOBYQA)"), static_cast<int>(calibrate::FitMethod::Global));
    window_s_ = new QDoubleSpinBox;
    window_s_->setObjectName("calibrateWindow");
    window_s_->setRange(0.05, 10.0);
    window_s_->setDecimals(2);
    window_s_->setSingleStep(0.1);
    window_s_->setSuffix(tr(" s"));
    window_s_->setValue(calibrate::FitOptions{}.window_s);
    window_s_->setToolTip(tr("Each window starts from the measured state, so drift cannot build up for longer"));
    maxEval_ = new QSpinBox;
    maxEval_->setObjectName("calibrateMaxEvaluations");
    maxEval_->setRange(0, 100000);
    maxEval_->setSpecialValueText(tr("automatic"));
    maxEval_->setToolTip(tr("Automatic: 100 per parameter + 100 (local), 400 more per parameter (global)"));
    auto* signalRow = new QHBoxLayout;
    const calibrate::FitOptions defaults;
    for (std::size_t i = 0; i < calibrate::kFitSignalCount; ++i) {
        const auto s = static_cast<calibrate::FitSignal>(i);
        auto* box = new QCheckBox(QString::fromUtf8(calibrate::fitSignalName(s).data(),
                                                    static_cast<qsizetype>(calibrate::fitSignalName(s).size())));
        box->setObjectName(QStringLiteral("calibrateSignal_%1").arg(box->text()));
        box->setChecked(std::find(defaults.compared.begin(), defaults.compared.end(), s) != defaults.compared.end());
        signalBoxes_[i] = box;
        signalRow->addWidget(box);
    }
    signalRow->addStretch(1);
    auto* form = new QFormLayout(options);
    form->addRow(tr("Method"), method_);
    form->addRow(tr("Window"), window_s_);
    form->addRow(tr("Evaluations"), maxEval_);
    form->addRow(tr("Compared"), signalRow);

    auto* column = new QWidget;
    auto* layout = new QVBoxLayout(column);
    layout->setContentsMargins(0, 0, 4, 0);
    layout->addWidget(files);
    layout->addWidget(fitted, 1);
    layout->addWidget(options);
    column->setMinimumWidth(430);
    return column;
}

QWidget* CalibrateDialog::buildOutputs() {
    progress_ = new QProgressBar;
    progress_->setObjectName("calibrateProgress");
    progress_->setRange(0, 1);
    progress_->setValue(0);
    progress_->setFormat(tr("no fit yet"));

    costPlot_ = makePlot(this);
    costPlot_->setTitle(tr("Best cost per evaluation"));
    costPlot_->setAxisTitles(tr("evaluation"), tr("log10"));  // the rotated title must fit a short plot
    TraceStyle cost{tr("best cost"), QColor(0x1f, 0x77, 0xb4), Qt::SolidLine, 1.6};
    cost.inLegend = false;  // one trace: the title says what it is
    costTrace_ = costPlot_->addTrace(cost);
    costPlot_->setYAutoscale(true);

    summary_ = new BoundedText(kReportLines);
    summary_->setObjectName("calibrateSummary");
    warnings_ = new BoundedText(kReportLines);
    warnings_->setObjectName("calibrateWarnings");
    warnings_->setTextColour(QColor(0xa0, 0x40, 0x00));
    warnings_->hide();
    results_ = new QTableWidget(0, kResCount);
    results_->setObjectName("calibrateResults");
    results_->setHorizontalHeaderLabels(
        {tr("Parameter"), tr("Unit"), tr("Old value"), tr("Fitted"), tr("95 % interval"), tr("Identifiable")});
    results_->verticalHeader()->hide();
    results_->verticalHeader()->setDefaultSectionSize(fontMetrics().height() + 8);
    results_->setWordWrap(false);
    results_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    // Every column as wide as its text; the parameter's label takes what is left.
    results_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    results_->horizontalHeader()->setSectionResizeMode(kResParameter, QHeaderView::Stretch);
    results_->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
    results_->setMinimumHeight(70);

    channel_ = new QComboBox;
    channel_->setObjectName("calibrateChannel");
    for (auto s : {calibrate::FitSignal::Position, calibrate::FitSignal::P1, calibrate::FitSignal::P2,
                   calibrate::FitSignal::Ps}) {
        channel_->addItem(signalTitle(s), static_cast<int>(s));
    }
    connect(channel_, &QComboBox::currentIndexChanged, this, [this] { drawOverlay(); });
    overlayPlot_ = makePlot(this);
    overlayPlot_->setTitle(tr("Measured and model, first recording's first lane"));
    overlayTraces_[0] = overlayPlot_->addTrace({tr("measured"), QColor(0x33, 0x33, 0x33), Qt::SolidLine, 1.4});
    overlayTraces_[1] = overlayPlot_->addTrace({tr("model before"), QColor(0xe6, 0x7e, 0x22), Qt::DashLine, 1.4});
    overlayTraces_[2] = overlayPlot_->addTrace({tr("model fitted"), QColor(0x1f, 0x77, 0xb4), Qt::SolidLine, 1.6});
    overlayPlot_->setYAutoscale(true);
    auto* channelRow = new QHBoxLayout;
    channelRow->addWidget(new QLabel(tr("Signal")));
    channelRow->addWidget(channel_);
    channelRow->addStretch(1);

    auto* resultBox = new QWidget;
    auto* resultLayout = new QVBoxLayout(resultBox);
    resultLayout->setContentsMargins(0, 0, 0, 0);
    resultLayout->addWidget(summary_);
    resultLayout->addWidget(warnings_);
    resultLayout->addWidget(results_, 1);
    applyAll_ = new QCheckBox(tr("Apply and save the non-identifiable values too"));
    applyAll_->setObjectName("calibrateApplyAll");
    applyAll_->setToolTip(tr("The data do not determine them: by default Apply and Save keep them out"));
    resultLayout->addWidget(applyAll_);
    connect(applyAll_, &QCheckBox::toggled, this, [this] {
        applied_ = false;  // the choice changed: the result may be applied again
        updateButtons();
    });
    auto* overlayBox = new QWidget;
    auto* overlayLayout = new QVBoxLayout(overlayBox);
    overlayLayout->setContentsMargins(0, 4, 0, 0);
    overlayLayout->addLayout(channelRow);
    overlayLayout->addWidget(overlayPlot_->widget(), 1);

    // The charts share one place (the cost while fitting, the overlay once done), so the
    // results have the height for every fitted parameter.
    plots_ = new QTabWidget;
    plots_->setObjectName("calibratePlots");
    plots_->addTab(costPlot_->widget(), tr("Cost"));
    plots_->addTab(overlayBox, tr("Measured and model"));
    plots_->setMinimumHeight(200);

    auto* split = new QSplitter(Qt::Vertical);
    split->setChildrenCollapsible(false);
    split->addWidget(plots_);
    split->addWidget(resultBox);
    split->setStretchFactor(0, 1);
    split->setStretchFactor(1, 0);

    auto* column = new QWidget;
    auto* layout = new QVBoxLayout(column);
    layout->setContentsMargins(4, 0, 0, 0);
    layout->addWidget(progress_);
    layout->addWidget(split, 1);
    column->setMinimumWidth(505);
    return column;
}

QString CalibrateDialog::statusText() const { return status_->text(); }

QString CalibrateDialog::warningText() const { return warnings_->toPlainText(); }

void CalibrateDialog::setStatus(const QString& text, bool error) {
    status_->setText(text);
    status_->setStyleSheet(error ? QStringLiteral("color: #c0392b;") : QString());
}

void CalibrateDialog::updateButtons() {
    const bool running = isRunning();
    start_->setEnabled(!running);
    cancel_->setEnabled(running && !stop_);
    apply_->setEnabled(!running && result_.has_value() && !applied_);
    save_->setEnabled(!running && result_.has_value());
    addFile_->setEnabled(!running);
    remove_->setEnabled(!running && !recordings_->selectedItems().isEmpty());
    const session::RunRecord* shown = window_->shownRun();
    addRun_->setEnabled(!running && shown && shown->hasSamples());
    params_->setEnabled(!running);
    for (QWidget* w : {static_cast<QWidget*>(method_), static_cast<QWidget*>(window_s_), static_cast<QWidget*>(maxEval_),
                       static_cast<QWidget*>(moreKeys_)}) {
        w->setEnabled(!running);
    }
}

}  // namespace ehss::ui
