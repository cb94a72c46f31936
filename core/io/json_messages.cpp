#include "core/io/json_messages.hpp"

#include <QJsonArray>
#include <QJsonDocument>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <vector>

#include "core/io/settings.hpp"

namespace mpc {

// JSON escaping keeps a message on one line whatever the file contains.
std::string quotedText(const QString& text) {
  constexpr int kMaxShown = 40;
  const QString shown = text.size() > kMaxShown ? text.left(kMaxShown) + QStringLiteral("...") : text;
  const QByteArray json = QJsonDocument(QJsonArray{shown}).toJson(QJsonDocument::Compact);
  return json.mid(1, json.size() - 2).toStdString();
}

std::string describeJsonValue(const QJsonValue& value) {
  switch (value.type()) {
    case QJsonValue::Null: return " (got null)";
    case QJsonValue::Bool: return value.toBool() ? " (got true)" : " (got false)";
    case QJsonValue::Double: return " (got " + formatShortest(value.toDouble()) + ")";
    case QJsonValue::String: return " (got the string " + quotedText(value.toString()) + ")";
    case QJsonValue::Array: {
      const auto size = value.toArray().size();
      return size == 0 ? " (got an empty array)" : " (got an array of " + std::to_string(size) + ")";
    }
    case QJsonValue::Object: return " (got an object)";
    case QJsonValue::Undefined: break;
  }
  return {};
}

void appendMember(std::string& path, const char* name) {
  if (!path.empty()) path += '.';
  path += name;
}

void appendIndex(std::string& path, std::size_t index) { path += "[" + std::to_string(index) + "]"; }

namespace {

// Qt reports a syntax error by offset only; walking the text up to it recovers the field path,
// which is what an operator looks for in the file.
std::string pathAtOffset(const QByteArray& text, qsizetype offset) {
  struct Level {
    bool isObject;
    bool expectingKey;
    std::string key;
    std::size_t index;
  };
  std::vector<Level> levels;
  const qsizetype end = std::min(offset, text.size());
  for (qsizetype i = 0; i < end; ++i) {
    const char c = text[i];
    if (c == '"') {
      std::string str;
      for (++i; i < end && text[i] != '"'; ++i) {
        if (text[i] == '\\') ++i;
        if (i < end) str += text[i];
      }
      if (!levels.empty() && levels.back().isObject && levels.back().expectingKey) levels.back().key = str;
      continue;
    }
    if (c == '{' || c == '[') {
      levels.push_back(Level{c == '{', c == '{', {}, 0});
    } else if ((c == '}' || c == ']') && !levels.empty()) {
      levels.pop_back();
    } else if (c == ':' && !levels.empty()) {
      levels.back().expectingKey = false;
    } else if (c == ',' && !levels.empty()) {
      Level& level = levels.back();
      if (level.isObject) {
        level.expectingKey = true;
        level.key.clear();
      } else {
        ++level.index;
      }
    }
  }
  // A path thousands of levels deep (a fuzzer's, or a broken generator's) would fill a dialog:
  // its first and last levels, and how many lie between.
  constexpr std::size_t kHead = 6, kTail = 4;
  std::string path;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    if (levels.size() > kHead + kTail + 2 && k == kHead) {
      path += "...(" + std::to_string(levels.size() - kHead - kTail) + " more levels)...";
      k = levels.size() - kTail - 1;
      continue;
    }
    const Level& level = levels[k];
    if (!level.isObject) {
      appendIndex(path, level.index);
    } else if (!level.key.empty()) {
      appendMember(path, level.key.c_str());
    }
  }
  return path;
}

}  // namespace

// Text that is not UTF-8 at all (Qt reads it as "illegal value" at offset 0 or 1).
std::string encodingProblem(const QByteArray& text) {
  const auto starts = [&text](const char* bom, int n) { return text.size() >= n && std::equal(bom, bom + n, text.constData()); };
  if (starts("\xFF\xFE\x00\x00", 4) || starts("\x00\x00\xFE\xFF", 4)) return "the file is UTF-32 text; save it as UTF-8";
  if (starts("\xFF\xFE", 2) || starts("\xFE\xFF", 2)) return "the file is UTF-16 text; save it as UTF-8";
  // Without a byte-order mark: ASCII in UTF-16 has every other byte zero.
  if (text.size() >= 4 && (text[0] == '\0') != (text[1] == '\0') && text.left(64).count('\0') >= 2)
    return "the file looks like UTF-16 text (zero bytes between the characters); save it as UTF-8";
  return {};
}

std::string syntaxErrorMessage(const QByteArray& text, const QJsonParseError& error) {
  if (const std::string encoding = encodingProblem(text); !encoding.empty()) return encoding;
  qsizetype offset = std::min<qsizetype>(error.offset, text.size());
  std::string token;
  if (error.error == QJsonParseError::IllegalNumber) {
    // Qt stops after the number (1e400, out of the range of a double) or before it (NaN); point
    // at its start, where an editor shows it.
    const auto inNumber = [&text](qsizetype i) {
      const char c = text[i];
      return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-';
    };
    qsizetype first = offset, last = offset;
    while (first > 0 && inNumber(first - 1)) --first;
    while (last < text.size() && inNumber(last)) ++last;
    if (last > first) token = " " + quotedText(QString::fromLatin1(text.mid(first, last - first)));
    offset = first;
  }
  int line = 1, column = 1;
  for (qsizetype i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {  // count characters, not UTF-8 bytes
      ++column;
    }
  }
  const std::string message = "JSON syntax error at line " + std::to_string(line) + ", column " +
                              std::to_string(column) + " (offset " + std::to_string(offset) +
                              "): " + error.errorString().toStdString() + token;
  const std::string path = pathAtOffset(text, offset);
  return path.empty() ? message : path + ": " + message;
}

// Messages quote keys and text from the file, which may hold line breaks or other control
// characters (the fuzzer found this).
std::string oneLine(const std::string& message) {
  std::string out;
  out.reserve(message.size());
  for (const char c : message) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (u < 0x20 || u == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", u);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out;
}


}  // namespace mpc
