#pragma once

// A small strict JSON (RFC 8259) reader and the number formatting of the scene writer.

#include <string>
#include <utility>
#include <vector>

namespace cyclik::internal {

struct JsonValue {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<JsonValue> array;
  std::vector<std::pair<std::string, JsonValue>> object;  // in document order, keys unique
  int line = 1;                                           // where the value starts
  int column = 1;

  /// The member `key` of an object, or null.
  const JsonValue* find(const std::string& key) const;
};

const char* jsonTypeName(JsonValue::Type type);

/// Parses a whole document: one value, surrounded by whitespace only. Nesting is limited to 64
/// levels; numbers must be finite doubles; strings are UTF-8 with JSON escapes; duplicate keys
/// are errors.
/// @throws cyclik::Error(source, "line L, column C", message)
JsonValue parseJson(const std::string& text, const std::string& source);

/// A double in the shortest form that reads back to the same value ("0.1", "1e-05", "3").
std::string formatJsonNumber(double value);

/// A string literal with the escapes JSON needs.
std::string formatJsonString(const std::string& value);

}  // namespace cyclik::internal
