#include "param_row.hpp"

#include <algorithm>
#include <cmath>

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QSignalBlocker>
#include <QSlider>

#include <functional>

#include "ui/panels/range_spin_box.hpp"

namespace mpcui {

namespace {
constexpr int kSteps = 1000;

// A slider whose drags are reported as pixel offsets (ParamRow decides what they are worth) and
// whose clicks do not jump; keys and the wheel keep QSlider's steps. setSliderDown() emits
// sliderPressed / sliderReleased, which bracket one undo step.
class DragSlider : public QSlider {
 public:
  DragSlider(QWidget* parent, std::function<bool()> relative, std::function<void(double, bool)> dragged)
      : QSlider(Qt::Horizontal, parent), relative_(std::move(relative)), dragged_(std::move(dragged)) {}

 protected:
  void mousePressEvent(QMouseEvent* e) override {
    if (!relative_() || e->button() != Qt::LeftButton) return QSlider::mousePressEvent(e);
    lastX_ = e->position().x();
    setSliderDown(true);
    e->accept();
  }
  void mouseMoveEvent(QMouseEvent* e) override {
    if (!relative_() || !isSliderDown()) return QSlider::mouseMoveEvent(e);
    const double x = e->position().x();
    const bool fine = e->modifiers() & (Qt::ShiftModifier | Qt::ControlModifier);
    dragged_(x - lastX_, fine);
    lastX_ = x;
    e->accept();
  }
  void mouseReleaseEvent(QMouseEvent* e) override {
    if (!relative_() || e->button() != Qt::LeftButton) return QSlider::mouseReleaseEvent(e);
    setSliderDown(false);
    e->accept();
  }

 private:
  std::function<bool()> relative_;
  std::function<void(double, bool)> dragged_;
  double lastX_ = 0.0;
};
}  // namespace

ParamRow::ParamRow(const QString& label, const QString& unit, double minimum, double maximum, int decimals,
                   Scale scale, const QString& toolTip, QWidget* parent)
    : QWidget(parent), minimum_(minimum), maximum_(maximum), scale_(scale) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(6);
  label_ = new QLabel(label, this);
  label_->setMinimumWidth(92);
  label_->setTextFormat(Qt::PlainText);  // the description's labels are Unicode ("k₁")
  slider_ = new DragSlider(
      this, [this] { return dragGain_ > 0.0; }, [this](double dx, bool fine) { dragBy(dx, fine); });
  slider_->setRange(0, kSteps);
  slider_->setMinimumWidth(48);  // the window fits 1024 px with both side docks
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

void ParamRow::dragBy(double dx, bool fine) {
  if (dx == 0.0) return;
  const double shown = spin_->value();
  // A drag continues from where it got to, unrounded: at two decimals a slow fine drag would
  // otherwise stall on the rounding.
  if (std::abs(dragValue_ - shown) > std::pow(10.0, -spin_->decimals())) dragValue_ = shown;
  const double travel = dx / 100.0 * (fine ? 0.1 : 1.0);
  const double lo = std::min(minimum_, shown), hi = std::max(maximum_, shown);
  double v = scale_ == Scale::Log && minimum_ > 0.0 ? std::max(dragValue_, minimum_) * std::pow(dragGain_, travel)
                                                    : dragValue_ + travel * dragGain_;
  v = std::clamp(v, lo, hi);
  dragValue_ = v;
  {
    const QSignalBlocker a(spin_), b(slider_);
    spin_->setValue(v);
    slider_->setValue(sliderPosition(v));
  }
  if (spin_->value() != shown) emit valueEdited(spin_->value());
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
