#include "write_file.hpp"

#include <QBuffer>

#include "core/io/output_file.hpp"

namespace mpcui {

bool writeFileSafely(const QString& path, const QByteArray& bytes, QString* error) {
  std::string reason;
  if (mpc::writeFileAtomically(path.toStdString(), std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())),
                               mpc::FileSync::Durable, &reason))
    return true;
  if (error) *error = QString::fromStdString(reason);
  return false;
}

bool writePng(const QImage& image, const QString& path, QString* error) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  if (image.isNull() || !buffer.open(QIODevice::WriteOnly) || !image.save(&buffer, "PNG")) {
    if (error) *error = QStringLiteral("the image could not be made (%1 x %2 pixels)").arg(image.width()).arg(image.height());
    return false;
  }
  return writeFileSafely(path, bytes, error);
}

}  // namespace mpcui
