#include <gtest/gtest.h>

#include <cmath>

#include "adcs/bench/json_writer.hpp"
#include "adcs/bench/tools/json_merge.hpp"

namespace t = adcs::bench::tools;
using adcs::bench::Json;
using adcs::bench::JsonWriter;

namespace {
Json parsed(const std::string& text) { return Json::parse(text); }
}  // namespace

TEST(BenchJsonMerge, AppendsAndKeepsEveryOtherMemberAndItsPosition) {
  const std::string in = "{\n  \"scenario\": \"a}\\\"b\",\n  \"pointing\": {\"sunlit\": {\"ape\": [1, 2, {\"x\": null}]}},\n  \"n\": -1.5e-3\n}\n";
  auto out = t::mergeTopLevelMember(in, "error_metric", "{\"k\": 1}");
  ASSERT_TRUE(out) << out.error();
  const Json j = parsed(*out);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"scenario", "pointing", "n", "error_metric"}));
  EXPECT_EQ(j["scenario"], "a}\"b");
  EXPECT_EQ(j["pointing"], parsed("{\"sunlit\": {\"ape\": [1, 2, {\"x\": null}]}}"));
  EXPECT_EQ(j["n"].get<double>(), -1.5e-3);
  EXPECT_EQ(j["error_metric"]["k"], 1);
  EXPECT_EQ(out->back(), '\n');
}

TEST(BenchJsonMerge, ReplacesAnExistingMemberInPlace) {
  auto once = t::mergeTopLevelMember("{\"a\": 1, \"error_metric\": {\"old\": true}, \"b\": [2]}", "error_metric", "3");
  ASSERT_TRUE(once);
  EXPECT_EQ(*once, "{\n  \"a\": 1,\n  \"error_metric\": 3,\n  \"b\": [\n    2\n  ]\n}\n");
  auto twice = t::mergeTopLevelMember(*once, "error_metric", "3");
  ASSERT_TRUE(twice);
  EXPECT_EQ(*twice, *once);  // idempotent
}

TEST(BenchJsonMerge, EmptyDocumentBecomesAnObject) {
  auto out = t::mergeTopLevelMember("  \n", "k", "true");
  ASSERT_TRUE(out);
  EXPECT_EQ(*out, "{\n  \"k\": true\n}\n");
  auto empty = t::mergeTopLevelMember("{}", "k", "1");
  ASSERT_TRUE(empty);
  EXPECT_EQ(*empty, "{\n  \"k\": 1\n}\n");
}

TEST(BenchJsonMerge, InvalidDocumentsAreErrorsNotCrashes) {
  for (const char* bad : {"[1, 2]", "{\"a\": }", "{\"a\": [1, 2}", "{\"a\": \"x", "{\"a\": 1} trailing", "{\"a\" 1}", "{\"a\": 1,", "\"s\""}) {
    EXPECT_FALSE(t::mergeTopLevelMember(bad, "k", "1")) << bad;
  }
  EXPECT_FALSE(t::mergeTopLevelMember("{}", "k", "{not json"));
}

// The writer of every JSON file of the bench: member order as written, strings escaped, non-finite
// numbers null, invalid UTF-8 replaced instead of thrown (a failure text may hold any bytes).
TEST(BenchJsonWriter, OrderEscapesNullsAndBadBytes) {
  JsonWriter w;
  w.beginObject();
  w.value("z", 1.5).value("a", std::nan("")).value("text", "q\"\\\n\x01").value("none", std::optional<double>{});
  w.value("bad", std::string_view("\xff\xfe", 2));
  w.beginArray("list").value({}, std::uint64_t{3}).beginObject().value("k", true).endObject().endArray();
  w.raw("child", "{\"x\": 2}").raw("broken", "{").raw("empty", "");
  w.endObject();
  const std::string text = w.str();
  const Json j = parsed(text);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"z", "a", "text", "none", "bad", "list", "child", "broken", "empty"}));
  EXPECT_EQ(j["z"].get<double>(), 1.5);
  EXPECT_TRUE(j["a"].is_null());
  EXPECT_EQ(j["text"], "q\"\\\n\x01");
  EXPECT_TRUE(j["none"].is_null());
  EXPECT_TRUE(j["bad"].is_string());
  EXPECT_EQ(j["list"], parsed("[3, {\"k\": true}]"));
  EXPECT_EQ(j["child"]["x"], 2);
  EXPECT_TRUE(j["broken"].is_null());
  EXPECT_TRUE(j["empty"].is_null());
  EXPECT_NE(text.find("\"text\": \"q\\\"\\\\\\n\\u0001\""), std::string::npos) << text;
}
