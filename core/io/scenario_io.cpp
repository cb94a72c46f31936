#include "core/io/scenario_io.hpp"

#include <QByteArray>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>
#include <QJsonValue>
#include <QSet>
#include <QString>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/io/json_messages.hpp"
#include "core/io/output_file.hpp"
#include "core/io/scenario_format.hpp"
#include "core/io/settings.hpp"

namespace mpc {
namespace {

bool isBooleanChoice(const std::vector<const char*>& names) {
  return names.size() == 2 && ((std::string(names[0]) == "true" && std::string(names[1]) == "false") ||
                               (std::string(names[0]) == "false" && std::string(names[1]) == "true"));
}

constexpr const char* kFormatName = "mpc-planner-scenario";
constexpr int kFormatVersion = 1;
// A scenario is a few KiB; anything this big is a wrong file, and Qt would hold it in memory twice.
constexpr qint64 kMaxFileBytes = 16 * 1024 * 1024;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The file's word for a number the program derives (duration: "auto").
constexpr const char* kAutoWord = "auto";

const auto quoted = quotedText;
const auto got = describeJsonValue;

using namespace scenario_format;

struct FieldError {
  std::string message;
};

// Applies every rule; the first violation throws a FieldError naming the field's path.
class Checker : public Visitor {
 public:
  void header() override {}
  void object(Key key, const std::function<void()>& members) override {
    path_.push_back(key);
    members();
    path_.pop_back();
  }
  void array(Key key, std::size_t size, const std::function<void(std::size_t)>&,
             const std::function<void(std::size_t)>& element) override {
    path_.push_back(key);
    for (std::size_t i = 0; i < size; ++i) element(i);
    path_.pop_back();
  }
  void number(Key key, double& value) override {
    if (const std::string problem = legal(templateOf(key)).problem(value); !problem.empty()) fail(key, problem);
  }
  void numbers(Key key, double* values, int count) override {
    const std::string base = templateOf(key);
    for (int i = 0; i < count; ++i) {
      const LegalRange& range = legal(base + "[" + std::to_string(i) + "]");
      if (const std::string problem = range.problem(values[i]); !problem.empty()) {
        failElement(key, static_cast<std::size_t>(i), problem);
      }
    }
  }
  void autoNumber(Key key, double& value, double autoValue) override {
    if (value == autoValue) return;
    if (const std::string problem = legal(templateOf(key)).problem(value); !problem.empty())
      fail(key, problem + " or \"auto\"");
  }
  bool choice(Key, int&, const std::vector<const char*>&, const char*) override { return false; }
  void require(bool holds, Key key, const std::string& problem) override {
    if (!holds) fail(key, problem);
  }
  void dataNumber(Key key, double& value, const LegalRange& range) override {
    if (const std::string problem = range.problem(value); !problem.empty()) fail(key, problem);
  }
  void dataNumbers(Key key, double* values, int count, const LegalRange& range) override {
    for (int i = 0; i < count; ++i) {
      if (const std::string problem = range.problem(values[i]); !problem.empty()) {
        failElement(key, static_cast<std::size_t>(i), problem);
      }
    }
  }
  bool present(Key, bool inMemory) override { return inMemory; }

 protected:
  std::string pathTo(Key key) const {
    std::string path;
    for (const Key& step : path_) appendToPath(path, step);
    appendToPath(path, key);
    return path;
  }
  // The settings description's path of the field at `key`, e.g. "obstacles[i].radius".
  std::string templateOf(Key key) const {
    std::string path;
    for (const Key& step : path_) appendToTemplate(path, step);
    appendToTemplate(path, key);
    return path;
  }
  // A field that the description lacks is this program's mistake, not the file's (a test visits
  // every field).
  static const LegalRange& legal(const std::string& templatePath) {
    const Setting* setting = findSetting(templatePath);
    if (setting == nullptr) throw std::logic_error("scenario field " + templatePath + " has no settings description");
    return setting->legal;
  }
  [[noreturn]] void fail(Key key, const std::string& problem) const {
    throw FieldError{pathTo(key) + ": " + problem};
  }
  [[noreturn]] void failElement(Key key, std::size_t index, const std::string& problem) const {
    std::string path = pathTo(key);
    appendToPath(path, index);
    throw FieldError{path + ": " + problem};
  }

