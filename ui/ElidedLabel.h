#pragma once
// A one-line status label that never clips: the text is elided at the right to the width it
// gets, and the full text is always in the tooltip. The size hint is the full text, the
// minimum a few characters, so a status bar can shrink it without cutting it mid-glyph.
#include <QLabel>

namespace ehss::ui {

class ElidedLabel : public QLabel {
    Q_OBJECT
public:
    explicit ElidedLabel(QWidget* parent = nullptr);
    // Plain text; the tooltip gets the full text (plus details, if given).
    void setFullText(const QString& text, const QString& details = {});
    QString fullText() const { return full_; }
    // What is drawn at the current width.
    QString shownText() const;
    bool isElided() const { return shownText() != full_; }
    QSize minimumSizeHint() const override;
    QSize sizeHint() const override;

protected:
    void paintEvent(QPaintEvent* e) override;

private:
    QString full_;
};

}  // namespace ehss::ui
