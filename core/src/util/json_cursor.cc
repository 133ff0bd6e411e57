#include "anfis/core/util/json_cursor.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"

namespace anfis {

namespace {

const char* TypeName(const nlohmann::json& v) { return v.type_name(); }

// nlohmann::json reports a number literal that overflows a double (1e999) as out_of_range 406,
// with neither a position nor a path, so this SAX pass runs only after such a failure and finds the
// JSON pointer and line of the literal.
class OverflowLocator : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit OverflowLocator(const std::string& text) : text_(text) {}

  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(number_integer_t) override { return Value(); }
  bool number_unsigned(number_unsigned_t) override { return Value(); }
  bool number_float(number_float_t, const string_t&) override { return Value(); }
  bool string(string_t&) override { return Value(); }
  bool binary(binary_t&) override { return Value(); }
  bool start_object(std::size_t) override {
    frames_.push_back(Frame{false, 0, ""});
    return true;
  }
  bool key(string_t& key) override {
    frames_.back().key = key;
    return true;
  }
  bool end_object() override { return EndContainer(); }
  bool start_array(std::size_t) override {
    frames_.push_back(Frame{true, 0, ""});
    return true;
  }
  bool end_array() override { return EndContainer(); }
  bool parse_error(std::size_t position, const std::string& token,
                   const nlohmann::detail::exception&) override {
    path_ = CurrentPath();
    token_ = token;
    line_ = 1;
    for (std::size_t i = 0; i < position && i < text_.size(); ++i) line_ += text_[i] == '\n';
    return false;
  }

  const std::string& path() const { return path_; }
  const std::string& token() const { return token_; }
  std::size_t line() const { return line_; }

 private:
  struct Frame {
    bool is_array;
    std::size_t index;
    std::string key;
  };

  bool Value() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().index;
    return true;
  }
  bool EndContainer() {
    frames_.pop_back();
    return Value();
  }
  std::string CurrentPath() const {
    std::string path;
    for (const Frame& f : frames_) {
      path += "/" + (f.is_array ? std::to_string(f.index) : JsonPointerToken(f.key));
    }
    return path;
  }

  const std::string& text_;
  std::vector<Frame> frames_;
  std::string path_;
  std::string token_;
  std::size_t line_ = 0;
};

}  // namespace

JsonCursor JsonCursor::Parse(const std::string& text, const std::string& source) {
  auto root = std::make_shared<nlohmann::json>();
  try {
    *root = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann reports a byte offset; turn it into line:column.
    size_t line = 1, column = 1;
    // e.byte counts from 1 and points at the offending character.
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw Error(source + ":" + std::to_string(line) + ":" + std::to_string(column), "invalid JSON");
  } catch (const nlohmann::json::out_of_range&) {
    OverflowLocator locator(text);
    nlohmann::json::sax_parse(text, &locator);
    throw Error(source + ": " + (locator.path().empty() ? "(root)" : locator.path()),
                "number " + locator.token() + " on line " + std::to_string(locator.line()) +
                    " is not a finite double");
  } catch (const nlohmann::json::exception& e) {
    throw Error(source, std::string("invalid JSON: ") + e.what());
  }
  const nlohmann::json* value = root.get();
  return JsonCursor(std::move(root), value, source, "");
}

JsonCursor JsonCursor::ParseFile(const std::string& path) { return Parse(ReadFile(path), path); }

std::string JsonCursor::where() const {
  return path_.empty() ? source_ + ": (root)" : source_ + ": " + path_;
}

void JsonCursor::Fail(const std::string& what) const { throw Error(where(), what); }

void JsonCursor::RequireObject() const {
  if (!value_->is_object()) Fail(std::string("expected an object, found ") + TypeName(*value_));
}

bool JsonCursor::Has(const std::string& key) const {
  RequireObject();
  return value_->contains(key);
}

JsonCursor JsonCursor::operator[](const std::string& key) const {
  RequireObject();
  const std::string child_path = path_ + "/" + JsonPointerToken(key);
  auto it = value_->find(key);
  if (it == value_->end()) throw Error(source_ + ": " + child_path, "missing required field");
  return JsonCursor(root_, &*it, source_, child_path);
}

