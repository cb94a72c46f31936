#include "setup_warnings.hpp"

#include <QStatusBar>
#include <QTimer>

#include "core/io/avoidance_check.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/status/fit_label.hpp"
#include "ui/status/status_text.hpp"

namespace mpcui {

namespace {
// A drag changes the document at the mouse's rate; the check walks every segment against every
// obstacle and fence, so it runs once the edits pause this long.
constexpr int kDebounceMs = 120;
// A fence's headline names two waypoints, a distance and the boundary: held to this, so that the
// field leaves the bar room for the flight's own fields (the tooltip has it whole).
constexpr qsizetype kHeadlineChars = 44;
}  // namespace

SetupWarnings::SetupWarnings(ScenarioDocument* document, QStatusBar* bar) : QObject(bar), document_(document) {
  meaning_ = tr("What this scenario cannot keep, found before it flies: an obstacle the reference reaches faster than "
                "the vehicle can swerve round it within the detection range or the position horizon, or a reference "
                "beyond an inclusion fence. The run summary lists the same lines.");
  label_ = new FitLabel(meaning_, bar);
  label_->setObjectName(QStringLiteral("setupWarningsLabel"));
  label_->setStyleSheet(
      QStringLiteral("QLabel { background: %1; color: white; padding: 0 4px; }").arg(QLatin1String(StatusText::kWarning)));
  bar->addPermanentWidget(label_);
  debounce_ = new QTimer(this);
  debounce_->setSingleShot(true);
  debounce_->setInterval(kDebounceMs);
  connect(debounce_, &QTimer::timeout, this, &SetupWarnings::refresh);
  connect(document_, &ScenarioDocument::changed, debounce_, qOverload<>(&QTimer::start));
  connect(document_, &ScenarioDocument::scenarioReplaced, this, &SetupWarnings::refresh);
  refresh();
}

QString SetupWarnings::fieldText(const QStringList& warnings) {
  if (warnings.isEmpty()) return {};
  // The headline, "what: the problem", without the figures after it: the field shares the bar
  // with the mission's own note, and the tooltip has every line whole.
  const QString& first = warnings.front();
  const qsizetype what = first.indexOf(QStringLiteral(": "));
  const qsizetype problem = what < 0 ? -1 : first.indexOf(QStringLiteral(": "), what + 2);
  QString headline = problem < 0 ? first : first.left(problem);
  if (headline.size() > kHeadlineChars) headline = headline.left(kHeadlineChars - 1) + QChar(0x2026);
  QString text = QStringLiteral("\u26A0 ") + headline;
  if (warnings.size() > 1) text += tr(" (+%1 more)").arg(warnings.size() - 1);
  return text;
}

void SetupWarnings::refresh() {
  QStringList warnings;
  for (const std::string& w : mpc::avoidanceWarnings(document_->scenario())) warnings << QString::fromStdString(w);
  if (warnings == warnings_) return;
  warnings_ = warnings;
  // The field shows the first line; its tooltip every line, then what the field means.
  label_->setMeaning(warnings_.join(QLatin1Char('\n')) + QStringLiteral("\n\n") + meaning_);
  label_->setFullText(fieldText(warnings_));
}

}  // namespace mpcui
