#include "range_spin_box.hpp"

#include <QLocale>
#include <QRegularExpression>
#include <QTimer>

namespace mpcui {

RangeSpinBox::RangeSpinBox(const QString& field, QWidget* parent) : QDoubleSpinBox(parent), field_(field) {}

QString RangeSpinBox::stripped(const QString& text) const {
  QString t = text;
  if (!prefix().isEmpty() && t.startsWith(prefix())) t.remove(0, prefix().size());
  if (!suffix().isEmpty() && t.endsWith(suffix())) t.chop(suffix().size());
  return t.trimmed();
}

QValidator::State RangeSpinBox::validate(QString& text, int& pos) const {
  const QValidator::State stock = QDoubleSpinBox::validate(text, pos);
  if (stock == QValidator::Acceptable) return stock;
  const QString t = stripped(text);
  // The special value's text ("auto", typed between the prefix and the suffix), or its start.
  if (!specialValueText().isEmpty() && specialValueText().startsWith(t, Qt::CaseInsensitive))
    return t.compare(specialValueText(), Qt::CaseInsensitive) == 0 ? QValidator::Acceptable : QValidator::Intermediate;
  bool ok = false;
  locale().toDouble(t, &ok);
  // A number outside the range, or the start of one ("-", "1e"): let it be typed, so that fixup()
  // can say what is wrong with it instead of the keystroke silently vanishing.
  static const QRegularExpression partial(QStringLiteral("^[+-]?[0-9]*([.,][0-9]*)?([eE][+-]?[0-9]*)?$"));
  if (ok || partial.match(t).hasMatch()) return QValidator::Intermediate;
  return stock;
}

double RangeSpinBox::valueFromText(const QString& text) const {
  if (!specialValueText().isEmpty() && stripped(text).compare(specialValueText(), Qt::CaseInsensitive) == 0)
    return minimum();
  return QDoubleSpinBox::valueFromText(text);
}

void RangeSpinBox::fixup(QString& input) const {
  QDoubleSpinBox::fixup(input);
  bool ok = false;
  const double v = locale().toDouble(stripped(input), &ok);
  if (!ok || (v >= minimum() && v <= maximum())) return;
  const QString unit = suffix().trimmed();
  // Plain digits: a legal range of +-1e6 m reads "1000000", and the typed value as typed.
  QLocale plain = locale();
  plain.setNumberOptions(plain.numberOptions() | QLocale::OmitGroupSeparator);
  const auto number = [&](double x) { return plain.toString(x, 'g', 10); };
  const auto show = [&](double x) { return unit.isEmpty() ? number(x) : number(x) + QLatin1Char(' ') + unit; };
  const QString message = tr("%1: must be between %2 and %3 (got %4); kept %5")
                              .arg(field_, number(minimum()), show(maximum()), number(v), show(value()));
  // Qt asks for a fixup more than once per Enter (the line edit, then the spin box): one message.
  if (reportPending_) return;
  reportPending_ = true;
  auto* self = const_cast<RangeSpinBox*>(this);
  QTimer::singleShot(0, self, [self, message] {
    self->reportPending_ = false;
    emit self->refused(message);
  });
}

}  // namespace mpcui