 private:
  std::vector<Key> path_;
};

// Reads each field from the JSON document, then applies the Checker's rules to it. An absent
// field keeps its default and is still checked, because a rule may tie it to a field that is given.
class Reader : public Checker {
 public:
  explicit Reader(const QJsonObject& root) { frames_.push_back(Frame{root, {}}); }

  void header() override {
    const QJsonValue format = take("format");
    if (!format.isUndefined() && format != QJsonValue(QLatin1String(kFormatName))) {
      fail("format", std::string("expected \"") + kFormatName + "\"" + got(format));
    }
    const QJsonValue version = take("version");
    if (version.isUndefined()) return;
    const double number = version.toDouble();
    if (!version.isDouble() || number != std::floor(number)) fail("version", "expected an integer" + got(version));
    if (number > kFormatVersion) {
      fail("version", formatNumber(number) + " is newer than this program supports (" +
                          std::to_string(kFormatVersion) + ")");
    }
    if (number < kFormatVersion) fail("version", "expected " + std::to_string(kFormatVersion) + got(version));
  }

  void object(Key key, const std::function<void()>& members) override {
    const QJsonValue json = take(key);
    if (!json.isUndefined() && !json.isObject()) fail(key, "expected an object" + got(json));
    frames_.push_back(Frame{json, {}});
    Checker::object(key, members);
    warnAboutUnknownKeys(pathTo(key));
    frames_.pop_back();
  }

  void array(Key key, std::size_t size, const std::function<void(std::size_t)>& resize,
             const std::function<void(std::size_t)>& element) override {
    const QJsonValue json = take(key);
    if (!json.isUndefined()) {
      if (!json.isArray()) fail(key, "expected an array" + got(json));
      size = static_cast<std::size_t>(json.toArray().size());
      resize(size);
    }
    frames_.push_back(Frame{json, {}});
    Checker::array(key, size, resize, element);
    frames_.pop_back();
  }

  void number(Key key, double& value) override {
    read(key, value, legal(templateOf(key)).infinityAllowed);
    Checker::number(key, value);
  }
  void dataNumber(Key key, double& value, const LegalRange& range) override {
    read(key, value, range.infinityAllowed);
    Checker::dataNumber(key, value, range);
  }
  void autoNumber(Key key, double& value, double autoValue) override {
    const QJsonValue json = take(key);
    if (json.isDouble()) {
      value = json.toDouble();
      // The in-memory spelling of "auto" is not a number the file may use.
      if (value == autoValue) fail(key, legal(templateOf(key)).problem(value) + " or \"auto\"");
    } else if (json.isString() && json.toString() == QLatin1String(kAutoWord)) {
      value = autoValue;
    } else if (!json.isUndefined()) {
      fail(key, std::string("expected a number or \"auto\"") + got(json));
    }
    Checker::autoNumber(key, value, autoValue);
  }
  void numbers(Key key, double* values, int count) override {
    const std::string base = templateOf(key);
    read(key, values, count, [&](int i) { return legal(base + "[" + std::to_string(i) + "]").infinityAllowed; });
    Checker::numbers(key, values, count);
  }
  void dataNumbers(Key key, double* values, int count, const LegalRange& range) override {
    read(key, values, count, [&](int) { return range.infinityAllowed; });
    Checker::dataNumbers(key, values, count, range);
  }
  bool present(Key key, bool) override {
    const Frame& frame = frames_.back();
    if (key.name == nullptr) return static_cast<qsizetype>(key.index) < frame.json.toArray().size();
    return frame.json.toObject().contains(QString::fromLatin1(key.name));
  }

 private:
  void read(Key key, double& value, bool infinityIsNull) {
    const QJsonValue json = take(key);
    if (json.isDouble()) {
      value = json.toDouble();
    } else if (json.isNull() && infinityIsNull) {
      value = kInf;
    } else if (!json.isUndefined()) {
      fail(key, std::string("expected a number") + (infinityIsNull ? " or null" : "") + got(json));
    }
  }

  // `infinityIsNull(i)`: whether element i may be null (+infinity).
  void read(Key key, double* values, int count, const std::function<bool(int)>& infinityIsNull) {
    const QJsonValue json = take(key);
    if (!json.isUndefined()) {
      const QJsonArray items = json.toArray();
      if (!json.isArray() || items.size() != count) {
        fail(key, "expected an array of " + std::to_string(count) + " numbers" + got(json));
      }
      for (int i = 0; i < count; ++i) {
        const bool nullAllowed = infinityIsNull(i);
        if (items[i].isNull() && nullAllowed) {
          values[i] = kInf;
          continue;
        }
        if (!items[i].isDouble()) {
          failElement(key, static_cast<std::size_t>(i),
                      std::string("expected a number") + (nullAllowed ? " or null" : "") + got(items[i]));
        }
        values[i] = items[i].toDouble();
      }
    }
  }