void JsonCursor::RejectUnknownKeys(std::initializer_list<const char*> known) const {
  RequireObject();
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) {
      std::string list;
      for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      throw Error(source_ + ": " + path_ + "/" + JsonPointerToken(it.key()),
                  "unknown field (expected one of: " + list + ")");
    }
  }
}

size_t JsonCursor::Size() const {
  if (!value_->is_array()) Fail(std::string("expected an array, found ") + TypeName(*value_));
  return value_->size();
}

JsonCursor JsonCursor::operator[](size_t index) const {
  const size_t n = Size();
  const std::string child_path = path_ + "/" + std::to_string(index);
  if (index >= n) throw Error(source_ + ": " + child_path, "index out of range");
  return JsonCursor(root_, &(*value_)[index], source_, child_path);
}

double JsonCursor::Number() const {
  if (!value_->is_number()) Fail(std::string("expected a number, found ") + TypeName(*value_));
  const double v = value_->get<double>();
  if (!std::isfinite(v)) Fail("number is not finite");
  return v;
}

double JsonCursor::NumberInRange(double lo, double hi) const {
  const double v = Number();
  if (!(v >= lo && v <= hi)) {
    Fail(FormatMaxDigits(v) + " is outside [" + FormatMaxDigits(lo) + ", " + FormatMaxDigits(hi) +
         "]");
  }
  return v;
}

double JsonCursor::PositiveNumber() const {
  const double v = Number();
  if (!(v > 0)) Fail("must be > 0, found " + FormatMaxDigits(v));
  return v;
}

double JsonCursor::NonNegativeNumber() const {
  const double v = Number();
  if (!(v >= 0)) Fail("must be >= 0, found " + FormatMaxDigits(v));
  return v;
}

long long JsonCursor::Integer() const {
  if (value_->is_number_integer()) return value_->get<long long>();
  if (value_->is_number_float()) {
    const double v = value_->get<double>();
    if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 9.0e15) {
      return static_cast<long long>(v);
    }
  }
  Fail(std::string("expected an integer, found ") + TypeName(*value_));
}

long long JsonCursor::IntegerInRange(long long lo, long long hi) const {
  const long long v = Integer();
  if (v < lo || v > hi) {
    Fail(std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
         "]");
  }
  return v;
}

bool JsonCursor::Bool() const {
  if (!value_->is_boolean()) Fail(std::string("expected a boolean, found ") + TypeName(*value_));
  return value_->get<bool>();
}

std::string JsonCursor::String() const {
  if (!value_->is_string()) Fail(std::string("expected a string, found ") + TypeName(*value_));
  return value_->get<std::string>();
}

std::string JsonCursor::Choice(std::initializer_list<const char*> choices) const {
  return Choice(std::vector<std::string>(choices.begin(), choices.end()));
}

std::string JsonCursor::Choice(const std::vector<std::string>& choices) const {
  const std::string v = String();
  std::string list;
  for (const std::string& c : choices) {
    if (v == c) return v;
    list += (list.empty() ? "" : ", ") + std::string("\"") + c + "\"";
  }
  Fail("\"" + v + "\" is not one of " + list);
}

std::vector<double> JsonCursor::NumberArray(size_t expected_size) const {
  const size_t n = Size();
  if (expected_size != 0 && n != expected_size) {
    Fail("expected " + std::to_string(expected_size) + " numbers, found " + std::to_string(n));
  }
  std::vector<double> out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) out.push_back((*this)[i].Number());
  return out;
}

double JsonCursor::NumberOr(const std::string& key, double fallback) const {
  return Has(key) ? (*this)[key].Number() : fallback;
}

bool JsonCursor::BoolOr(const std::string& key, bool fallback) const {
  return Has(key) ? (*this)[key].Bool() : fallback;
}

std::string JsonCursor::StringOr(const std::string& key, const std::string& fallback) const {
  return Has(key) ? (*this)[key].String() : fallback;
}

std::string JsonPointerToken(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string DumpJson(const nlohmann::ordered_json& value) { return value.dump(2) + "\n"; }

}  // namespace anfis
