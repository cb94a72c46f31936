#pragma once
// The permanent labels of the status bar (time, both solves, contraction, clearance, rate) and how
// a badge of StatusText is drawn on them.
#include <QObject>

#include "ui/status/status_text.hpp"

class QStatusBar;

namespace mpcui {

class FitLabel;

class StatusLabels : public QObject {
  Q_OBJECT

 public:
  // Adds the labels to `bar`, idle (dashes).
  explicit StatusLabels(QStatusBar* bar);

  void show(const StatusBadges& badges);
  void showRate(const QString& text);

 private:
  FitLabel* add(QStatusBar* bar, const char* name, const QString& tip);

  FitLabel* time_ = nullptr;
  FitLabel* position_ = nullptr;
  FitLabel* attitude_ = nullptr;
  FitLabel* contraction_ = nullptr;
  FitLabel* clearance_ = nullptr;
  FitLabel* rate_ = nullptr;
};

}  // namespace mpcui
