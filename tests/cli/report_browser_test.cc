// `beliefbench report`'s page in headless Chromium: the script runs without an error and every
// chart it builds draws (the page writes data-charts, data-charts-drawn and data-errors into
// #report-status; see reports/assets/report.js), for an open-loop comparison of two runs and for a
// closed-loop run. Also saves a screenshot (report-browser-test.png in the test's working folder).
// Skipped, with a message, only where no Chromium is installed (scripts/setup.sh installs it).
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <string>

#include "cli/report_suites.h"
#include "support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using bb::testing::ShellQuote;
using bb::testing::Slurp;
using bb::testing::WriteFile;

// The Chromium to run: $BB_CHROMIUM, else the first of the usual names on PATH; "" when none.
std::string FindChromium() {
  if (const char* env = std::getenv("BB_CHROMIUM"); env != nullptr && *env != '\0') return env;
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    const std::string probe = std::string("command -v ") + name + " >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return name;
  }
  return "";
}

// The attributes of the element with id="report-status" in `dom`.
std::map<std::string, std::string> StatusAttributes(const std::string& dom) {
  std::map<std::string, std::string> attributes;
  std::smatch tag;
  if (!std::regex_search(dom, tag, std::regex("<div id=\"report-status\"[^>]*>"))) {
    return attributes;
  }
  const std::string text = tag.str();
  const std::regex attribute("([a-z-]+)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), attribute);
       it != std::sregex_iterator(); ++it) {
    attributes[(*it)[1]] = (*it)[2];
  }
  return attributes;
}

// The rows (header included) of the table with id `id` in `dom`.
int TableRows(const std::string& dom, const std::string& id) {
  const std::size_t begin = dom.find("id=\"" + id + "\"");
  if (begin == std::string::npos) return -1;
  const std::size_t end = dom.find("</table>", begin);
  int rows = 0;
  for (std::size_t at = dom.find("<tr", begin); at < end; at = dom.find("<tr", at + 1)) ++rows;
  return rows;
}

class ReportBrowserTest : public bb::testing::CliFixture {
 protected:
  ReportBrowserTest() : CliFixture("bb-report-browser") {}

  void SetUp() override {
    chromium_ = FindChromium();
    if (chromium_.empty()) {
      GTEST_SKIP() << "Chromium is not installed (chromium, chromium-browser or google-chrome on "
                      "PATH, or BB_CHROMIUM): the report page is not checked in a browser";
    }
  }

  // Runs headless Chromium on `page` with `what` (--dump-dom, or --screenshot=FILE); returns its
  // standard output. A fresh profile per call, so parallel tests do not share one.
  std::string Chromium(const fs::path& page, const std::string& what) const {
    const fs::path profile = io_ / ("profile-" + std::to_string(calls_++));
    const fs::path out = io_ / "chromium.out";
    const std::string command =
        "timeout 60 " + ShellQuote(chromium_) +
        " --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run"
        " --window-size=1280,2400 --virtual-time-budget=5000 --user-data-dir=" +
        ShellQuote(profile.string()) + " " + what + " " +
        ShellQuote("file://" + fs::absolute(page).string()) + " >" + ShellQuote(out.string()) +
        " 2>/dev/null";
    const int status = std::system(command.c_str());
    EXPECT_EQ(status, 0) << command;
    return Slurp(out);
  }

  void RunSuite(const std::string& name, const std::string& text) {
    WriteFile(dir_ / (name + ".yaml"), text);
    const auto r = Run({"run", name + ".yaml", "--out", name, "--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
  }

  std::string chromium_;
  mutable int calls_ = 0;
};

// Clicks the cell table's "contained" header once and twice, and writes the first row's value
// after each click into #report-status (data-sort-ascending, data-sort-descending).
constexpr const char* kSortProbe = R"(<script>
(function () {
  const status = document.getElementById('report-status');
  const headers = Array.from(document.querySelectorAll('#cell-table th'));
  const column = headers.findIndex((th) => th.textContent === 'contained');
  const first = () => document.querySelector('#cell-table tbody tr').children[column].textContent;
  headers[column].click();
  status.setAttribute('data-sort-ascending', first());
  headers[column].click();
  status.setAttribute('data-sort-descending', first());
})();
</script>
)";

// The value of the single-row, single-column query `sql` on the database `db`, as text.
std::string QueryText(const fs::path& db, const std::string& sql) {
  sqlite3* handle = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &handle, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(handle, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK) << sql;
  std::string text;
  if (sqlite3_step(stmt) == SQLITE_ROW) {
    text = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  }
  sqlite3_finalize(stmt);
  sqlite3_close(handle);
  return text;
}

TEST_F(ReportBrowserTest, EveryChartOfAnOpenLoopComparisonDraws) {
  RunSuite("a", bb::testing::ReportOpenLoopSuite(1));
  RunSuite("b", bb::testing::ReportOpenLoopSuite(2));
  const auto r = Run({"report", "a", "b"});
  ASSERT_EQ(r.status, 0) << r.err;
  // The page as written, with the sort probe run after the page's own script.
  std::string page = Slurp(dir_ / "a" / "report.html");
  page.insert(page.rfind("</body>"), kSortProbe);
  WriteFile(io_ / "probe.html", page);
  const std::string dom = Chromium(io_ / "probe.html", "--dump-dom");
  const auto status = StatusAttributes(dom);
  ASSERT_EQ(status.count("data-status"), 1u) << dom.substr(0, 2000);
  EXPECT_EQ(status.at("data-status"), "done");
  EXPECT_EQ(status.at("data-errors"), "0") << dom.substr(0, 2000);
  // Containment, belief size for each of the 2 scenarios, time per step.
  EXPECT_EQ(status.at("data-charts"), "4");
  EXPECT_EQ(status.at("data-charts-drawn"), "4");
  EXPECT_EQ(TableRows(dom, "cell-table"), 1 + 4);
  EXPECT_NE(dom.find("id=\"comparison-1\""), std::string::npos);
  // A click on a header sorts by that column, a second click reverses the order.
  const fs::path db = dir_ / "a" / "results.sqlite";
  EXPECT_EQ(status.at("data-sort-ascending"),
            QueryText(db, "SELECT printf('%.4f', min(containment_rate)) FROM cell_summary"));
  EXPECT_EQ(status.at("data-sort-descending"),
            QueryText(db, "SELECT printf('%.4f', max(containment_rate)) FROM cell_summary"));

  const fs::path shot = fs::current_path() / "report-browser-test.png";
  Chromium(dir_ / "a" / "report.html", "--screenshot=" + ShellQuote(shot.string()));
  const std::string png = Slurp(shot);
  ASSERT_GT(png.size(), 10000u) << shot;
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST_F(ReportBrowserTest, EveryChartOfAClosedLoopRunDraws) {
  RunSuite("c", bb::testing::ReportClosedLoopSuite(bb::testing::CommittedHikePolicy()));
  const auto r = Run({"report", "c"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto status = StatusAttributes(Chromium(dir_ / "c" / "report.html", "--dump-dom"));
  ASSERT_EQ(status.count("data-status"), 1u);
  EXPECT_EQ(status.at("data-errors"), "0");
  // Containment; belief size for each of the 5 task x policy pairs (the raw observation has no
  // set); time per step; the return of each task; the safety cost of safe-nav (Mountain Hike has
  // none); the PPO policy's learning curve on Mountain Hike.
  EXPECT_EQ(status.at("data-charts"), "11");
  EXPECT_EQ(status.at("data-charts-drawn"), "11");
}

}  // namespace
