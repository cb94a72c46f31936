#include "setting_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLayout>
#include <QSignalBlocker>
#include <QSlider>

#include "core/io/scenario.hpp"
#include "ui/panels/param_row.hpp"
#include "ui/panels/wheel_guard.hpp"

namespace mpcui {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kLabelWidth = 118;

bool autoDuration(const mpc::Setting& s) { return s.path == "duration"; }

// What "no value" stores: +infinity for a setting whose file may hold null (no limit, off); for an
// optional member that is left out of the file while not finite (a cylinder's bottom or top), the
// infinity a new item has there (a bottom: -infinity, down forever). NaN: the setting has none.
double noneValueOf(const mpc::Setting& s) {
  if (s.legal.infinityAllowed) return kInf;
  if (!s.optional) return std::numeric_limits<double>::quiet_NaN();
  mpc::Scenario blank;
  if (s.list == mpc::SettingList::Obstacles) blank.obstacles.emplace_back();
  else if (s.list != mpc::SettingList::None) return kInf;
  const double v = s.get(blank, 0);
  return std::isinf(v) ? v : kInf;
}

QString tip(const mpc::Setting& s) {
  QString t = QString::fromStdString(s.help);
  t += QStringLiteral("\n%1 · ").arg(QString::fromStdString(s.path));
  t += s.apply == mpc::SettingApply::Live ? SettingField::tr("applies at the next control period")
                                          : SettingField::tr("changing it restarts the run (Apply and restart)");
  return t;
}

}  // namespace

QString settingLabel(const mpc::Setting& setting) { return QString::fromStdString(setting.label); }

// The legal range's ends as the field can show them: rounded inwards to `decimals` (an open end is
// replaced by the last value the field can show inside it), unbounded sides at +-kUnboundedField.
// A negative display factor (altitude = -z) swaps the ends.
double fieldLow(const mpc::Setting& s) {
  const double scale = std::pow(10.0, s.decimals);
  const double lo = (s.displayFactor > 0 ? s.legal.lowestLegal() : s.legal.highestLegal()) * s.displayFactor;
  if (!std::isfinite(lo) || lo < -SettingField::kUnboundedField) return -SettingField::kUnboundedField;
  double v = std::ceil(lo * scale - 1e-6) / scale;
  if (!s.legal.contains(v / s.displayFactor)) v = (std::round(v * scale) + 1.0) / scale;
  return v;
}

double fieldHigh(const mpc::Setting& s) {
  const double scale = std::pow(10.0, s.decimals);
  const double hi = (s.displayFactor > 0 ? s.legal.highestLegal() : s.legal.lowestLegal()) * s.displayFactor;
  if (!std::isfinite(hi) || hi > SettingField::kUnboundedField) return SettingField::kUnboundedField;
  double v = std::floor(hi * scale + 1e-6) / scale;
  if (!s.legal.contains(v / s.displayFactor)) v = (std::round(v * scale) - 1.0) / scale;
  return v;
}

const mpc::Setting& altitudeSetting(const mpc::Setting& z) {
  // Stable addresses: fields and table columns keep a pointer to their setting.
  static std::map<std::string, mpc::Setting> variants;
  auto [it, fresh] = variants.try_emplace(z.path, z);
  if (fresh) {
    mpc::Setting& a = it->second;
    a.label = "Altitude";
    a.displayFactor = -z.displayFactor;
    a.displayUnit = z.displayUnit.empty() ? z.unit : z.displayUnit;
    a.help = "Height above the origin: altitude = \u2212z, the frame's z pointing down (north-east-down). " + z.help;
  }
  return it->second;
}

SettingField::SettingField(const mpc::Setting& setting, QWidget* parent) : QObject(parent), setting_(&setting) {
  if (setting.kind == mpc::SettingKind::Choice)
    buildChoice(parent);
  else
    buildNumber(parent);
}

