// Validating access to a parsed JSON document that knows where it is.
//
// Every value read through a JsonCursor is checked (present, of the right type, finite, in
// range) and any failure throws anfis::Error whose `where` is "<source>: <JSON pointer>", e.g.
// "models/plant/ttilp.json: /drain_area_cm2/2". Unknown keys are rejected so that a typo in a
// configuration never passes silently.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace anfis {

class JsonCursor {
 public:
  // Parses `text`; a syntax error names source and byte position.
  static JsonCursor Parse(const std::string& text, const std::string& source);
  // Reads and parses a file; `source` is the path.
  static JsonCursor ParseFile(const std::string& path);

  const std::string& source() const { return source_; }
  // The JSON pointer of this value ("" for the root).
  const std::string& path() const { return path_; }
  // "<source>: <path>" (or just source at the root): the `where` of errors about this value.
  std::string where() const;
  const nlohmann::json& raw() const { return *value_; }

  // Objects.
  bool Has(const std::string& key) const;
  JsonCursor operator[](const std::string& key) const;  // required member
  void RequireObject() const;
  // Throws on any member whose name is not listed.
  void RejectUnknownKeys(std::initializer_list<const char*> known) const;

  // Arrays.
  size_t Size() const;  // requires an array
  JsonCursor operator[](size_t index) const;

  // Scalars.
  double Number() const;  // finite number
  double NumberInRange(double lo, double hi) const;
  double PositiveNumber() const;     // finite and > 0
  double NonNegativeNumber() const;  // finite and >= 0
  long long Integer() const;
  long long IntegerInRange(long long lo, long long hi) const;
  bool Bool() const;
  std::string String() const;
  // A string that must be one of `choices`.
  std::string Choice(std::initializer_list<const char*> choices) const;
  std::string Choice(const std::vector<std::string>& choices) const;
  std::vector<double> NumberArray(size_t expected_size) const;  // 0 = any size

  // Conveniences for optional members with defaults.
  double NumberOr(const std::string& key, double fallback) const;
  bool BoolOr(const std::string& key, bool fallback) const;
  std::string StringOr(const std::string& key, const std::string& fallback) const;

  [[noreturn]] void Fail(const std::string& what) const;

 private:
  JsonCursor(std::shared_ptr<const nlohmann::json> root, const nlohmann::json* value,
             std::string source, std::string path)
      : root_(std::move(root)), value_(value), source_(std::move(source)), path_(std::move(path)) {}

  std::shared_ptr<const nlohmann::json> root_;  // keeps the document alive
  const nlohmann::json* value_;
  std::string source_;
  std::string path_;
};

// A key as a JSON pointer token (RFC 6901: '~' -> "~0", '/' -> "~1").
std::string JsonPointerToken(const std::string& key);

// Serialises deterministically: two-space indent, keys in the order the writer inserted them,
// doubles in the shortest form that parses back to the same bits (never more than max_digits10
// significant digits), a final newline.
std::string DumpJson(const nlohmann::ordered_json& value);

}  // namespace anfis