 public:
  bool choice(Key key, int& index, const std::vector<const char*>& names, const char* noun) override {
    const QJsonValue json = take(key);
    if (json.isUndefined()) return false;
    // A choice between "true" and "false" is a JSON boolean (estimator.disturbance).
    const bool boolean = isBooleanChoice(names);
    if (boolean && !json.isBool()) fail(key, "expected true or false" + got(json));
    if (!boolean && !json.isString()) fail(key, "expected a string" + got(json));
    const QString text = boolean ? QString::fromLatin1(json.toBool() ? "true" : "false") : json.toString();
    std::string expected;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (text == QLatin1String(names[i])) {
        index = static_cast<int>(i);
        return true;
      }
      expected += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + std::string("\"") + names[i] + "\"";
    }
    fail(key, std::string("unknown ") + noun + " " + quoted(text) + " (expected " + expected + ")");
  }

  // Call once the whole scenario has been visited.
  std::vector<std::string> finish() {
    warnAboutUnknownKeys("");
    return std::move(warnings_);
  }

 private:
  struct Frame {
    QJsonValue json;  // undefined when the file does not have this object or array
    QSet<QString> known;
  };

  QJsonValue take(Key key) {
    Frame& frame = frames_.back();
    if (key.name == nullptr) return frame.json.toArray().at(static_cast<qsizetype>(key.index));
    const QString name = QString::fromLatin1(key.name);
    // A member read twice is the layout's mistake (a hand-written line beside its settings record).
    if (frame.known.contains(name)) throw std::logic_error("scenario member " + std::string(key.name) + " visited twice");
    frame.known.insert(name);
    return frame.json.toObject().value(name);
  }

  void warnAboutUnknownKeys(const std::string& where) {
    const Frame& frame = frames_.back();
    for (const QString& name : frame.json.toObject().keys()) {
      if (!frame.known.contains(name)) {
        warnings_.push_back("unknown key " + quoted(name) + (where.empty() ? " at the top level" : " in " + where));
      }
    }
  }

  std::vector<Frame> frames_;
  std::vector<std::string> warnings_;
};

// Pretty JSON in the described order: one member per line, short arrays of numbers on one line.
class Writer : public Visitor {
 public:
  std::string text() const { return out_ + "\n}\n"; }

  void header() override {
    item("format");
    out_ += std::string("\"") + kFormatName + "\"";
    item("version");
    out_ += std::to_string(kFormatVersion);
  }
  void object(Key key, const std::function<void()>& members) override {
    open(key, '{');
    members();
    close('}');
  }
  void array(Key key, std::size_t size, const std::function<void(std::size_t)>&,
             const std::function<void(std::size_t)>& element) override {
    open(key, '[');
    for (std::size_t i = 0; i < size; ++i) element(i);
    close(']');
  }
  void number(Key key, double& value) override {
    item(key);
    appendNumber(value);
  }
  void autoNumber(Key key, double& value, double autoValue) override {
    item(key);
    if (value == autoValue) out_ += std::string("\"") + kAutoWord + "\"";
    else appendNumber(value);
  }
  void numbers(Key key, double* values, int count) override {
    item(key);
    out_ += '[';
    for (int i = 0; i < count; ++i) {
      if (i > 0) out_ += ", ";
      appendNumber(values[i]);
    }
    out_ += ']';
  }
  bool choice(Key key, int& index, const std::vector<const char*>& names, const char*) override {
    item(key);
    // The names are the program's own identifiers: nothing to escape.
    const char* name = names[static_cast<std::size_t>(index)];
    out_ += isBooleanChoice(names) ? std::string(name) : std::string("\"") + name + "\"";
    return false;
  }
  void require(bool, Key, const std::string&) override {}
  void dataNumber(Key key, double& value, const LegalRange&) override { number(key, value); }
  void dataNumbers(Key key, double* values, int count, const LegalRange&) override { numbers(key, values, count); }
  bool present(Key, bool inMemory) override { return inMemory; }

 private:
  // JSON has no NaN or infinity. null is the format's infinity for detection_range; elsewhere it
  // makes the loader name the field rather than report a syntax error.
  void appendNumber(double value) { out_ += std::isfinite(value) ? formatNumber(value) : "null"; }

