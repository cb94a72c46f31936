// Compare > Sweep...: the grid flown with the core's sweep gives the summaries mpc-sim --sweep
// gives (each point its own run of the core), the table shows them, and the CSV has the columns
// of `mpc-sim --sweep --out`; a value the file refuses is reported, nothing is flown.
#include <QAction>
#include <QFile>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QTemporaryDir>

#include "core/sim/run_batch.hpp"
#include "core/sim/simulation.hpp"
#include "ui/compare/compare_controller.hpp"
#include "ui/compare/sweep_dialog.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class SweepTest : public QObject {
  Q_OBJECT

 private slots:
  void cleanup() { window_.reset(); }
  void aTwoSettingGridGivesTheCoresSummaries();
  void aRefusedValueIsReportedAndNothingFlies();

 private:
  std::unique_ptr<MainWindow> window_;
};

void SweepTest::aTwoSettingGridGivesTheCoresSummaries() {
  mpc::Scenario s = test::paperScenario();
  s.duration = 4.0;
  window_ = test::openWindow(s);
  window_->action("sweep")->trigger();
  SweepDialog* dialog = window_->findChild<SweepDialog*>("sweepDialog");
  QVERIFY(dialog && dialog->isVisible());
  QVERIFY(dialog->setAxis(0, "position_mpc.k1", 2.0, 4.0, 3));
  QVERIFY(dialog->setAxis(1, "obstacles[0].radius", 0.4, 0.6, 2));
  QVERIFY(!dialog->setAxis(0, "obstacles[7].radius", 1, 2, 2));  // no such obstacle
  dialog->findChild<QPushButton*>("sweepRun")->click();
  QVERIFY(dialog->running());
  QTRY_VERIFY_WITH_TIMEOUT(!dialog->running() && !dialog->rows().empty(), 120000);

  const auto& rows = dialog->rows();
  QCOMPARE(rows.size(), size_t(6));
  QCOMPARE(dialog->columns(), (std::vector<std::string>{"position_mpc.k1", "obstacles[0].radius"}));
  QCOMPARE(rows[0].labels, (std::vector<std::string>{"2", "0.4"}));
  QCOMPARE(rows[5].labels, (std::vector<std::string>{"4", "0.6"}));
  // Point 3 (k1 = 3, r = 0.6) is the core's own run of that scenario.
  mpc::Scenario point = s;
  point.positionMpc.k1 = 3.0;
  point.obstacles[0].radius = 0.6;
  const std::vector<mpc::FinishedRun> core = mpc::runBatch({{"", point}}, 1);
  QCOMPARE(rows[3].summary.maxTrackingError, core[0].summary.maxTrackingError);
  QCOMPARE(rows[3].summary.minClearance(), core[0].summary.minClearance());

  QTableWidget* table = dialog->table();
  QCOMPARE(table->rowCount(), 6);
  QCOMPARE(table->item(3, 0)->text(), QStringLiteral("3"));
  QCOMPARE(table->item(3, 4)->text(), QString::number(core[0].summary.maxTrackingError, 'f', 3));

  QTemporaryDir dir;
  const QString csv = dir.filePath("sweep.csv");
  QVERIFY(dialog->exportCsv(csv));
  QFile file(csv);
  QVERIFY(file.open(QIODevice::ReadOnly));
  const QList<QByteArray> lines = file.readAll().split('\n');
  QVERIFY(lines[0].startsWith("position_mpc.k1,obstacles[0].radius,"));
  QVERIFY(lines[4].startsWith("3,0.6,"));
  test::saveShot(dialog->grab().toImage(), "sweep-dialog");
}

void SweepTest::aRefusedValueIsReportedAndNothingFlies() {
  window_ = test::openWindow(test::paperScenario());
  SweepDialog* dialog = window_->compare()->openSweep();
  QVERIFY(dialog->setAxis(0, "attitude_mpc.alpha", 0.5, 1.5, 3));  // alpha must be in [0, 1)
  dialog->run();
  QVERIFY(!dialog->running());
  QVERIFY(dialog->rows().empty());
  const QString status = dialog->findChild<QLabel*>("sweepStatus")->text();
  QVERIFY2(status.contains("attitude_mpc.alpha") && status.contains("[0, 1)"), qPrintable(status));
}

MPC_UI_TEST_MAIN(SweepTest)
#include "test_sweep.moc"
