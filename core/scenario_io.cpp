#include "scenario_io.hpp"

#include <QByteArray>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>
#include <QJsonValue>
#include <QSaveFile>
#include <QSet>
#include <QString>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <utility>

#include "json_messages.hpp"
#include "settings.hpp"

namespace mpc {
namespace {

constexpr const char* kFormatName = "mpc-planner-scenario";
constexpr int kFormatVersion = 1;
// A scenario is a few KiB; anything this big is a wrong file, and Qt would hold it in memory twice.
constexpr qint64 kMaxFileBytes = 16 * 1024 * 1024;
// Keep a run's memory and one solve's size bounded whatever sample time an operator types.
constexpr double kMaxRunSamples = 1e6;
constexpr double kMaxHorizonSamples = 1000;

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr std::array<ObstacleShape, 2> kShapes{ObstacleShape::Sphere, ObstacleShape::Cylinder};
constexpr std::array<AvoidanceMode, 3> kAvoidanceModes{AvoidanceMode::None, AvoidanceMode::Penalty,
                                                       AvoidanceMode::Constraints};
constexpr std::array<ContractionState, 2> kContractionStates{ContractionState::Nominal, ContractionState::Measured};

const auto formatNumber = formatShortest;
const auto quoted = quotedText;
const auto got = describeJsonValue;

// One step of a field path: an object member, an item of a list (a template's "[i]") or an
// element of a fixed-size vector of numbers.
struct Key {
  Key(const char* memberName) : name(memberName) {}
  Key(std::size_t elementIndex) : index(elementIndex) {}
  static Key item(std::size_t itemIndex) {
    Key k(itemIndex);
    k.isItem = true;
    return k;
  }
  const char* name = nullptr;
  std::size_t index = 0;
  bool isItem = false;
};

void appendToPath(std::string& path, const Key& key) {
  if (key.name == nullptr) {
    appendIndex(path, key.index);
  } else {
    appendMember(path, key.name);
  }
}

// The description's template path: list items as "[i]".
void appendToTemplate(std::string& path, const Key& key) {
  if (key.isItem) {
    path += "[i]";
  } else {
    appendToPath(path, key);
  }
}

// The format's layout is written once, by describeScenario(); a visitor gives that layout a
// meaning: read a file, check an in-memory scenario, or write a file. The legal range of each
// number is the settings description's (settings.hpp). Members are visited in the order they are
// written, which is also the order they are read (whatever their order in the file) so that a
// rule can rely on the fields visited before it.
class Visitor {
 public:
  virtual ~Visitor() = default;
  virtual void header() = 0;
  virtual void object(Key key, const std::function<void()>& members) = 0;
  // `resize` is called before the elements are visited when a file dictates the length.
  virtual void array(Key key, std::size_t size, const std::function<void(std::size_t)>& resize,
                     const std::function<void(std::size_t)>& element) = 0;
  virtual void number(Key key, double& value) = 0;
  // A fixed-length array of numbers.
  virtual void numbers(Key key, double* values, int count) = 0;
  // Returns true when it assigned `index` from a file.
  virtual bool choice(Key key, int& index, const std::vector<const char*>& names, const char* noun) = 0;
  // A rule beyond the range of one number; `problem` explains it at `key`.
  virtual void require(bool holds, Key key, const std::string& problem) = 0;
  // Mission data (geo origin, holds, segment speeds, boundaries): numbers that are no setting of
  // the description (not swept, not in the panel), each with its own legal range.
  virtual void dataNumber(Key key, double& value, const LegalRange& range) = 0;
  virtual void dataNumbers(Key key, double* values, int count, const LegalRange& range) = 0;
  // Whether an optional member is there: in the file when reading, in memory otherwise
  // (`inMemory`). An absent optional member is neither read nor written.
  virtual bool present(Key key, bool inMemory) = 0;
};

template <int N>
void numbers(Visitor& v, Key key, Eigen::Matrix<double, N, 1>& value) {
  v.numbers(key, value.data(), N);
}

template <class T, class VisitElement>
void list(Visitor& v, Key key, std::vector<T>& items, VisitElement visitElement) {
  v.array(
      key, items.size(), [&items](std::size_t size) { items.resize(size); },
      [&](std::size_t i) { visitElement(Key::item(i), i, items[i]); });
}

template <class Enum, std::size_t N>
bool choice(Visitor& v, Key key, Enum& value, const std::array<Enum, N>& options, const char* noun) {
  std::vector<const char*> names;
  int index = 0;
  for (std::size_t i = 0; i < N; ++i) {
    names.push_back(toString(options[i]));
    if (options[i] == value) index = static_cast<int>(i);
  }
  if (!v.choice(key, index, names, noun)) return false;
  value = options[static_cast<std::size_t>(index)];
  return true;
}

void bounds(Visitor& v, const char* minKey, Vec3& lower, const char* maxKey, Vec3& upper) {
  numbers(v, minKey, lower);
  numbers(v, maxKey, upper);
  for (int i = 0; i < 3; ++i) {
    v.require(lower[i] <= upper[i], minKey,
              std::string("must not exceed ") + maxKey + " (component " + std::to_string(i) + ": " +
                  formatNumber(lower[i]) + " > " + formatNumber(upper[i]) + ")");
  }
}

void horizon(Visitor& v, double& value, double sampleTime) {
  v.number("horizon", value);
  v.require(value >= sampleTime, "horizon",
            "must be >= sample_time (" + formatNumber(sampleTime) + ") (got " + formatNumber(value) + ")");
  v.require(value / sampleTime <= kMaxHorizonSamples, "horizon",
            "must be at most " + formatNumber(kMaxHorizonSamples) + " samples (got " + formatNumber(value) +
                " s at sample_time " + formatNumber(sampleTime) + ")");
}

void describeObstacle(Visitor& v, Obstacle& o) {
  // Read first, whatever its place in the file: the weights default to the paper's for the shape.
  if (choice(v, "shape", o.shape, kShapes, "shape")) {
    o = o.shape == ObstacleShape::Sphere ? Obstacle::sphere(o.center, o.radius)
                                         : Obstacle::cylinder(o.center, o.radius);
  }
  numbers(v, "center", o.center);
  v.number("radius", o.radius);
  v.object("penalty", [&] {
    v.number("K", o.penaltyK);
    numbers(v, "Q", o.penaltyQ);
  });
  v.object("constraint", [&] {
    numbers(v, "P", o.constraintP);
    v.require(o.constraintP.maxCoeff() > 0, "P", "needs an entry > 0 (with P = 0 the constraint can never hold)");
  });
}

// The mission additions of a reference: optional; shorter lists mean "no hold" / `speed`.
void describeMissionTiming(Visitor& v, ReferenceSpec& r) {
  const LegalRange holdRange{0, true, kMaxRunSamples, true};
  const LegalRange speedRange{0, false};
  if (v.present("hold_times", !r.holdTimes.empty())) {
    list(v, "hold_times", r.holdTimes, [&](Key key, std::size_t, double& hold) { v.dataNumber(key, hold, holdRange); });
  }
  v.require(r.holdTimes.size() <= r.waypoints.size(), "hold_times",
            "has more entries (" + std::to_string(r.holdTimes.size()) + ") than waypoints (" +
                std::to_string(r.waypoints.size()) + ")");
  if (v.present("segment_speeds", !r.segmentSpeeds.empty())) {
    list(v, "segment_speeds", r.segmentSpeeds,
         [&](Key key, std::size_t, double& speed) { v.dataNumber(key, speed, speedRange); });
  }
  const std::size_t segments = r.waypoints.empty() ? 0 : r.waypoints.size() - 1;
  v.require(r.segmentSpeeds.size() <= segments, "segment_speeds",
            "has more entries (" + std::to_string(r.segmentSpeeds.size()) + ") than segments (" +
                std::to_string(segments) + ")");
}

void describeGeoOrigin(Visitor& v, std::optional<GeoPoint>& origin) {
  if (!v.present("geo_origin", origin.has_value())) return;
  if (!origin) origin = GeoPoint{};
  double values[3] = {origin->latitude, origin->longitude, origin->altitude};
  v.dataNumbers("geo_origin", values, 3, LegalRange{});
  *origin = GeoPoint{values[0], values[1], values[2]};
  const std::string problem = geoPointProblem(*origin);
  v.require(problem.empty(), "geo_origin", problem + " ([latitude deg, longitude deg, altitude m AMSL])");
}

void describeBoundaries(Visitor& v, std::vector<Boundary>& boundaries) {
  if (!v.present("boundaries", !boundaries.empty())) return;
  const LegalRange coordinate{-kMaxCoordinate, true, kMaxCoordinate, true};
  list(v, "boundaries", boundaries, [&](Key key, std::size_t, Boundary& b) {
    v.object(key, [&] {
      list(v, "vertices", b.vertices,
           [&](Key vertex, std::size_t, Eigen::Vector2d& p) { v.dataNumbers(vertex, p.data(), 2, coordinate); });
      v.require(b.vertices.size() >= 3, "vertices",
                "need at least 3 vertices (got " + std::to_string(b.vertices.size()) + ")");
    });
  });
}

void describeScenario(Visitor& v, Scenario& s) {
  v.header();
  describeGeoOrigin(v, s.geoOrigin);
  v.object("vehicle", [&] {
    v.number("mass", s.vehicle.mass);
    numbers(v, "inertia", s.vehicle.inertia);
    v.number("gravity", s.vehicle.gravity);
  });
  v.object("reference", [&] {
    std::vector<Vec3>& waypoints = s.reference.waypoints;
    list(v, "waypoints", waypoints, [&](Key key, std::size_t i, Vec3& point) {
      numbers(v, key, point);
      if (i > 0) {
        v.require(point != waypoints[i - 1], key,
                  "repeats waypoints[" + std::to_string(i - 1) + "] (zero-length segment)");
      }
    });
    v.require(waypoints.size() >= 2, "waypoints",
              "need at least 2 waypoints (got " + std::to_string(waypoints.size()) + ")");
    v.number("speed", s.reference.speed);
    v.number("yaw", s.reference.yaw);
    describeMissionTiming(v, s.reference);
  });
  list(v, "obstacles", s.obstacles,
       [&](Key key, std::size_t, Obstacle& o) { v.object(key, [&] { describeObstacle(v, o); }); });
  describeBoundaries(v, s.boundaries);
  choice(v, "avoidance", s.avoidance, kAvoidanceModes, "avoidance mode");
  v.number("sample_time", s.sampleTime);
  v.number("duration", s.duration);
  v.require(s.duration / s.sampleTime <= kMaxRunSamples, "duration",
            "must be at most " + formatNumber(kMaxRunSamples) + " samples (got " + formatNumber(s.duration) +
                " s at sample_time " + formatNumber(s.sampleTime) + ")");
  v.number("detection_range", s.detectionRange);
  v.object("position_mpc", [&] {
    PositionMpcParams& p = s.positionMpc;
    v.number("k1", p.k1);
    horizon(v, p.horizon, s.sampleTime);
    numbers(v, "Q", p.Q);
    numbers(v, "S", p.S);  // S must be positive definite
    v.number("alpha", p.alpha);
    bounds(v, "u_min", p.uMin, "u_max", p.uMax);
    v.number("epsilon", p.epsilon);
    v.number("safety_margin", p.safetyMargin);
    choice(v, "contraction_state", p.contractionState, kContractionStates, "contraction state");
  });
  v.object("attitude_mpc", [&] {
    AttitudeMpcParams& p = s.attitudeMpc;
    v.number("lambda", p.lambda);
    horizon(v, p.horizon, s.sampleTime);
    numbers(v, "Q", p.Q);
    numbers(v, "S", p.S);
    v.number("alpha", p.alpha);
    bounds(v, "gamma_min", p.gammaMin, "gamma_max", p.gammaMax);
  });
}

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
  void numbers(Key key, double* values, int count) override {
    read(key, values, count);
    Checker::numbers(key, values, count);
  }
  void dataNumbers(Key key, double* values, int count, const LegalRange& range) override {
    read(key, values, count);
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

  void read(Key key, double* values, int count) {
    const QJsonValue json = take(key);
    if (!json.isUndefined()) {
      const QJsonArray items = json.toArray();
      if (!json.isArray() || items.size() != count) {
        fail(key, "expected an array of " + std::to_string(count) + " numbers" + got(json));
      }
      for (int i = 0; i < count; ++i) {
        if (!items[i].isDouble()) failElement(key, static_cast<std::size_t>(i), "expected a number" + got(items[i]));
        values[i] = items[i].toDouble();
      }
    }
  }

 public:
  bool choice(Key key, int& index, const std::vector<const char*>& names, const char* noun) override {
    const QJsonValue json = take(key);
    if (json.isUndefined()) return false;
    if (!json.isString()) fail(key, "expected a string" + got(json));
    const QString text = json.toString();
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
    out_ += std::string("\"") + names[static_cast<std::size_t>(index)] + "\"";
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
  QFile file(QString::fromStdString(path));
  const auto failure = [&path, &file](const std::string& reason) {
    ScenarioLoadResult result;
    result.error = "cannot load \"" + path + "\": " + (reason.empty() ? file.errorString().toStdString() : reason);
    return result;
  };
  if (!file.open(QIODevice::ReadOnly)) return failure({});
  // Refused before parsing, and without reading more than the limit.
  const QByteArray text = file.read(kMaxFileBytes + 1);
  if (file.error() != QFileDevice::NoError) return failure({});
  if (text.size() > kMaxFileBytes) {
    return failure("file is too large (over " + std::to_string(kMaxFileBytes >> 20) + " MiB; a scenario is a few KiB)");
  }
  return parseBytes(text);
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
  QSaveFile file(QString::fromStdString(path));
  if (!file.open(QIODevice::WriteOnly)) return fail(file.errorString().toStdString());
  file.write(text.data(), static_cast<qint64>(text.size()));
  if (!file.commit()) return fail(file.errorString().toStdString());  // also reports a failed write
  return true;
}

}  // namespace mpc
