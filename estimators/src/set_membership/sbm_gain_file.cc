// The gain file and the gain_matrix text form (docs/file-formats.md, "Gain files").
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "bb/core/error.h"
#include "bb/core/number_text.h"
#include "bb/core/quote.h"
#include "bb/core/text_file.h"
#include "bb/estimators/set_membership/sbm.h"
#include "bb/estimators/set_membership/sbm_gain.h"
#include "bb/yaml/strict_yaml.h"

namespace bb {
namespace {

constexpr const char* kFormatName = "beliefbench-sbm-gain";
constexpr int kFormatVersion = 1;

std::string Trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  const auto end = text.find_last_not_of(" \t");
  return text.substr(begin, end - begin + 1);
}

// Shortest text that reads back to the same double (fmt's default for doubles).
std::string Exact(double value) { return fmt::format("{}", value); }

using Reader = yaml::StrictReader;

// eta: "optimal", or 0 (its number, kSbmOptimalEta), or a fixed eta in [kSbmMinEta, kSbmMaxEta]:
// what `--param eta` and `fit-gain --eta` accept.
double ReadEta(const Reader& reader, const YAML::Node& node) {
  if (node.IsScalar() && node.Scalar() == "optimal") return kSbmOptimalEta;
  if (!node.IsScalar()) {
    reader.Fail(node, "eta",
                fmt::format("expected 'optimal' or a number, got {}", yaml::Describe(node)));
  }
  const double eta = ParseDouble(node.Scalar(), reader.Where(node, "eta"));
  if (!IsAcceptedSbmEta(eta)) {
    reader.Fail(node, "eta",
                fmt::format("{} is not 'optimal' (also written 0) or a number in [{}, {}]",
                            QuoteExcerpt(node.Scalar()), kSbmMinEta, kSbmMaxEta));
  }
  return eta;
}

GainTraining ReadTraining(const Reader& reader, const YAML::Node& node) {
  const std::vector<std::string> keys = {"generator",
                                         "scenario",
                                         "scenario_params",
                                         "noise",
                                         "noise_params",
                                         "missing_probability",
                                         "trials",
                                         "steps",
                                         "seed",
                                         "algorithm",
                                         "max_evaluations",
                                         "evaluations",
                                         "initial_objective",
                                         "objective",
                                         "optimal_objective"};
  reader.Keys(node, "training", keys, keys);
  const auto key = [](const char* name) { return std::string("training.") + name; };
  GainTraining t;
  t.generator = reader.Text(node["generator"], key("generator"));
  t.scenario = reader.Text(node["scenario"], key("scenario"));
  t.scenario_params = reader.TextMap(node["scenario_params"], key("scenario_params"));
  t.noise = reader.Text(node["noise"], key("noise"));
  t.noise_params = reader.TextMap(node["noise_params"], key("noise_params"));
  t.missing_probability = reader.Number(node["missing_probability"], key("missing_probability"));
  constexpr long long kIntMax = std::numeric_limits<int>::max();
  t.trials = static_cast<int>(reader.Integer(node["trials"], key("trials"), 1, kIntMax));
  t.steps = static_cast<int>(reader.Integer(node["steps"], key("steps"), 1, kIntMax));
  t.seed = reader.Seed(node["seed"], key("seed"));
  t.algorithm = reader.Text(node["algorithm"], key("algorithm"));
  t.max_evaluations =
      static_cast<int>(reader.Integer(node["max_evaluations"], key("max_evaluations"), 1, kIntMax));
  t.evaluations =
      static_cast<int>(reader.Integer(node["evaluations"], key("evaluations"), 0, kIntMax));
  t.initial_objective = reader.Number(node["initial_objective"], key("initial_objective"));
  t.objective = reader.Number(node["objective"], key("objective"));
  t.optimal_objective = reader.Number(node["optimal_objective"], key("optimal_objective"));
  return t;
}

GainFile ReadGain(const Reader& reader, const YAML::Node& root) {
  if (root.IsNull()) reader.Fail(root, "", "empty gain file");
  reader.Keys(root, "", {"format", "version", "state_dim", "obs_dim", "eta", "gain", "training"},
              {"format", "version", "state_dim", "obs_dim", "eta", "gain"});
  const std::string format = reader.Text(root["format"], "format");
  if (format != kFormatName) {
    reader.Fail(root["format"], "format",
                fmt::format("{} is not '{}'", QuoteExcerpt(format), kFormatName));
  }
  const long long version = reader.Integer(root["version"], "version", 0, 1 << 30);
  if (version != kFormatVersion) {
    reader.Fail(
        root["version"], "version",
        fmt::format("{} is not supported (this build reads version {})", version, kFormatVersion));
  }
  const int n = static_cast<int>(reader.Integer(root["state_dim"], "state_dim", 1, 1 << 20));
  const int p = static_cast<int>(reader.Integer(root["obs_dim"], "obs_dim", 1, 1 << 20));
  GainFile file;
  file.eta = ReadEta(reader, root["eta"]);
  const YAML::Node rows = root["gain"];
  if (!rows.IsSequence()) {
    reader.Fail(
        rows, "gain",
        fmt::format("expected {} rows (lists of {} numbers), got {}", n, p, yaml::Describe(rows)));
  }
  if (static_cast<int>(rows.size()) != n) {
    reader.Fail(rows, "gain", fmt::format("expected {} rows (state_dim), got {}", n, rows.size()));
  }
  // Every row's length before the matrix is allocated: state_dim x obs_dim may be far more than
  // the file holds (a few bytes asking for 2^20 x 2^20 doubles).
  for (int i = 0; i < n; ++i) {
    const YAML::Node row = rows[static_cast<std::size_t>(i)];
    const std::string row_key = fmt::format("gain[{}]", i);
    if (!row.IsSequence()) {
      reader.Fail(row, row_key,
                  fmt::format("expected a row of {} numbers, got {}", p, yaml::Describe(row)));
    }
    if (static_cast<int>(row.size()) != p) {
      reader.Fail(row, row_key,
                  fmt::format("expected {} entries (obs_dim), got {}", p, row.size()));
    }
  }
  file.gain.resize(n, p);
  for (int i = 0; i < n; ++i) {
    const YAML::Node row = rows[static_cast<std::size_t>(i)];
    for (int j = 0; j < p; ++j) {
      file.gain(i, j) =
          reader.Number(row[static_cast<std::size_t>(j)], fmt::format("gain[{}][{}]", i, j));
    }
  }
  if (root["training"]) file.training = ReadTraining(reader, root["training"]);
  return file;
}

void EmitTextMap(YAML::Emitter& out, const std::map<std::string, std::string>& values) {
  out << YAML::Flow << YAML::BeginMap;
  for (const auto& [key, value] : values) out << YAML::Key << key << YAML::Value << value;
  out << YAML::EndMap;
}

}  // namespace

