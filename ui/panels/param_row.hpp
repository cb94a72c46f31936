#pragma once
// A labelled setting: slider + numeric field + unit, kept in sync. Weights span decades, so
// their sliders are logarithmic; the field shows the value at the row's decimals and accepts
// anything in its range (the setting's legal range, see SettingField).
//
// The slider's handle follows a drag at the row's drag gain, not at the groove's scale: a drag of
// 100 px multiplies a Log value by the gain (adds it to a Linear one), Shift or Ctrl held makes it
// ten times finer, and a click without a move changes nothing. A short groove over four decades
// would otherwise turn a 25 px twitch into a factor 7. The field takes exact values.
#include <QString>
#include <QWidget>

class QSlider;
class QDoubleSpinBox;
class QLabel;

namespace mpcui {

class RangeSpinBox;

class ParamRow : public QWidget {
  Q_OBJECT

 public:
  enum class Scale { Linear, Log };
  ParamRow(const QString& label, const QString& unit, double minimum, double maximum, int decimals, Scale scale,
           const QString& toolTip, QWidget* parent = nullptr);

  double value() const;
  // Sets the shown value without emitting valueEdited.
  void setValue(double value);
  QSlider* slider() const { return slider_; }
  QDoubleSpinBox* spinBox() const;
  QLabel* label() const { return label_; }
  // The slider covers [minimum, maximum] (the display range) while the field accepts the whole
  // legal range given to the constructor; a value outside it pins the slider to its end.
  void setSliderRange(double minimum, double maximum);
  // Per 100 px of drag: a factor (> 1) for Log, displayed units for Linear (Setting::sliderGain).
  void setDragGain(double gain) { dragGain_ = gain; }
  double dragGain() const { return dragGain_; }

 signals:
  // The operator changed the value (slider or field); not emitted by setValue().
  void valueEdited(double value);
  // A typed value outside the range was refused (the message names the field); nothing changed.
  void refused(const QString& message);

 private:
  int sliderPosition(double value) const;
  double sliderValue(int position) const;
  // The slider was dragged by `dx` px since the last call (`fine`: a modifier is held).
  void dragBy(double dx, bool fine);

  QLabel* label_;
  QSlider* slider_;
  RangeSpinBox* spin_;
  double minimum_, maximum_;
  Scale scale_;
  double dragGain_ = 0.0;   // 0: the groove's own scale
  double dragValue_ = 0.0;  // the value a drag has reached, before the field rounds it
};

}  // namespace mpcui
