// report.html of `beliefbench report`: one self-contained page (opens from disk, no network) with
// Chart.js, the page's own script and style, and the data (report_data.h) inlined. The script
// (reports/assets/report.js) builds every chart and table from the data.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace bb {

// Where Chart.js is looked for when neither --chart-js nor BB_CHART_JS names a file: Debian's
// libjs-chart.js.
inline constexpr const char* kDefaultChartJsPath = "/usr/share/javascript/chart.js/chart.min.js";

// The Chart.js file to inline: `option` when not empty (--chart-js), else $BB_CHART_JS when set
// and not empty, else kDefaultChartJsPath.
std::filesystem::path ChartJsPath(const std::string& option);

// The contents of the Chart.js file at `path`; InputError naming it when it cannot be read, with
// how to get one.
std::string ReadChartJs(const std::filesystem::path& path);

// The page: `data` in a <script type="application/json" id="report-data"> block, `chart_js` and
// the embedded report.js and report.css inlined. Any "</script" inside an inlined script and any
// "<" in the data are escaped so that no input can end a block early.
std::string BuildReportPage(const nlohmann::json& data, const std::string& chart_js);

}  // namespace bb
