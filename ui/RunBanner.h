#pragma once
// The banner above the charts that an operator cannot miss: a safety trip (red: the cause, the
// time and the value as the supervisor words them, what the rig does now, and Re-arm), and
// the run phases that are not the experiment (blue: the approach to x_d(0); grey: a paused
// hardware run holding its position), and between them a warning the run goes on with (amber:
// its recording failed). A trip stays until it is re-armed or a new run starts; a warning until
// a new run starts.
#include <QFrame>

class QLabel;
class QPushButton;

namespace ehss::ui {

class RunBanner : public QFrame {
    Q_OBJECT
public:
    explicit RunBanner(QWidget* parent = nullptr);

    // cause: TripInfo::describe(); t_s: the experiment clock of the trip (NaN: none);
    // likelyCause: what the shadow twin diagnosed just before it, if anything.
    void showTrip(const QString& cause, double t_s, const QString& likelyCause = {});
    void clearTrip();
    // An informational phase line (approach, hold); empty text hides it. A trip takes
    // precedence while it lasts.
    void showPhase(const QString& text);
    // What the operator must know while the run goes on (text as the event words it, English
    // core text: translated here); empty text clears it. Over a phase, under a trip.
    void showWarning(const QString& text);
    bool warningShown() const { return !warning_.isEmpty(); }
    bool tripShown() const { return tripped_; }
    QString text() const;

signals:
    void rearmRequested();

private:
    void refresh();
    QLabel* title_ = nullptr;
    QLabel* detail_ = nullptr;
    QPushButton* rearm_ = nullptr;
    bool tripped_ = false;
    QString tripTitle_, tripDetail_, phase_, warning_;
};

}  // namespace ehss::ui
