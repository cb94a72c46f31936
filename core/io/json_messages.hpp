#pragma once
// The wording of the scenario loader's messages about the JSON text itself: what a value is,
// where a syntax error is (line, column and field path) and one-line escaping.
#include <string>

#include <QByteArray>
#include <QJsonParseError>
#include <QJsonValue>
#include <QString>

namespace mpc {

// `text` as a JSON string literal, cut to 40 characters: one line whatever it holds.
std::string quotedText(const QString& text);
// " (got 3)", " (got the string \"8\")", " (got an array of 2)", ...; empty for undefined.
std::string describeJsonValue(const QJsonValue& value);
// Appends ".name" (or "name" to an empty path) or "[index]".
void appendMember(std::string& path, const char* name);
void appendIndex(std::string& path, std::size_t index);
// "reference.waypoints[2]: JSON syntax error at line 4, column 9 (offset 61): ..."
std::string syntaxErrorMessage(const QByteArray& text, const QJsonParseError& error);
// "the file is UTF-16 text; save it as UTF-8" for text that is not UTF-8 at all, else "".
std::string encodingProblem(const QByteArray& text);
// Control characters escaped (\n, \t, \x01), so that every error and warning is one line.
std::string oneLine(const std::string& message);

}  // namespace mpc
