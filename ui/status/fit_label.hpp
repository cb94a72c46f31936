#pragma once
// The status bar's fields and the rule that makes them fit.
//
// FitLabel: a label that shows as much of its text as its width allows, elided with "…", the whole
// text in its tooltip (above the field's meaning). Its size hint is the whole text.
//
// StatusFit: every width change of the bar, every field's text change and every message hands out
// the bar's width in priority order: fields raising an alarm (a collision, NOT ARRIVED, a failed
// solve), then the message (at most half the bar), then the fields in the order given (clearance,
// time, mission, pointer, ...). A field that gets less than its whole text is elided, one that
// would get less than a few characters is hidden until there is room again. Nothing is ever cut.
#include <QLabel>
#include <QList>
#include <QObject>
#include <QPointer>
#include <QString>

class QStatusBar;
class QTimer;

namespace mpcui {

class FitLabel : public QLabel {
  Q_OBJECT

 public:
  // `meaning`: the tooltip's explanation, after the whole text.
  explicit FitLabel(const QString& meaning, QWidget* parent = nullptr);

  void setFullText(const QString& text);
  void setMeaning(const QString& meaning);
  const QString& fullText() const { return full_; }
  // The operator must look (a collision, not arrived, a failed solve): fitted first.
  void setAlarm(bool alarm);
  bool alarm() const { return alarm_; }
  // Whether the shown text is the whole text.
  bool whole() const { return text() == full_; }
  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;

 signals:
  void fullTextChanged();

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  void elide();
  int margins() const;  // the frame's and the style sheet's padding

  QString full_, meaning_;
  bool alarm_ = false;
};

class StatusFit : public QObject {
  Q_OBJECT

 public:
  explicit StatusFit(QStatusBar* bar);

  // Fields in priority order after the alarms (the first one added is fitted first).
  void add(FitLabel* label);
  // A message, elided to its share of the bar (the whole text in the bar's tooltip).
  void showMessage(const QString& text, int timeoutMs);
  // Hands the width out again.
  void refit();
  static StatusFit* of(QStatusBar* bar);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  QStatusBar* bar_;
  QList<QPointer<FitLabel>> fields_;
  QString message_;  // the whole current message
  QTimer* expiry_ = nullptr;
  bool showing_ = false;
  bool pending_ = false;
};

}  // namespace mpcui
