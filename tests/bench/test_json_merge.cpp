#include <gtest/gtest.h>

#include <cmath>

#include "adcs/bench/tools/json_merge.hpp"

namespace t = adcs::bench::tools;

TEST(BenchJsonMerge, AppendsAndKeepsEveryOtherMemberVerbatim) {
  const std::string in = "{\n  \"scenario\": \"a}\\\"b\",\n  \"pointing\": {\"sunlit\": {\"ape\": [1, 2, {\"x\": null}]}},\n  \"n\": -1.5e-3\n}\n";
  auto out = t::mergeTopLevelMember(in, "error_metric", "{\"k\": 1}");
  ASSERT_TRUE(out) << out.error();
  EXPECT_EQ(*out,
            "{\n  \"scenario\": \"a}\\\"b\",\n  \"pointing\": {\"sunlit\": {\"ape\": [1, 2, {\"x\": null}]}},\n  \"n\": -1.5e-3,\n"
            "  \"error_metric\": {\"k\": 1}\n}\n");
}

TEST(BenchJsonMerge, ReplacesAnExistingMemberInPlace) {
  auto once = t::mergeTopLevelMember("{\"a\": 1, \"error_metric\": {\"old\": true}, \"b\": [2]}", "error_metric", "3");
  ASSERT_TRUE(once);
  EXPECT_EQ(*once, "{\n  \"a\": 1,\n  \"error_metric\": 3,\n  \"b\": [2]\n}\n");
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
  for (const char* bad : {"[1, 2]", "{\"a\": }", "{\"a\": [1, 2}", "{\"a\": \"x", "{\"a\": 1} trailing", "{\"a\" 1}", "{\"a\": 1,"}) {
    EXPECT_FALSE(t::mergeTopLevelMember(bad, "k", "1")) << bad;
  }
}

TEST(BenchJsonMerge, StringsAndNumbersAreEscaped) {
  EXPECT_EQ(t::jsonString("a\"b\\c\n\x01"), "\"a\\\"b\\\\c\\n\\u0001\"");
  EXPECT_EQ(t::jsonNumber(0.25), "0.25");
  EXPECT_EQ(t::jsonNumber(std::nan("")), "null");
}
