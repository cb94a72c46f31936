#include "scenario_io.hpp"

#include <cstdint>
#include <cstdio>

#include <QByteArray>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>
#include <QJsonValue>
#include <QLocale>
#include <QSaveFile>
#include <QSet>
#include <QString>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>

namespace mpc {
namespace {

constexpr const char* kFormatName = "mpc-planner-scenario";
constexpr int kFormatVersion = 1;
// A scenario is a few KiB; anything this big is a wrong file, and Qt would hold it in memory twice.
constexpr qint64 kMaxFileBytes = 16 * 1024 * 1024;
// Beyond this a length is a typo or a unit mistake, and its square loses the precision the
// solvers need.
constexpr double kMaxLength = 1e6;  // m
// Keep a run's memory and one solve's size bounded whatever sample time an operator types.
constexpr double kMaxRunSamples = 1e6;
constexpr double kMaxHorizonSamples = 1000;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The allowed values of a number. Non-finite values are refused, except +infinity when
// `infinityIsNull` (the file spells it null).
struct Range {
  double min = -kInf;
  bool minInclusive = true;
  double max = kInf;
  bool maxInclusive = true;
  bool infinityIsNull = false;
};

constexpr Range kAny{};
constexpr Range kPositive{0, false};
constexpr Range kNonNegative{0, true};
constexpr Range kFraction{0, true, 1, false};
constexpr Range kCoordinate{-kMaxLength, true, kMaxLength, true};
constexpr Range kPositiveOrInfinite{0, false, kInf, true, true};

constexpr std::array<ObstacleShape, 2> kShapes{ObstacleShape::Sphere, ObstacleShape::Cylinder};
constexpr std::array<AvoidanceMode, 3> kAvoidanceModes{AvoidanceMode::None, AvoidanceMode::Penalty,
                                                       AvoidanceMode::Constraints};
constexpr std::array<ContractionState, 2> kContractionStates{ContractionState::Nominal, ContractionState::Measured};
constexpr std::array<ObstacleMotion, 2> kObstacleMotions{ObstacleMotion::Predicted, ObstacleMotion::Static};
constexpr std::array<TurbulenceLevel, 5> kTurbulenceLevels{TurbulenceLevel::None, TurbulenceLevel::Light,
                                                           TurbulenceLevel::Moderate, TurbulenceLevel::Severe,
                                                           TurbulenceLevel::Explicit};
// A model error's fraction keeps the controllers' mass and inertia positive.
constexpr Range kModelError{-1, false, 1, false};
// Seeds are integers a double holds exactly.
constexpr double kMaxSeed = 9007199254740992.0;  // 2^53

enum class ErrorSign { Random, Fixed };
const char* toString(ErrorSign sign) { return sign == ErrorSign::Random ? "random" : "fixed"; }
constexpr std::array<ErrorSign, 2> kErrorSigns{ErrorSign::Random, ErrorSign::Fixed};

std::string formatNumber(double value) {
  return QByteArray::number(value, 'g', QLocale::FloatingPointShortest).toStdString();
}

// Empty when `value` is allowed.
std::string rangeProblem(double value, const Range& range) {
  if (range.infinityIsNull && value == kInf) return {};
  if (!std::isfinite(value)) return "must be a finite number (got " + formatNumber(value) + ")";
  const bool aboveMin = range.minInclusive ? value >= range.min : value > range.min;
  const bool belowMax = range.maxInclusive ? value <= range.max : value < range.max;
  if (aboveMin && belowMax) return {};
  const bool hasMin = range.min > -kInf, hasMax = range.max < kInf;
  std::string rule;
  if (hasMin && hasMax) {
    rule = std::string("must be in ") + (range.minInclusive ? "[" : "(") + formatNumber(range.min) + ", " +
           formatNumber(range.max) + (range.maxInclusive ? "]" : ")");
  } else if (hasMin) {
    rule = std::string("must be ") + (range.minInclusive ? ">= " : "> ") + formatNumber(range.min);
  } else {
    rule = std::string("must be ") + (range.maxInclusive ? "<= " : "< ") + formatNumber(range.max);
  }
  return rule + " (got " + formatNumber(value) + ")";
}

// JSON escaping keeps a message on one line whatever the file contains.
std::string quoted(const QString& text) {
  constexpr int kMaxShown = 40;
  const QString shown = text.size() > kMaxShown ? text.left(kMaxShown) + QStringLiteral("...") : text;
  const QByteArray json = QJsonDocument(QJsonArray{shown}).toJson(QJsonDocument::Compact);
  return json.mid(1, json.size() - 2).toStdString();
}

std::string got(const QJsonValue& value) {
  switch (value.type()) {
    case QJsonValue::Null: return " (got null)";
    case QJsonValue::Bool: return value.toBool() ? " (got true)" : " (got false)";
    case QJsonValue::Double: return " (got " + formatNumber(value.toDouble()) + ")";
    case QJsonValue::String: return " (got the string " + quoted(value.toString()) + ")";
    case QJsonValue::Array: {
      const auto size = value.toArray().size();
      return size == 0 ? " (got an empty array)" : " (got an array of " + std::to_string(size) + ")";
    }
    case QJsonValue::Object: return " (got an object)";
    case QJsonValue::Undefined: break;
  }
  return {};
}

// One step of a field path: an object member or an array element.
struct Key {
  Key(const char* memberName) : name(memberName) {}
  Key(std::size_t elementIndex) : index(elementIndex) {}
  const char* name = nullptr;
  std::size_t index = 0;
};

void appendToPath(std::string& path, const Key& key) {
  if (key.name == nullptr) {
    path += "[" + std::to_string(key.index) + "]";
    return;
  }
  if (!path.empty()) path += '.';
  path += key.name;
}

// The format is described once, by describeScenario(); a visitor gives that description a
// meaning: read a file, check an in-memory scenario, or write a file. Members are visited in
// the order they are written, which is also the order they are read (whatever their order in
// the file) so that a rule can rely on the fields visited before it.
class Visitor {
 public:
  virtual ~Visitor() = default;
  virtual void header() = 0;
  virtual void object(Key key, const std::function<void()>& members) = 0;
  // `resize` is called before the elements are visited when a file dictates the length.
  virtual void array(Key key, std::size_t size, const std::function<void(std::size_t)>& resize,
                     const std::function<void(std::size_t)>& element) = 0;
  virtual void number(Key key, double& value, const Range& range) = 0;
  // A fixed-length array of numbers.
  virtual void numbers(Key key, double* values, int count, const Range& range) = 0;
  // Returns true when it assigned `index` from a file.
  virtual bool choice(Key key, int& index, const std::vector<const char*>& names, const char* noun) = 0;
  // A rule beyond the range of one number; `problem` explains it at `key`.
  virtual void require(bool holds, Key key, const std::string& problem) = 0;
};

template <int N>
void numbers(Visitor& v, Key key, Eigen::Matrix<double, N, 1>& value, const Range& range) {
  v.numbers(key, value.data(), N, range);
}

template <class T, class VisitElement>
void list(Visitor& v, Key key, std::vector<T>& items, VisitElement visitElement) {
  v.array(
      key, items.size(), [&items](std::size_t size) { items.resize(size); },
      [&](std::size_t i) { visitElement(i, items[i]); });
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

void length(Visitor& v, Key key, double& value, const Range& range) {
  v.number(key, value, range);
  v.require(std::abs(value) <= kMaxLength, key,
            "must be <= " + formatNumber(kMaxLength) + " m (got " + formatNumber(value) + ")");
}

void bounds(Visitor& v, const char* minKey, Vec3& lower, const char* maxKey, Vec3& upper) {
  numbers(v, minKey, lower, kAny);
  numbers(v, maxKey, upper, kAny);
  for (int i = 0; i < 3; ++i) {
    v.require(lower[i] <= upper[i], minKey,
              std::string("must not exceed ") + maxKey + " (component " + std::to_string(i) + ": " +
                  formatNumber(lower[i]) + " > " + formatNumber(upper[i]) + ")");
  }
}

void horizon(Visitor& v, double& value, double sampleTime) {
  v.number("horizon", value, kPositive);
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
  numbers(v, "center", o.center, kCoordinate);
  length(v, "radius", o.radius, kPositive);
  numbers(v, "velocity", o.velocity, kCoordinate);
  v.object("penalty", [&] {
    v.number("K", o.penaltyK, kNonNegative);
    numbers(v, "Q", o.penaltyQ, kNonNegative);
  });
  v.object("constraint", [&] {
    numbers(v, "P", o.constraintP, kNonNegative);
    v.require(o.constraintP.maxCoeff() > 0, "P", "needs an entry > 0 (with P = 0 the constraint can never hold)");
  });
}

void describeWind(Visitor& v, WindParams& w) {
  numbers(v, "mean", w.mean, kCoordinate);
  choice(v, "turbulence", w.turbulence, kTurbulenceLevels, "turbulence level");
  numbers(v, "sigma", w.sigma, kNonNegative);
  numbers(v, "length", w.length, kPositive);
  for (int i = 0; i < 3; ++i) {
    v.require(w.length[i] <= kMaxLength, "length",
              "must be <= " + formatNumber(kMaxLength) + " m (got " + formatNumber(w.length[i]) + ")");
  }
  length(v, "altitude", w.altitude, kNonNegative);
  list(v, "gusts", w.gusts, [&](std::size_t i, Gust& g) {
    v.object(i, [&] {
      v.number("start", g.start, kNonNegative);
      v.number("duration", g.duration, kPositive);
      numbers(v, "amplitude", g.amplitude, kCoordinate);
    });
  });
}

// The uncertain world (environment.hpp); every key absent is the ideal world.
void describeUncertainty(Visitor& v, Scenario& s) {
  v.object("environment", [&] {
    double seed = static_cast<double>(s.environment.seed);
    v.number("seed", seed, kNonNegative);
    v.require(seed == std::floor(seed) && seed <= kMaxSeed, "seed",
              "must be an integer in [0, 2^53] (got " + formatNumber(seed) + ")");
    s.environment.seed = static_cast<std::uint64_t>(seed);
    v.object("wind", [&] { describeWind(v, s.environment.wind); });
  });
  v.object("sensors", [&] {
    v.number("position_sigma", s.sensors.positionSigma, kNonNegative);
    v.number("velocity_sigma", s.sensors.velocitySigma, kNonNegative);
    v.number("attitude_sigma", s.sensors.attitudeSigma, kNonNegative);
    v.number("rate_sigma", s.sensors.rateSigma, kNonNegative);
  });
  v.object("model_error", [&] {
    ModelErrorParams& e = s.modelError;
    ErrorSign sign = e.randomSign ? ErrorSign::Random : ErrorSign::Fixed;
    choice(v, "sign", sign, kErrorSigns, "sign");
    e.randomSign = sign == ErrorSign::Random;
    const Range magnitude = e.randomSign ? Range{0, true, 1, false} : kModelError;
    v.number("mass", e.mass, magnitude);
    numbers(v, "inertia", e.inertia, magnitude);
  });
}

void describeScenario(Visitor& v, Scenario& s) {
  v.header();
  v.object("vehicle", [&] {
    v.number("mass", s.vehicle.mass, kPositive);
    numbers(v, "inertia", s.vehicle.inertia, kPositive);
    v.number("gravity", s.vehicle.gravity, kNonNegative);
    numbers(v, "drag", s.vehicle.drag, kNonNegative);
    v.number("thrust_max", s.vehicle.thrustMax, kPositiveOrInfinite);
    numbers(v, "torque_max", s.vehicle.torqueMax, kPositiveOrInfinite);
  });
  v.object("reference", [&] {
    std::vector<Vec3>& waypoints = s.reference.waypoints;
    list(v, "waypoints", waypoints, [&](std::size_t i, Vec3& point) {
      numbers(v, i, point, kCoordinate);
      if (i > 0) {
        v.require(point != waypoints[i - 1], i,
                  "repeats waypoints[" + std::to_string(i - 1) + "] (zero-length segment)");
      }
    });
    v.require(waypoints.size() >= 2, "waypoints",
              "need at least 2 waypoints (got " + std::to_string(waypoints.size()) + ")");
    v.number("speed", s.reference.speed, kPositive);
    v.number("yaw", s.reference.yaw, kAny);
  });
  list(v, "obstacles", s.obstacles, [&](std::size_t i, Obstacle& o) { v.object(i, [&] { describeObstacle(v, o); }); });
  choice(v, "avoidance", s.avoidance, kAvoidanceModes, "avoidance mode");
  v.number("sample_time", s.sampleTime, kPositive);
  v.number("duration", s.duration, kPositive);
  v.require(s.duration / s.sampleTime <= kMaxRunSamples, "duration",
            "must be at most " + formatNumber(kMaxRunSamples) + " samples (got " + formatNumber(s.duration) +
                " s at sample_time " + formatNumber(s.sampleTime) + ")");
  v.number("detection_range", s.detectionRange, kPositiveOrInfinite);
  v.object("position_mpc", [&] {
    PositionMpcParams& p = s.positionMpc;
    v.number("k1", p.k1, kPositive);
    horizon(v, p.horizon, s.sampleTime);
    numbers(v, "Q", p.Q, kNonNegative);
    numbers(v, "S", p.S, kPositive);  // S must be positive definite
    v.number("alpha", p.alpha, kFraction);
    bounds(v, "u_min", p.uMin, "u_max", p.uMax);
    v.number("epsilon", p.epsilon, kPositive);
    length(v, "safety_margin", p.safetyMargin, kNonNegative);
    choice(v, "contraction_state", p.contractionState, kContractionStates, "contraction state");
    choice(v, "obstacle_motion", p.obstacleMotion, kObstacleMotions, "obstacle motion");
  });
  v.object("attitude_mpc", [&] {
    AttitudeMpcParams& p = s.attitudeMpc;
    v.number("lambda", p.lambda, kPositive);
    horizon(v, p.horizon, s.sampleTime);
    numbers(v, "Q", p.Q, kNonNegative);
    numbers(v, "S", p.S, kPositive);
    v.number("alpha", p.alpha, kFraction);
    bounds(v, "gamma_min", p.gammaMin, "gamma_max", p.gammaMax);
  });
  describeUncertainty(v, s);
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
  void number(Key key, double& value, const Range& range) override {
    if (const std::string problem = rangeProblem(value, range); !problem.empty()) fail(key, problem);
  }
  void numbers(Key key, double* values, int count, const Range& range) override {
    for (int i = 0; i < count; ++i) {
      if (const std::string problem = rangeProblem(values[i], range); !problem.empty()) {
        failElement(key, static_cast<std::size_t>(i), problem);
      }
    }
  }
  bool choice(Key, int&, const std::vector<const char*>&, const char*) override { return false; }
  void require(bool holds, Key key, const std::string& problem) override {
    if (!holds) fail(key, problem);
  }

 protected:
  std::string pathTo(Key key) const {
    std::string path;
    for (const Key& step : path_) appendToPath(path, step);
    appendToPath(path, key);
    return path;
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

  void number(Key key, double& value, const Range& range) override {
    const QJsonValue json = take(key);
    if (json.isDouble()) {
      value = json.toDouble();
    } else if (json.isNull() && range.infinityIsNull) {
      value = kInf;
    } else if (!json.isUndefined()) {
      fail(key, std::string("expected a number") + (range.infinityIsNull ? " or null" : "") + got(json));
    }
    Checker::number(key, value, range);
  }

  void numbers(Key key, double* values, int count, const Range& range) override {
    const QJsonValue json = take(key);
    if (!json.isUndefined()) {
      const QJsonArray items = json.toArray();
      if (!json.isArray() || items.size() != count) {
        fail(key, "expected an array of " + std::to_string(count) + " numbers" + got(json));
      }
      for (int i = 0; i < count; ++i) {
        if (items[i].isNull() && range.infinityIsNull) {
          values[i] = kInf;
          continue;
        }
        if (!items[i].isDouble()) {
          failElement(key, static_cast<std::size_t>(i),
                      std::string("expected a number") + (range.infinityIsNull ? " or null" : "") + got(items[i]));
        }
        values[i] = items[i].toDouble();
      }
    }
    Checker::numbers(key, values, count, range);
  }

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
  void number(Key key, double& value, const Range&) override {
    item(key);
    appendNumber(value);
  }
  void numbers(Key key, double* values, int count, const Range&) override {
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
  std::string path;
  for (const Level& level : levels) {
    if (!level.isObject) {
      appendToPath(path, level.index);
    } else if (!level.key.empty()) {
      appendToPath(path, level.key.c_str());
    }
  }
  return path;
}

std::string syntaxError(const QByteArray& text, const QJsonParseError& error) {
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
    if (last > first) token = " " + quoted(QString::fromLatin1(text.mid(first, last - first)));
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

ScenarioLoadResult parseBytesUnchecked(const QByteArray& text) {
  ScenarioLoadResult result;
  if (text.trimmed().isEmpty()) {
    result.error = "empty document (expected a JSON object)";
    return result;
  }
  QJsonParseError parseError;
  const QJsonDocument document = QJsonDocument::fromJson(text, &parseError);
  if (parseError.error != QJsonParseError::NoError) {
    result.error = syntaxError(text, parseError);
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

// Messages quote keys and text from the file, which may hold line breaks or other control
// characters: escaped, so that every error and warning stays one line (the fuzzer found this).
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
