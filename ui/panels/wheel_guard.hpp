#pragma once
// Keeps the mouse wheel for scrolling: a slider, spin box or combo box that does not have the
// keyboard focus lets a wheel event pass to its parents (the panel's scroll area) instead of
// changing its value. Once the operator clicks or tabs into one, the wheel adjusts it as usual.
// Install it with guardWheel(), which also gives the widget Qt::StrongFocus, so that the wheel
// never takes the focus by itself (Qt::WheelFocus would).
#include <QObject>

class QWidget;

namespace mpcui {

class WheelGuard : public QObject {
  Q_OBJECT

 public:
  explicit WheelGuard(QObject* parent = nullptr) : QObject(parent) {}

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
};

// One guard per application; `widget` keeps its value under the wheel unless it has the focus.
void guardWheel(QWidget* widget);

}  // namespace mpcui
