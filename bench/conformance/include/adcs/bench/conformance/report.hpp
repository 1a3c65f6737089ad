#pragma once
// The conformance report: a per-requirement pass/fail table for the terminal and JUnit XML for CI
// (one <testsuite> per target, one <testcase> per rule; FAIL and XPASS are <failure>, XFAIL and SKIP are
// <skipped>). `source` names what was checked: the bus URI of a live run, or "log FILE" in passive mode.
#include <string>
#include <vector>

#include "adcs/bench/conformance/rules.hpp"

namespace adcs::bench::conformance {

struct Summary {
  std::size_t passed = 0, failed = 0, expectedFail = 0, unexpectedPass = 0, skipped = 0;
  bool ok() const { return failed == 0 && unexpectedPass == 0; }
};
Summary summarize(const std::vector<RuleResult>& results);

std::string formatTable(Target target, const std::string& source, const std::vector<RuleResult>& results);
std::string junitXml(Target target, const std::string& source, const std::vector<RuleResult>& results, double duration_s);
std::string xmlEscape(std::string_view s);

}  // namespace adcs::bench::conformance
