// Cost of the plots' poll as a run grows: synthetic records appended 5 at a time (10 Hz polls at
// 5x, Ts = 0.1 s), the wall time of each appendRecords (Qt Charts updates each series' geometry
// synchronously) printed as the median per minute of flight.
#include <QApplication>
#include <QElapsedTimer>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>
#include "ui/plots/plots_panel.hpp"
int main(int argc, char** argv) {
  QApplication app(argc, argv);
  mpcui::PlotsPanel panel;
  panel.resize(340, 1600);
  panel.show();
  app.processEvents();
  const int minutes = argc > 1 ? std::atoi(argv[1]) : 10;
  std::vector<double> costs;
  double t = 0;
  for (int poll = 0; poll < minutes * 120; ++poll) {
    std::vector<mpc::SampleRecord> batch(5);
    for (auto& r : batch) {
      r.t = t;
      t += 0.1;
      r.state.position = mpc::Vec3(std::sin(t), std::cos(t), 0.1 * t);
      r.thrust = 9.81 + std::sin(3 * t);
      r.minClearance = 1 + std::cos(t);
      r.L1 = 1;
      r.L1Bound = 2;
    }
    QElapsedTimer timer;
    timer.start();
    panel.appendRecords(batch);
    app.processEvents();  // the repaint it asked for
    costs.push_back(timer.nsecsElapsed() * 1e-6);
    if (costs.size() == 120) {
      std::nth_element(costs.begin(), costs.begin() + 60, costs.end());
      std::printf("t = %5.0f s: median poll %.2f ms\n", t, costs[60]);
      costs.clear();
    }
  }
  QElapsedTimer timer;
  timer.start();
  panel.setFinished(true);
  app.processEvents();
  std::printf("finish (whole run shown): %.1f ms\n", timer.nsecsElapsed() * 1e-6);
}
