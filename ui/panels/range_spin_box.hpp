#pragma once
// A QDoubleSpinBox that says why it refuses a number. The stock one swallows keystrokes that
// would leave its range (a '-' when the minimum is positive, a third digit when the maximum is 99)
// and clamps on Enter, so the operator never learns what was wrong. This one lets any number be
// typed and, on Enter or when the focus leaves, refuses one outside the range with a message
// naming the field, the range and the value, and keeps the value it had.
#include <QDoubleSpinBox>
#include <QString>

namespace mpcui {

class RangeSpinBox : public QDoubleSpinBox {
  Q_OBJECT

 public:
  // `field` names the value in messages ("Radius"), in plain text.
  explicit RangeSpinBox(const QString& field, QWidget* parent = nullptr);
  void setFieldName(const QString& field) { field_ = field; }
  const QString& fieldName() const { return field_; }

 signals:
  // Once per refused entry, e.g. "Radius: must be between 0.05 and 10 m (got -0.5); kept 0.5 m".
  void refused(const QString& message);

 protected:
  QValidator::State validate(QString& text, int& pos) const override;
  void fixup(QString& input) const override;
  // The special value text (e.g. "auto") typed with the suffix still reads as the minimum.
  double valueFromText(const QString& text) const override;

 private:
  QString stripped(const QString& text) const;

  QString field_;
  mutable bool reportPending_ = false;
};

}  // namespace mpcui
