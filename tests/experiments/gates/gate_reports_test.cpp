// What `armtwin gates` writes besides its table: the JUnit report (read back with a small XML
// reader of its own), the JSON, and the baseline of every metric (its file, its comparison and the
// exit codes of --baseline / --update-baseline).
#include "experiments/gates/gate_reports.hpp"

#include "experiments/runner/run_config.hpp"
#include "experiments/scenario/scenario.hpp"
#include "sim/io/text_io.hpp"
#include "tests/experiments/gates/gates_cli.hpp"
#include "tests/support/test_files.hpp"
#include "tests/support/thrown.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

namespace armtwin::experiments::gates {
namespace {

using ::testing::HasSubstr;

std::string write(const std::string& name, const std::string& text) {
  return ::armtwin::test::write_test_file("gate_reports_test", name, text);
}
std::string path_of(const std::string& name) {
  return (::armtwin::test::test_dir("gate_reports_test") / name).string();
}

std::string short_scenario() {
  return write("rest.toml", ::armtwin::test::kRestShortScenario);
}

// --- A small XML reader: elements with attributes and text, entities decoded; it throws on a
// tag that does not close what is open, so a malformed report fails the test.
struct Element {
  std::string name, text;
  std::map<std::string, std::string> attr;
  std::vector<Element> children;
};

std::string decode(const std::string& s) {
  static const std::pair<const char*, char> kEntities[] = {
      {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}, {"&#39;", '\''}, {"&#10;", '\n'},
      {"&amp;", '&'}};
  std::string o;
  for (size_t i = 0; i < s.size();) {
    bool hit = false;
    for (const auto& [e, c] : kEntities) {
      const size_t n = std::string(e).size();
      if (s.compare(i, n, e) == 0) {
        o += c;
        i += n;
        hit = true;
        break;
      }
    }
    if (!hit) {
      if (s[i] == '&') throw std::runtime_error("unknown entity at " + s.substr(i, 8));
      o += s[i++];
    }
  }
  return o;
}

Element parse_xml(const std::string& x) {
  size_t i = x.find("?>");
  if (x.rfind("<?xml", 0) != 0 || i == std::string::npos) throw std::runtime_error("no prolog");
  i += 2;
  Element root;
  std::vector<Element*> open{&root};
  while (true) {
    const size_t lt = x.find('<', i);
    if (lt == std::string::npos) break;
    open.back()->text += decode(x.substr(i, lt - i));
    const size_t gt = x.find('>', lt);
    if (gt == std::string::npos) throw std::runtime_error("unclosed tag");
    std::string tag = x.substr(lt + 1, gt - lt - 1);
    i = gt + 1;
    if (tag[0] == '/') {
      if (open.size() < 2 || open.back()->name != tag.substr(1))
        throw std::runtime_error("</" + tag.substr(1) + "> closes nothing open");
      open.pop_back();
      continue;
    }
    const bool self_closing = tag.back() == '/';
    if (self_closing) tag.pop_back();
    Element e;
    size_t k = tag.find_first_of(" \n");
    e.name = tag.substr(0, k);
    while (k != std::string::npos && k < tag.size()) {
      const size_t eq = tag.find("=\"", k);
      if (eq == std::string::npos) break;
      const size_t start = tag.find_first_not_of(" \n", k);
      const size_t end = tag.find('"', eq + 2);
      if (end == std::string::npos) throw std::runtime_error("unclosed attribute");
      e.attr[tag.substr(start, eq - start)] = decode(tag.substr(eq + 2, end - eq - 2));
      k = end + 1;
    }
    open.back()->children.push_back(e);
    if (!self_closing) open.push_back(&open.back()->children.back());
  }
  if (open.size() != 1) throw std::runtime_error("<" + open.back()->name + "> never closed");
  if (root.children.size() != 1) throw std::runtime_error("not one root element");
  return root.children[0];
}

// GIVEN a gates file with a passing gate and a failing one whose `why` holds XML's special
// characters WHEN armtwin gates --junit runs THEN the report parses, has one testcase per gate
// with the run as classname, and the failed gate alone carries a failure naming value and why.
TEST(GatesJunit, GivenAPassingAndAFailingGateWhenWrittenAsJunitThenItReadsBackAsTheResults) {
  const std::string sc = short_scenario();
  const double rms = test::forearm_total_rms_deg(sc);
  const std::string gates =
      write("mixed.toml",
            test::passing_and_failing_gates(sc, rms, "\"half <the> error & \\\"more\\\"\""));
  const std::string xml_path = path_of("junit.xml");
  const std::string json_path = path_of("gates.json");
  std::string out, err;
  EXPECT_EQ(test::run_gates_cli({"gates", gates, "-q", "--junit", xml_path, "--json", json_path},
                                &out, &err),
            1);
  const Element suite = parse_xml(test::read_test_file(xml_path));
  EXPECT_EQ(suite.name, "testsuite");
  EXPECT_EQ(suite.attr.at("name"), "mixed");
  EXPECT_EQ(suite.attr.at("tests"), "2");
  EXPECT_EQ(suite.attr.at("failures"), "1");
  ASSERT_EQ(suite.children.size(), 2u);
  char t1[32], t2[32];
  std::snprintf(t1, sizeof t1, "%.6g", std::stod(std::to_string(rms * 2)));
  std::snprintf(t2, sizeof t2, "%.6g", std::stod(std::to_string(rms / 2)));
  const Element& pass = suite.children[0];
  const Element& fail = suite.children[1];
  EXPECT_EQ(pass.name, "testcase");
  EXPECT_EQ(pass.attr.at("classname"), "rest");  // the scenario file's stem
  EXPECT_EQ(pass.attr.at("name"), std::string("/nodes/forearm/after/total/rms_deg <= ") + t1);
  EXPECT_TRUE(pass.children.empty());
  EXPECT_EQ(fail.attr.at("name"), std::string("/nodes/forearm/after/total/rms_deg <= ") + t2);
  ASSERT_EQ(fail.children.size(), 1u);
  EXPECT_EQ(fail.children[0].name, "failure");
  char value[32];
  std::snprintf(value, sizeof value, "%.6g", rms);
  EXPECT_THAT(fail.children[0].attr.at("message"), HasSubstr(std::string("value ") + value));
  EXPECT_THAT(fail.children[0].attr.at("message"), HasSubstr("half <the> error & \"more\""));
  // Both gates read one run: each carries half its wall time, and the suite's time is their sum.
  const double time_pass = std::stod(pass.attr.at("time"));
  EXPECT_NEAR(time_pass, std::stod(fail.attr.at("time")), 1.5e-3);
  EXPECT_NEAR(std::stod(suite.attr.at("time")), 2 * time_pass, 2e-3);
  // The JSON holds the same two results.
  const auto j = nlohmann::json::parse(test::read_test_file(json_path));
  ASSERT_EQ(j["gates"].size(), 2u);
  EXPECT_TRUE(j["gates"][0]["passed"].get<bool>());
  EXPECT_FALSE(j["gates"][1]["passed"].get<bool>());
  EXPECT_DOUBLE_EQ(j["gates"][1]["value"].get<double>(), rms);
  EXPECT_EQ(j["failed"], 1);
}

// --- Baseline comparison on rows worked out by hand.
BaselineRow row(const std::string& metric, double v, std::optional<double> tol = std::nullopt) {
  return {"s", metric, v, tol, 0};
}

TEST(GatesBaseline, GivenRowsWithinAndBeyondTheirToleranceWhenComparedThenOnlyThoseBeyondAreListed) {
  // GIVEN a baseline and present values: equal; 1 + 5e-10 (inside the relative 1e-9: allowed
  // 1e-9 * 1.0000000005); 1 + 2e-9 (outside); 10 -> 10.4 with a row tolerance of 0.5 (inside);
  // 10 -> 10.6 with 0.5 (outside); NaN -> NaN (equal); a metric gone and one new
  const std::vector<BaselineRow> base = {row("/a", 1.0),        row("/b", 1.0),
                                         row("/c", 1.0),        row("/d", 10.0, 0.5),
                                         row("/e", 10.0, 0.5),  row("/f", std::nan("")),
                                         row("/gone", 3.0)};
  const std::vector<BaselineRow> now = {row("/a", 1.0),       row("/b", 1.0 + 5e-10),
                                        row("/c", 1.0 + 2e-9), row("/d", 10.4),
                                        row("/e", 10.6),      row("/f", std::nan("")),
                                        row("/new", 7.0)};
  // WHEN compared at the default relative tolerance
  const auto ch = compare_baseline(base, now, kBaselineRelativeTolerance);
  // THEN /c, /e, /gone and /new, in that order
  ASSERT_EQ(ch.size(), 4u);
  EXPECT_EQ(ch[0].metric, "/c");
  EXPECT_NEAR(ch[0].allowed, 1e-9 * (1.0 + 2e-9), 1e-24);
  EXPECT_EQ(ch[1].metric, "/e");
  EXPECT_EQ(ch[1].allowed, 0.5);
  EXPECT_EQ(ch[2].metric, "/gone");
  EXPECT_FALSE(ch[2].now.has_value());
  EXPECT_EQ(ch[3].metric, "/new");
  EXPECT_FALSE(ch[3].was.has_value());
  EXPECT_THAT(baseline_changes_text(ch), HasSubstr("4 changes against the baseline"));
  EXPECT_THAT(baseline_changes_text(ch), HasSubstr("s /e: 10 -> 10.6 (+0.6, tolerance 0.5)"));
}

TEST(GatesBaseline, GivenMetricsJsonWhenTurnedIntoRowsThenEveryNumberButWallTimeIsARow) {
  RunMetrics r{"x", nlohmann::json::parse(R"({"wall_s": 3.5, "a": {"b": 2, "c~/d": [0.25, true]},
                                               "n": null, "name": "text"})"),
               3.5};
  const auto rows = baseline_rows({r});
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].metric, "/a/b");
  EXPECT_EQ(rows[0].value, 2.0);
  EXPECT_EQ(rows[1].metric, "/a/c~0~1d/0");  // JSON pointer escapes of '~' and '/'
  EXPECT_EQ(rows[1].value, 0.25);
  EXPECT_EQ(rows[2].metric, "/a/c~0~1d/1");
  EXPECT_EQ(rows[2].value, 1.0);
  EXPECT_EQ(rows[3].metric, "/n");
  EXPECT_TRUE(std::isnan(rows[3].value));
}

