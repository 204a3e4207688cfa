#include "bb/reports/report_page.h"

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "bb/core/error.h"
#include "bb_report_assets.h"  // generated: kBbReportJs, kBbReportCss

namespace bb {
namespace {

// An inlined script must not contain "</script" (in any case): it would end the element. In
// JavaScript "<\/script" means the same inside a string or a regular expression, the only places
// the sequence can occur.
std::string EscapeScript(const std::string& script) {
  std::string out;
  out.reserve(script.size());
  for (std::size_t i = 0; i < script.size(); ++i) {
    if (script[i] == '<' && i + 1 < script.size() && script[i + 1] == '/') {
      std::string next = script.substr(i + 2, 6);
      for (char& c : next) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (next == "script") {
        out += "<\\/";
        ++i;
        continue;
      }
    }
    out += script[i];
  }
  return out;
}

// JSON text with every "<" written as \u003c: the same value, and no "</script>" or "<!--" can
// appear in the block.
std::string EscapeJson(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::filesystem::path ChartJsPath(const std::string& option) {
  if (!option.empty()) return option;
  if (const char* env = std::getenv("BB_CHART_JS"); env != nullptr && *env != '\0') return env;
  return kDefaultChartJsPath;
}

std::string ReadChartJs(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (in) text << in.rdbuf();
  if (!in || text.str().empty()) {
    throw InputError(path.string(),
                     "cannot read Chart.js (install Debian's libjs-chart.js, or name a "
                     "chart.min.js of Chart.js 3 with --chart-js or BB_CHART_JS)");
  }
  return text.str();
}

std::string BuildReportPage(const nlohmann::json& data, const std::string& chart_js) {
  std::string page;
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  page += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  page += "<title>beliefbench report</title>\n<style>\n";
  page += kBbReportCss;
  page += "</style>\n</head>\n<body>\n";
  // The script writes its outcome here (data-status, data-charts, data-charts-drawn,
  // data-errors), for a reader and for the browser test.
  page += "<div id=\"report-status\" data-status=\"not-run\"></div>\n";
  page +=
      "<main id=\"report\"><noscript>This report draws its charts and tables with JavaScript."
      "</noscript></main>\n";
  page += "<script type=\"application/json\" id=\"report-data\">";
  page += EscapeJson(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  page += "</script>\n<script>\n";
  page += EscapeScript(chart_js);
  page += "\n</script>\n<script>\n";
  page += EscapeScript(kBbReportJs);
  page += "\n</script>\n</body>\n</html>\n";
  return page;
}

}  // namespace bb
