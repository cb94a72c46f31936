#pragma once
// The widgets of one setting in the side panel, built from its description (core/io/settings.hpp):
// a number is a slider + field row (ParamRow), a choice a combo box, and a number whose file may
// hold null (infinity: no limit) gets a check box "∞" beside its row, an optional member (a
// cylinder's bottom: -infinity while absent) a check box "none". Values are in the stored
// units; the display factor (yaw: degrees) and the ranges come from the description:
//  - the field accepts the whole legal range, rounded inwards to the shown decimals (α < 1 at two
//    decimals: up to 0.99; Q >= 0: down to 0); an unbounded side stops at ±kUnboundedField;
//  - the slider spans the description's display range (a value outside pins it to its end);
//  - `duration` also takes 0, kAutoDuration, shown as "auto" (the field's lowest value).
//
// Names for tests and tools: the row (or combo box) has the setting's path as objectName, e.g.
// "position_mpc.k1", "position_mpc.Q[5]", "avoidance"; a list item's row has the template path
// ("obstacles[i].radius"); the check box is the path + ".infinite".
#include <QObject>
#include <QString>

#include "core/io/settings.hpp"

class QCheckBox;
class QComboBox;
class QWidget;

namespace mpcui {

class ParamRow;

class SettingField : public QObject {
  Q_OBJECT

 public:
  static constexpr double kUnboundedField = 1e9;  // in displayed units

  SettingField(const mpc::Setting& setting, QWidget* parent);

  const mpc::Setting& setting() const { return *setting_; }
  QWidget* widget() const { return widget_; }  // what the group lays out
  ParamRow* row() const { return row_; }       // Number settings, else nullptr
  QComboBox* combo() const { return combo_; }  // Choice settings, else nullptr
  QCheckBox* infinite() const { return infinite_; }

  // The shown value in stored units (the none value, +-infinity, when "∞" / "none" is ticked; a
  // choice's index).
  double value() const;
  // Shows `stored` without emitting edited().
  void setValue(double stored);
  // Marks the field as holding an edit not applied yet (restart settings).
  void setPending(bool pending);

 signals:
  // The operator changed the value; in stored units.
  void edited(double stored);
  // A typed value outside the field's range (the message names the field); nothing changed.
  void refused(const QString& message);
  // A slider drag begins / ends: its values are one undo step.
  void gestureBegan();
  void gestureEnded();

 private:
  void buildNumber(QWidget* parent);
  void buildChoice(QWidget* parent);

  const mpc::Setting* setting_;
  QWidget* widget_ = nullptr;
  ParamRow* row_ = nullptr;
  QComboBox* combo_ = nullptr;
  QCheckBox* infinite_ = nullptr;
  double lastFinite_ = 0.0;  // what unticking "∞" restores, stored units
  double noneValue_ = 0.0;   // what ticking it stores (+-infinity); NaN: no such box
};

// The panel's row text for a setting: the description's label (plain Unicode, e.g. "k₁").
QString settingLabel(const mpc::Setting& setting);
// The lowest and highest values a field of `setting` accepts, in displayed units (see above).
double fieldLow(const mpc::Setting& setting);
double fieldHigh(const mpc::Setting& setting);
// The altitude (-z, shown in the frame's z setting's place: "Altitude") of a z setting such as
// "obstacles[i].center[2]": the same path and stored value, shown with the opposite sign, so that
// an operator reads heights as heights (the frame's z points down). Lives as long as the program.
const mpc::Setting& altitudeSetting(const mpc::Setting& z);

}  // namespace mpcui
