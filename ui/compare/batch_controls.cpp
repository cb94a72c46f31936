#include "batch_controls.hpp"

#include <QHBoxLayout>
#include <QProgressBar>
#include <QPushButton>
#include <QTimer>

namespace mpcui {

BatchControls::BatchControls(QWidget* dialog, const QString& namePrefix, std::function<int()> finished)
    : row_(new QHBoxLayout),
      progress_(new QProgressBar(dialog)),
      run_(new QPushButton(QPushButton::tr("&Run"), dialog)),
      cancel_(new QPushButton(QPushButton::tr("&Cancel"), dialog)),
      poll_(new QTimer(dialog)) {
  progress_->setObjectName(namePrefix + QStringLiteral("Progress"));
  run_->setObjectName(namePrefix + QStringLiteral("Run"));
  cancel_->setObjectName(namePrefix + QStringLiteral("Cancel"));
  cancel_->setEnabled(false);
  row_->addWidget(progress_, 1);
  row_->addWidget(run_);
  row_->addWidget(cancel_);
  poll_->setInterval(100);
  QObject::connect(poll_, &QTimer::timeout, progress_,
                   [progress = progress_, finished = std::move(finished)] { progress->setValue(finished()); });
}

void BatchControls::setRunning(bool on) {
  run_->setEnabled(!on);
  cancel_->setEnabled(on);
  if (on)
    poll_->start();
  else
    poll_->stop();
}

void BatchControls::start(int total) {
  progress_->setRange(0, total);
  progress_->setValue(0);
}

}  // namespace mpcui