Mat ParseGainMatrix(const std::string& text, int rows, int cols, const std::string& where) {
  const std::string shape = fmt::format("{} x {}", rows, cols);
  if (Trim(text).empty()) {
    throw InputError(where, fmt::format("empty; expected a {} matrix like \"0.5,0.1;0.2,0.3\" "
                                        "(rows separated by ';', entries by ',')",
                                        shape));
  }
  std::vector<std::string> row_texts;
  std::size_t start = 0;
  while (true) {
    const std::size_t semi = text.find(';', start);
    row_texts.push_back(text.substr(start, semi == std::string::npos ? semi : semi - start));
    if (semi == std::string::npos) break;
    start = semi + 1;
  }
  if (static_cast<int>(row_texts.size()) != rows) {
    throw InputError(where, fmt::format("expected {} rows (state_dim) separated by ';', got {}",
                                        rows, row_texts.size()));
  }
  Mat out(rows, cols);
  for (int i = 0; i < rows; ++i) {
    const std::string& row = row_texts[static_cast<std::size_t>(i)];
    std::vector<std::string> entries;
    std::size_t from = 0;
    while (true) {
      const std::size_t comma = row.find(',', from);
      entries.push_back(Trim(row.substr(from, comma == std::string::npos ? comma : comma - from)));
      if (comma == std::string::npos) break;
      from = comma + 1;
    }
    if (static_cast<int>(entries.size()) != cols) {
      throw InputError(where, fmt::format("row {}: expected {} entries (obs_dim) separated by ',', "
                                          "got {} (the gain is {})",
                                          i + 1, cols, entries.size(), shape));
    }
    for (int j = 0; j < cols; ++j) {
      const std::string& entry = entries[static_cast<std::size_t>(j)];
      out(i, j) = ParseDouble(entry, fmt::format("{}: row {}, entry {}", where, i + 1, j + 1));
    }
  }
  return out;
}

