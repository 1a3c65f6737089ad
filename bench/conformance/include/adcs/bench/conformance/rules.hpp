#pragma once
// The conformance rules: one per ICD requirement, each with a stable ID (ICD-001 ..), the target(s) it
// applies to, the ICD section it checks and a pure check over the recorded Trace. docs/icd.md
// "Conformance rules" lists the same table (what is checked, pass criterion).
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "adcs/bench/conformance/trace.hpp"

namespace adcs::bench::conformance {

// Skip: the rule could not be judged (a recorded log without the stimulus it needs, a timing rule on a
// lock-step log, nothing of the kind in the trace); never a pass.
enum class Verdict : std::uint8_t { Pass, Fail, ExpectedFail, UnexpectedPass, Skip };
std::string_view toString(Verdict v);  // PASS, FAIL, XFAIL, XPASS, SKIP
bool isFailure(Verdict v);             // Fail and UnexpectedPass fail the run

struct CheckResult {
  bool passed = false;
  std::string detail;  // evidence: what was seen (first offending frame, counts)
  bool skipped = false;  // not judged (detail says why)
};

// What a rule needs to be judged on a recorded bus.log (passive mode, `conformance --log`).
enum class Passive : std::uint8_t {
  Judged,    // traffic alone: judged on any log
  RealTime,  // timing (deadlines, periods): judged only when the log's clock is real time
  Live,      // needs the suite's stimuli (NMT changes, SDO probes, injected frames, a pause): SKIP
};

struct Rule;
using CheckFn = CheckResult (*)(const Trace&, const Rule&);

struct Rule {
  std::string_view id;         // "ICD-001"
  bool fsw = false;            // applies to --target fsw
  bool plant = false;          // applies to --target plant
  std::string_view title;      // one line
  std::string_view reference;  // docs/icd.md section / CiA 301 clause
  CheckFn check = nullptr;
  Passive passive = Passive::Live;
  std::string_view needs;      // Live: the stimulus the suite sends (the SKIP reason)
};

std::span<const Rule> allRules();
const Rule* findRule(std::string_view id);
std::vector<const Rule*> rulesFor(Target t);

struct RuleResult {
  const Rule* rule = nullptr;
  Verdict verdict = Verdict::Fail;
  std::string detail;
};

// Evaluates every rule of trace.target. `expectedFailures`: rule IDs known to fail (documented in
// docs/icd.md); they report XFAIL when they fail and XPASS (a failure: the mark is stale) when they pass.
std::vector<RuleResult> evaluate(const Trace& trace, const std::set<std::string, std::less<>>& expectedFailures = {});

}  // namespace adcs::bench::conformance
