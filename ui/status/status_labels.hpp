#pragma once
// The permanent labels of the status bar (time, both solves, contraction, clearance, rate) and how
// a badge of StatusText is drawn on them.
#include <QList>
#include <QObject>
#include <QPointer>

#include "ui/status/status_text.hpp"

class QLabel;
class QStatusBar;

namespace mpcui {

class StatusLabels : public QObject {
  Q_OBJECT

 public:
  // Adds the labels to `bar`, idle (dashes).
  explicit StatusLabels(QStatusBar* bar);

  void show(const StatusBadges& badges);
  void showRate(const QString& text);

 private:
  QLabel* add(QStatusBar* bar, const char* name, const QString& tip);
  void fitMessage(QStatusBar* bar, const QString& message);

  QLabel* time_ = nullptr;
  QLabel* position_ = nullptr;
  QLabel* attitude_ = nullptr;
  QLabel* contraction_ = nullptr;
  QLabel* clearance_ = nullptr;
  QLabel* rate_ = nullptr;
  QList<QPointer<QLabel>> yielded_;  // hidden for the message shown now
};

}  // namespace mpcui
