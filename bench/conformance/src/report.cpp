#include "adcs/bench/conformance/report.hpp"

#include <fmt/format.h>

namespace adcs::bench::conformance {

Summary summarize(const std::vector<RuleResult>& results) {
  Summary s;
  for (const auto& r : results) {
    switch (r.verdict) {
      case Verdict::Pass: ++s.passed; break;
      case Verdict::Fail: ++s.failed; break;
      case Verdict::ExpectedFail: ++s.expectedFail; break;
      case Verdict::UnexpectedPass: ++s.unexpectedPass; break;
      case Verdict::Skip: ++s.skipped; break;
    }
  }
  return s;
}

std::string formatTable(Target target, const std::string& source, const std::vector<RuleResult>& results) {
  std::string out = fmt::format("conformance of the {} on {}\n", toString(target), source);
  out += fmt::format("{:<8} {:<5} {:<48} {}\n", "rule", "", "requirement", "evidence");
  for (const auto& r : results) {
    out += fmt::format("{:<8} {:<5} {:<48} {}\n", r.rule->id, toString(r.verdict), r.rule->title, r.detail);
  }
  const Summary s = summarize(results);
  out += fmt::format("{} rules: {} passed, {} failed, {} known failures (XFAIL), {} unexpected passes (XPASS)", results.size(),
                     s.passed, s.failed, s.expectedFail, s.unexpectedPass);
  out += s.skipped != 0 ? fmt::format(", {} not judged (SKIP)\n", s.skipped) : std::string("\n");
  return out;
}

std::string xmlEscape(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') o += ' ';
        else o += c;
    }
  }
  return o;
}

std::string junitXml(Target target, const std::string& source, const std::vector<RuleResult>& results, double duration_s) {
  const Summary s = summarize(results);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += fmt::format("<testsuites name=\"adcs-conformance\" tests=\"{}\" failures=\"{}\" skipped=\"{}\" time=\"{:.3f}\">\n",
                     results.size(), s.failed + s.unexpectedPass, s.expectedFail + s.skipped, duration_s);
  out += fmt::format("  <testsuite name=\"conformance.{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"{}\" time=\"{:.3f}\">\n",
                     toString(target), results.size(), s.failed + s.unexpectedPass, s.expectedFail + s.skipped, duration_s);
  out += fmt::format("    <properties><property name=\"source\" value=\"{}\"/></properties>\n", xmlEscape(source));
  for (const auto& r : results) {
    out += fmt::format("    <testcase classname=\"conformance.{}\" name=\"{} {}\">", toString(target), r.rule->id, xmlEscape(r.rule->title));
    const std::string msg = xmlEscape(r.detail);
    switch (r.verdict) {
      case Verdict::Pass: out += fmt::format("<system-out>{}</system-out>", msg); break;
      case Verdict::Fail: out += fmt::format("<failure message=\"{}\">{}</failure>", msg, xmlEscape(r.rule->reference)); break;
      case Verdict::ExpectedFail: out += fmt::format("<skipped message=\"known failure (docs/icd.md): {}\"/>", msg); break;
      case Verdict::Skip: out += fmt::format("<skipped message=\"not judged: {}\"/>", msg); break;
      case Verdict::UnexpectedPass:
        out += fmt::format("<failure message=\"XPASS: marked known-failing but passed: {}\">remove the mark</failure>", msg);
        break;
    }
    out += "</testcase>\n";
  }
  out += "  </testsuite>\n</testsuites>\n";
  return out;
}

}  // namespace adcs::bench::conformance