std::string FormatGainFile(const GainFile& file) {
  if (file.gain.size() == 0) throw std::invalid_argument("FormatGainFile: empty gain");
  if (!file.gain.allFinite()) throw std::invalid_argument("FormatGainFile: gain is not finite");
  if (!(file.eta >= 0 && file.eta < 1)) {
    throw std::invalid_argument(fmt::format("FormatGainFile: eta = {} outside [0, 1)", file.eta));
  }
  YAML::Emitter out;
  out << YAML::Comment(
             "sbm gain K (state_dim x obs_dim) for c+ = c + K (y - C c); see docs/file-formats.md")
      << YAML::Newline;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormatName;
  out << YAML::Key << "version" << YAML::Value << kFormatVersion;
  out << YAML::Key << "state_dim" << YAML::Value << file.gain.rows();
  out << YAML::Key << "obs_dim" << YAML::Value << file.gain.cols();
  out << YAML::Key << "eta" << YAML::Value
      << (file.eta == kSbmOptimalEta ? std::string("optimal") : Exact(file.eta));
  out << YAML::Key << "gain" << YAML::Value << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < file.gain.rows(); ++i) {
    out << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index j = 0; j < file.gain.cols(); ++j) out << Exact(file.gain(i, j));
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq;
  if (file.training) {
    const GainTraining& t = *file.training;
    out << YAML::Key << "training" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "generator" << YAML::Value << t.generator;
    out << YAML::Key << "scenario" << YAML::Value << t.scenario;
    out << YAML::Key << "scenario_params" << YAML::Value;
    EmitTextMap(out, t.scenario_params);
    out << YAML::Key << "noise" << YAML::Value << t.noise;
    out << YAML::Key << "noise_params" << YAML::Value;
    EmitTextMap(out, t.noise_params);
    out << YAML::Key << "missing_probability" << YAML::Value << Exact(t.missing_probability);
    out << YAML::Key << "trials" << YAML::Value << t.trials;
    out << YAML::Key << "steps" << YAML::Value << t.steps;
    out << YAML::Key << "seed" << YAML::Value << t.seed;
    out << YAML::Key << "algorithm" << YAML::Value << t.algorithm;
    out << YAML::Key << "max_evaluations" << YAML::Value << t.max_evaluations;
    out << YAML::Key << "evaluations" << YAML::Value << t.evaluations;
    out << YAML::Key << "initial_objective" << YAML::Value << Exact(t.initial_objective);
    out << YAML::Key << "objective" << YAML::Value << Exact(t.objective);
    out << YAML::Key << "optimal_objective" << YAML::Value << Exact(t.optimal_objective);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  if (!out.good()) {
    throw std::logic_error("FormatGainFile: YAML emitter error: " + out.GetLastError());
  }
  return std::string(out.c_str()) + "\n";
}

GainFile ParseGainFile(const std::string& text, const std::string& where) {
  const YAML::Node root = yaml::Load(text, where);
  const Reader reader(where);
  try {
    return ReadGain(reader, root);
  } catch (const YAML::Exception& e) {
    throw InputError(where, OneLineMessage(e.msg, 200));
  }
}

GainFile ReadGainFile(const std::string& path) { return ParseGainFile(ReadTextFile(path), path); }

}  // namespace bb