TEST(GatesBaseline, GivenAWrittenBaselineWhenReadBackThenValuesAreBitForBitAndTolerancesKept) {
  // GIVEN values that %.9g would round (1/3, 0.1 + 0.2) and a tolerance set by hand before
  std::vector<BaselineRow> now = {row("/third", 1.0 / 3.0), row("/sum", 0.1 + 0.2),
                                  row("/nan", std::nan(""))};
  const std::string p = write("b.csv", baseline_csv("g.toml", now, {row("/sum", 1.0, 0.125)}));
  // WHEN read back
  const auto back = load_baseline(p);
  // THEN the same doubles, and the hand-set tolerance survived the rewrite
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[0].value, 1.0 / 3.0);
  EXPECT_FALSE(back[0].tolerance.has_value());
  EXPECT_EQ(back[1].value, 0.1 + 0.2);
  EXPECT_EQ(back[1].tolerance, 0.125);
  EXPECT_TRUE(std::isnan(back[2].value));
  EXPECT_TRUE(compare_baseline(back, now, 0.0).empty());
}

TEST(GatesBaseline, GivenMalformedBaselinesWhenReadThenTheErrorNamesFileLineAndColumn) {
  const std::string bad_value = write("v.csv", "scenario,metric,value,tolerance\ns,/a,1.5x,\n");
  const ScenarioError e = ::armtwin::test::config_error_of([&] { (void)load_baseline(bad_value); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.column(), 6);  // "s,/a," is 5 characters
  EXPECT_EQ(e.key(), "value");
  EXPECT_THROW(load_baseline(write("h.csv", "scenario,metric,value\n")), ScenarioError);
  EXPECT_THROW(load_baseline(write("t.csv", "scenario,metric,value,tolerance\ns,/a,1,-1\n")),
               ScenarioError);
  EXPECT_THROW(load_baseline(write("d.csv", "scenario,metric,value,tolerance\ns,/a,1,\ns,/a,2,\n")),
               ScenarioError);
}

// GIVEN a gates file WHEN --update-baseline writes its baseline and --baseline then compares with
// it THEN no change and exit 0; after one value in the file is moved, that metric alone is listed
// and the exit is 1; a malformed baseline is bad input (exit 2) before any run.
TEST(GatesBaseline, GivenABaselineWhenTheGatesRunAgainstItThenChangesAreListedAndExit1) {
  const std::string sc = short_scenario();
  const std::string gates = write(
      "pass.toml", test::gate(sc, "/scored_samples", "comparison = \">=\"\nthreshold = 1000\n"));
  const std::string base = path_of("baseline.csv");
  std::filesystem::remove(base);
  std::string out, err;
  ASSERT_EQ(test::run_gates_cli({"gates", gates, "-q", "--baseline", base, "--update-baseline"},
                                &out, &err),
            0)
      << out << err;
  const auto rows = load_baseline(base);
  ASSERT_GT(rows.size(), 100u);
  EXPECT_EQ(rows[0].scenario, "rest");
  EXPECT_EQ(test::run_gates_cli({"gates", gates, "-q", "--baseline", base}, &out, &err), 0)
      << out << err;
  EXPECT_THAT(out, HasSubstr("0 changes against the baseline"));

  // The forearm's total RMS after the EKF, moved by 1 % in the file.
  std::vector<BaselineRow> edited = rows;
  double was = 0;
  for (auto& r : edited)
    if (r.metric == "/nodes/forearm/after/total/rms_deg") {
      was = r.value;
      r.value *= 1.01;
    }
  ASSERT_GT(was, 0.0);
  sim::io::write_file_atomically(base, baseline_csv(gates, edited, {}));
  EXPECT_EQ(test::run_gates_cli({"gates", gates, "-q", "--baseline", base}, &out, &err), 1);
  EXPECT_THAT(out, HasSubstr("rest /nodes/forearm/after/total/rms_deg: "));
  EXPECT_THAT(out, HasSubstr("1 change against the baseline"));

  write("baseline_bad.csv", "scenario,metric,value\n");
  EXPECT_EQ(test::run_gates_cli({"gates", gates, "-q", "--baseline", path_of("baseline_bad.csv")},
                                &out, &err),
            2);
  EXPECT_THAT(err, HasSubstr("baseline_bad.csv:1"));
}

}  // namespace
}  // namespace armtwin::experiments::gates
