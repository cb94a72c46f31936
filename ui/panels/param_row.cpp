#include "param_row.hpp"

#include <algorithm>
#include <cmath>

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>

#include "ui/panels/range_spin_box.hpp"

namespace mpcui {

namespace {
constexpr int kSteps = 1000;
}

ParamRow::ParamRow(const QString& label, const QString& unit, double minimum, double maximum, int decimals,
                   Scale scale, const QString& toolTip, QWidget* parent)
    : QWidget(parent), minimum_(minimum), maximum_(maximum), scale_(scale) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(6);
  label_ = new QLabel(label, this);
  label_->setMinimumWidth(92);
  label_->setTextFormat(Qt::PlainText);  // the description's labels are Unicode ("k₁")
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setRange(0, kSteps);
  slider_->setMinimumWidth(90);
  spin_ = new RangeSpinBox(label, this);
  connect(spin_, &RangeSpinBox::refused, this, &ParamRow::refused);
  // Decimals first: QDoubleSpinBox rounds its range to the current decimals (0.0001 at 2: 0).
  spin_->setDecimals(decimals);
  spin_->setRange(minimum, maximum);
  spin_->setSingleStep(std::pow(10.0, -std::min(decimals, 2)));
  spin_->setKeyboardTracking(false);  // apply typed numbers when complete, not digit by digit
  spin_->setAccelerated(true);
  // One width for every row (the legal range may be 1e9 wide; the sizeHint would follow it).
  spin_->setFixedWidth(spin_->fontMetrics().horizontalAdvance(QStringLiteral("-10000.000 kg m\u00B2")) + 28);
  if (!unit.isEmpty()) spin_->setSuffix(QStringLiteral(" ") + unit);
  layout->addWidget(label_);
  layout->addWidget(slider_, 1);
  layout->addWidget(spin_);
  for (QWidget* w : {static_cast<QWidget*>(label_), static_cast<QWidget*>(slider_), static_cast<QWidget*>(spin_)})
    w->setToolTip(toolTip);

  connect(slider_, &QSlider::valueChanged, this, [this](int position) {
    const double v = sliderValue(position);
    {
      const QSignalBlocker block(spin_);
      spin_->setValue(v);
    }
    emit valueEdited(spin_->value());
  });
  connect(spin_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
    {
      const QSignalBlocker block(slider_);
      slider_->setValue(sliderPosition(v));
    }
    emit valueEdited(v);
  });
}

void ParamRow::setSliderRange(double minimum, double maximum) {
  minimum_ = minimum;
  maximum_ = maximum;
  const QSignalBlocker block(slider_);
  slider_->setValue(sliderPosition(spin_->value()));
}

double ParamRow::value() const { return spin_->value(); }

QDoubleSpinBox* ParamRow::spinBox() const { return spin_; }

void ParamRow::setValue(double value) {
  const QSignalBlocker a(spin_), b(slider_);
  spin_->setValue(value);
  slider_->setValue(sliderPosition(spin_->value()));
}

int ParamRow::sliderPosition(double value) const {
  double f = 0.0;
  if (scale_ == Scale::Log && minimum_ > 0.0)
    f = std::log(std::max(value, minimum_) / minimum_) / std::log(maximum_ / minimum_);
  else
    f = (value - minimum_) / (maximum_ - minimum_);
  return static_cast<int>(std::lround(std::clamp(f, 0.0, 1.0) * kSteps));
}

double ParamRow::sliderValue(int position) const {
  const double f = static_cast<double>(position) / kSteps;
  if (scale_ == Scale::Log && minimum_ > 0.0) return minimum_ * std::pow(maximum_ / minimum_, f);
  return minimum_ + f * (maximum_ - minimum_);
}

}  // namespace mpcui
