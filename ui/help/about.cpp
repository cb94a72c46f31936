#include "about.hpp"

#include <QCoreApplication>
#include <QFileInfo>
#include <QMessageBox>
#include <QUrl>

namespace mpcui {

QString aboutText() {
  // The manual: the README installed or built beside the program, else the source tree's.
  const QString readme = QString::fromUtf8(MPC_README_PATH);
  const QString link = QFileInfo::exists(readme)
                           ? QStringLiteral("<a href=\"%1\">README.md</a>").arg(QUrl::fromLocalFile(readme).toString())
                           : QStringLiteral("README.md");
  return QCoreApplication::translate(
             "About",
             "<h3>mpc-planner %1</h3><p>A mission planner for a VTOL drone flown by the cascaded contractive MPC of "
             "Bertrand et al. (2008): draw the path, place obstacles, watch the flight.</p>"
             "<p>The user's manual: %2 (keys and mouse: Help \xE2\x96\xB8 Controls).</p>")
      .arg(QStringLiteral(MPC_VERSION), link);
}

void showAbout(QWidget* parent) {
  QMessageBox box(parent);
  box.setWindowTitle(QCoreApplication::translate("About", "About mpc-planner"));
  box.setTextFormat(Qt::RichText);
  box.setTextInteractionFlags(Qt::TextBrowserInteraction);  // the link opens the manual
  box.setText(aboutText());
  box.setIcon(QMessageBox::Information);
  box.exec();
}

}  // namespace mpcui