  void item(Key key) {
    if (!firstInLevel_.back()) out_ += ',';
    firstInLevel_.back() = false;
    out_ += '\n';
    out_.append(2 * firstInLevel_.size(), ' ');
    if (key.name != nullptr) out_ += std::string("\"") + key.name + "\": ";
  }
  void open(Key key, char bracket) {
    item(key);
    out_ += bracket;
    firstInLevel_.push_back(true);
  }
  void close(char bracket) {
    const bool empty = firstInLevel_.back();
    firstInLevel_.pop_back();
    if (!empty) {
      out_ += '\n';
      out_.append(2 * firstInLevel_.size(), ' ');
    }
    out_ += bracket;
  }

  std::string out_ = "{";
  std::vector<bool> firstInLevel_{true};
};

ScenarioLoadResult parseBytesUnchecked(const QByteArray& text) {
  ScenarioLoadResult result;
  if (text.trimmed().isEmpty()) {
    result.error = "empty document (expected a JSON object)";
    return result;
  }
  QJsonParseError parseError;
  const QJsonDocument document = QJsonDocument::fromJson(text, &parseError);
  if (parseError.error != QJsonParseError::NoError) {
    result.error = syntaxErrorMessage(text, parseError);
    return result;
  }
  if (!document.isObject()) {
    result.error = "expected a JSON object at the top level" + std::string(document.isArray() ? " (got an array)" : "");
    return result;
  }
  Reader reader(document.object());
  try {
    describeScenario(reader, result.scenario);
  } catch (const FieldError& error) {
    result.error = error.message;
    return result;
  }
  result.warnings = reader.finish();
  result.ok = true;
  return result;
}

ScenarioLoadResult parseBytes(const QByteArray& text) {
  ScenarioLoadResult result = parseBytesUnchecked(text);
  result.error = oneLine(result.error);
  for (std::string& w : result.warnings) w = oneLine(w);
  return result;
}

}  // namespace

ScenarioLoadResult parseScenarioJson(const std::string& jsonText) {
  return parseBytes(QByteArray::fromStdString(jsonText));
}

ScenarioLoadResult loadScenarioFile(const std::string& path) {
  const auto failure = [&path](const std::string& reason) {
    ScenarioLoadResult result;
    result.error = "cannot load \"" + path + "\": " + reason;
    return result;
  };
  // Only a regular file: a FIFO or a device would block or never end. Refused before parsing,
  // and without reading more than the limit.
  std::string text, error;
  if (!readRegularFile(path, kMaxFileBytes, &text, &error)) return failure(error);
  if (text.size() > static_cast<std::size_t>(kMaxFileBytes)) {
    return failure("file is too large (over " + std::to_string(kMaxFileBytes >> 20) + " MiB; a scenario is a few KiB)");
  }
  return parseBytes(QByteArray::fromStdString(text));
}

std::string validateScenario(const Scenario& scenario) {
  Scenario copy = scenario;  // the description takes a mutable scenario because reading assigns to it
  Checker checker;
  try {
    describeScenario(checker, copy);
  } catch (const FieldError& error) {
    return error.message;
  }
  return {};
}

std::string scenarioToJson(const Scenario& scenario) {
  Scenario copy = scenario;
  Writer writer;
  describeScenario(writer, copy);
  return writer.text();
}

bool saveScenarioFile(const Scenario& scenario, const std::string& path, std::string* error) {
  const auto fail = [&](const std::string& reason) {
    if (error) *error = "cannot save \"" + path + "\": " + reason;
    return false;
  };
  // A file that the loader would refuse is no use to anyone.
  if (const std::string invalid = validateScenario(scenario); !invalid.empty()) return fail(invalid);
  const std::string text = scenarioToJson(scenario);
  std::string reason;
  if (!writeFileAtomically(path, text, FileSync::Durable, &reason)) {
    if (error) *error = reason;
    return false;
  }
  // Read back before anyone is told the work is safe (the planner then clears its unsaved mark
  // and removes the autosave copy): a device or FIFO written in place is not read back.
  std::string back;
  if (notARegularFile(path).empty() && (!readRegularFile(path, text.size(), &back, &reason) || back != text))
    return fail(reason.empty() ? "the file read back differs from what was written" : "cannot read it back: " + reason);
  return true;
}

}  // namespace mpc