void SettingField::buildNumber(QWidget* parent) {
  const mpc::Setting& s = *setting_;
  const bool autoValue = autoDuration(s);
  row_ = new ParamRow(settingLabel(s), QString::fromStdString(s.displayUnit), autoValue ? 0.0 : fieldLow(s), fieldHigh(s),
                      s.decimals, s.scale == mpc::SettingScale::Log ? ParamRow::Scale::Log : ParamRow::Scale::Linear,
                      tip(s), parent);
  row_->setObjectName(QString::fromStdString(s.path));
  const double sliderA = s.displayMin * s.displayFactor, sliderB = s.displayMax * s.displayFactor;
  row_->setSliderRange(std::min(sliderA, sliderB), std::max(sliderA, sliderB));
  row_->setDragGain(s.scale == mpc::SettingScale::Log ? s.sliderGain : s.sliderGain * std::abs(s.displayFactor));
  row_->label()->setFixedWidth(kLabelWidth);
  row_->label()->setWordWrap(true);
  // kAutoDuration: the field's lowest value reads "auto"; stepping down to it (or typing "auto" or
  // 0) chooses auto again.
  if (autoValue) row_->spinBox()->setSpecialValueText(tr("auto"));
  guardWheel(row_->slider());
  guardWheel(row_->spinBox());
  widget_ = row_;
  lastFinite_ = s.scale == mpc::SettingScale::Log && s.displayMin > 0 ? std::sqrt(s.displayMin * s.displayMax)
                                                                        : 0.5 * (s.displayMin + s.displayMax);
  noneValue_ = noneValueOf(s);
  // An end given where there was none starts at the display range's low end (a bottom at the
  // ground, 0 m), not halfway up it (50 m, likely above the top).
  if (!s.legal.infinityAllowed && !std::isnan(noneValue_)) lastFinite_ = s.displayMin;
  row_->setValue(lastFinite_ * s.displayFactor);
  lastFinite_ = row_->value() / s.displayFactor;  // what the field shows, at its decimals
  connect(row_, &ParamRow::refused, this, &SettingField::refused);
  connect(row_->slider(), &QSlider::sliderPressed, this, &SettingField::gestureBegan);
  connect(row_->slider(), &QSlider::sliderReleased, this, &SettingField::gestureEnded);
  connect(row_, &ParamRow::valueEdited, this, [this](double shown) {
    if (infinite_ && infinite_->isChecked()) return;
    lastFinite_ = shown / setting_->displayFactor;
    emit edited(lastFinite_);
  });
  if (std::isnan(noneValue_)) return;
  // Null is "no limit" for an unbounded setting; for a bounded one (a probability) it is "off"; an
  // optional member's absence is "none".
  const bool absent = !s.legal.infinityAllowed;
  const bool off = !absent && std::isfinite(s.legal.max);
  infinite_ = new QCheckBox(absent ? tr("none") : off ? tr("off") : QString::fromUtf8("\xE2\x88\x9E"), row_);  // ∞
  infinite_->setObjectName(QString::fromStdString(s.path) + QStringLiteral(".infinite"));
  infinite_->setToolTip(absent ? tr("None (left out of the file): %1").arg(QString::fromStdString(s.help))
                        : off  ? tr("Off (null in the file)")
                               : tr("No limit (null in the file)"));
  row_->layout()->addWidget(infinite_);
  connect(infinite_, &QCheckBox::toggled, this, [this](bool unlimited) {
    row_->slider()->setEnabled(!unlimited);
    row_->spinBox()->setEnabled(!unlimited);
    emit edited(unlimited ? noneValue_ : lastFinite_);
  });
}

void SettingField::buildChoice(QWidget* parent) {
  const mpc::Setting& s = *setting_;
  widget_ = new QWidget(parent);
  auto* layout = new QHBoxLayout(widget_);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(6);
  auto* label = new QLabel(settingLabel(s), widget_);
  label->setTextFormat(Qt::PlainText);
  label->setFixedWidth(kLabelWidth);
  label->setWordWrap(true);
  combo_ = new QComboBox(widget_);
  combo_->setObjectName(QString::fromStdString(s.path));
  for (std::size_t k = 0; k < s.choices.size(); ++k)
    combo_->addItem(QString::fromStdString(s.choices[k]), static_cast<int>(k));
  guardWheel(combo_);
  for (QWidget* w : {static_cast<QWidget*>(label), static_cast<QWidget*>(combo_)}) w->setToolTip(tip(s));
  layout->addWidget(label);
  layout->addWidget(combo_, 1);
  connect(combo_, &QComboBox::currentIndexChanged, this,
          [this](int) { emit edited(static_cast<double>(combo_->currentData().toInt())); });
}

double SettingField::value() const {
  if (combo_) return combo_->currentData().toInt();
  if (infinite_ && infinite_->isChecked()) return noneValue_;
  return row_->value() / setting_->displayFactor;
}

void SettingField::setValue(double stored) {
  if (combo_) {
    const QSignalBlocker block(combo_);
    combo_->setCurrentIndex(combo_->findData(static_cast<int>(std::lround(stored))));
    return;
  }
  // Any infinity is "none" here: -infinity too (a bottom), which the row would otherwise pin to its
  // range's end and show as -1000000.0 m.
  const bool unlimited = infinite_ ? std::isinf(stored) : stored == kInf;
  if (infinite_) {
    const QSignalBlocker block(infinite_);
    infinite_->setChecked(unlimited);
    row_->slider()->setEnabled(!unlimited);
    row_->spinBox()->setEnabled(!unlimited);
  }
  if (unlimited) return;  // the row keeps the finite value that unticking restores
  lastFinite_ = stored;
  row_->setValue(stored * setting_->displayFactor);
}

void SettingField::setPending(bool pending) {
  QWidget* label = row_ ? static_cast<QWidget*>(row_->label()) : widget_;
  QFont f = label->font();
  f.setItalic(pending);
  label->setFont(f);
}

}  // namespace mpcui
