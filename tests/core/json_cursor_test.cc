// Validated JSON access with JSON-pointer error places, and deterministic dumps
// (core/include/anfis/core/util/json_cursor.h).
#include "anfis/core/util/json_cursor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "anfis/core/util/error.h"
#include "anfis/core/util/random.h"
#include "support/expect_error.h"

namespace anfis {
namespace {

JsonCursor Doc(const std::string& text) { return JsonCursor::Parse(text, "cfg.json"); }

using test::ExpectError;

TEST(JsonCursor, ReadsValidValues) {
  const JsonCursor j = Doc(R"({"x": 1.5, "n": 3, "f": 3.0, "b": true, "s": "hi",
                               "v": [1, 2.5, -3], "o": {"k": "a"}})");
  EXPECT_EQ(j["x"].Number(), 1.5);
  EXPECT_EQ(j["n"].Integer(), 3);
  EXPECT_EQ(j["f"].Integer(), 3);  // an integral float is an integer
  EXPECT_EQ(j["n"].Number(), 3.0);
  EXPECT_TRUE(j["b"].Bool());
  EXPECT_EQ(j["s"].String(), "hi");
  EXPECT_EQ(j["v"].NumberArray(3), (std::vector<double>{1, 2.5, -3}));
  EXPECT_EQ(j["v"].Size(), 3u);
  EXPECT_EQ(j["o"]["k"].Choice({"a", "b"}), "a");
  EXPECT_TRUE(j.Has("x"));
  EXPECT_FALSE(j.Has("y"));
  EXPECT_EQ(j["o"]["k"].path(), "/o/k");
  EXPECT_EQ(j["o"]["k"].where(), "cfg.json: /o/k");
  EXPECT_EQ(j.where(), "cfg.json: (root)");
}

TEST(JsonCursor, MissingField) {
  const JsonCursor j = Doc(R"({"a": {"b": 1}})");
  ExpectError([&] { j["a"]["c"].Number(); }, "cfg.json: /a/c", "missing required field");
  ExpectError([&] { j["z"]; }, "cfg.json: /z", "missing");
}

TEST(JsonCursor, WrongType) {
  const JsonCursor j = Doc(R"({"s": "1.5", "n": 2, "a": [1], "o": {}, "x": 2.5, "z": null})");
  ExpectError([&] { j["s"].Number(); }, "cfg.json: /s", "expected a number, found string");
  ExpectError([&] { j["n"].String(); }, "cfg.json: /n", "expected a string, found number");
  ExpectError([&] { j["n"].Bool(); }, "cfg.json: /n", "expected a boolean");
  ExpectError([&] { j["o"].Size(); }, "cfg.json: /o", "expected an array, found object");
  ExpectError([&] { j["a"]["k"]; }, "cfg.json: /a", "expected an object, found array");
  ExpectError([&] { j["x"].Integer(); }, "cfg.json: /x", "expected an integer");
  ExpectError([&] { j["z"].Number(); }, "cfg.json: /z", "found null");
  ExpectError([&] { j["a"].NumberArray(2); }, "cfg.json: /a", "expected 2 numbers, found 1");
}

TEST(JsonCursor, OutOfRange) {
  const JsonCursor j = Doc(R"({"p": 1.5, "z": 0, "m": -1e-9, "i": 7, "c": "maybe"})");
  ExpectError([&] { j["p"].NumberInRange(0, 1); }, "cfg.json: /p", "outside [0, 1]");
  EXPECT_EQ(j["p"].NumberInRange(1.5, 1.5), 1.5);  // bounds are inclusive
  ExpectError([&] { j["z"].PositiveNumber(); }, "cfg.json: /z", "must be > 0");
  ExpectError([&] { j["m"].NonNegativeNumber(); }, "cfg.json: /m", "must be >= 0");
  EXPECT_EQ(j["z"].NonNegativeNumber(), 0.0);
  ExpectError([&] { j["i"].IntegerInRange(1, 6); }, "cfg.json: /i", "outside [1, 6]");
  EXPECT_EQ(j["i"].IntegerInRange(7, 7), 7);
  ExpectError(
      [&] {
        j["c"].Choice({"yes", "no"});
      },
      "cfg.json: /c", "\"maybe\" is not one of \"yes\", \"no\"");
}

TEST(JsonCursor, UnknownKey) {
  const JsonCursor j = Doc(R"({"alpha": 1, "btea": 2})");
  ExpectError(
      [&] {
        j.RejectUnknownKeys({"alpha", "beta"});
      },
      "cfg.json: /btea", "unknown field (expected one of: alpha, beta)");
  const JsonCursor k = Doc(R"({"outer": {"ok": 1, "typo": 2}})");
  ExpectError([&] { k["outer"].RejectUnknownKeys({"ok"}); }, "cfg.json: /outer/typo",
              "unknown field");
  Doc(R"({"alpha": 1})").RejectUnknownKeys({"alpha", "beta"});  // no throw
}

TEST(JsonCursor, NestedArrayPath) {
  const JsonCursor j = Doc(R"({"a": [{"b": 1}, {"b": 2}, {"b": "three"}]})");
  EXPECT_EQ(j["a"][1]["b"].Number(), 2.0);
  ExpectError([&] { j["a"][2]["b"].Number(); }, "cfg.json: /a/2/b", "expected a number");
  ExpectError([&] { j["a"][3]; }, "cfg.json: /a/3", "index out of range");
  ExpectError([&] { j["a"][0]["c"]; }, "cfg.json: /a/0/c", "missing");
  const JsonCursor m = Doc(R"({"m": [[1, 2], [3, "x"]]})");
  ExpectError([&] { m["m"][1].NumberArray(2); }, "cfg.json: /m/1/1", "expected a number");
}

TEST(JsonCursor, KeysAreEscapedInPaths) {
  // RFC 6901: '~' is written "~0" and '/' is written "~1".
  const JsonCursor j = Doc(R"({"a/b": {"m~n": "x"}})");
  ExpectError([&] { j["a/b"]["m~n"].Number(); }, "cfg.json: /a~1b/m~0n", "expected a number");
}

TEST(JsonCursor, SyntaxErrorNamesLineAndColumn) {
  // The offending character is 'x': line 3, character 8.
  ExpectError([] { Doc("{\n  \"a\": 1,\n  \"b\": x\n}\n"); }, "cfg.json:3:8", "invalid JSON");
  // A stray closing brace at line 1, character 9.
  ExpectError([] { Doc("{\"a\": 1}}"); }, "cfg.json:1:9", "invalid JSON");
  // Unexpected end of input: just past the last character.
  ExpectError([] { Doc("[1, 2"); }, "cfg.json:1:6", "invalid JSON");
  ExpectError([] { Doc(""); }, "cfg.json:1:1", "invalid JSON");
}

TEST(JsonCursor, NumberTooLargeForADoubleIsAnError) {
  // Must surface as anfis::Error, not as a library exception that escapes the CLI's handler.
  bool anfis_error = false;
  try {
    Doc(R"({"a": 1e400})")["a"].Number();
  } catch (const Error&) {
    anfis_error = true;
  } catch (...) {
  }
  EXPECT_TRUE(anfis_error);
}

TEST(JsonCursor, DefaultsForOptionalMembers) {
  const JsonCursor j = Doc(R"({"x": 2, "b": false, "s": "v", "bad": "2"})");
  EXPECT_EQ(j.NumberOr("x", 9), 2.0);
  EXPECT_EQ(j.NumberOr("y", 9), 9.0);
  EXPECT_FALSE(j.BoolOr("b", true));
  EXPECT_TRUE(j.BoolOr("c", true));
  EXPECT_EQ(j.StringOr("s", "d"), "v");
  EXPECT_EQ(j.StringOr("t", "d"), "d");
  // Present but of the wrong type is an error, never the default.
  ExpectError([&] { j.NumberOr("bad", 1); }, "cfg.json: /bad", "expected a number");
}

TEST(JsonCursor, FailNamesThisValue) {
  const JsonCursor j = Doc(R"({"k": [0, 5]})");
  ExpectError([&] { j["k"][1].Fail("too big"); }, "cfg.json: /k/1", "too big");
}

TEST(JsonCursor, MissingFileNamesThePath) {
  ExpectError([] { JsonCursor::ParseFile("no/such/file.json"); }, "no/such/file.json",
              "cannot open");
}

TEST(DumpJson, KeyOrderIndentAndFinalNewline) {
  nlohmann::ordered_json j;
  j["zeta"] = 1;
  j["alpha"] = 0.1;
  j["list"] = {1, 2};
  EXPECT_EQ(DumpJson(j),
            "{\n  \"zeta\": 1,\n  \"alpha\": 0.1,\n  \"list\": [\n    1,\n    2\n  ]\n}\n");
}

TEST(DumpJson, DoublesRoundTripBitIdentically) {
  Random random(3);
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  std::vector<double> values = {0.1,       1.0 / 3.0, 5e-324, std::numeric_limits<double>::max(),
                                -2.5e-300, 123456.789};
  for (int i = 0; i < 500; ++i) {
    double v;
    do {
      const std::uint64_t bits = random.NextU64();
      std::memcpy(&v, &bits, sizeof v);
    } while (!std::isfinite(v));
    values.push_back(v);
  }
  for (double v : values) j.push_back(v);
  const std::string text = DumpJson(j);
  const JsonCursor back = JsonCursor::Parse(text, "dump");
  ASSERT_EQ(back.Size(), values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    const double r = back[i].Number();
    EXPECT_EQ(std::memcmp(&r, &values[i], sizeof r), 0) << values[i];
  }
  // Shortest form: 0.1 is written as 0.1, not 0.10000000000000001.
  EXPECT_NE(text.find("\n  0.1,\n"), std::string::npos);
  EXPECT_EQ(DumpJson(j), text);
}

}  // namespace
}  // namespace anfis
