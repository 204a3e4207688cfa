#include "bb/policies/policy_file.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "bb/core/error.h"
#include "bb/core/text_file.h"

namespace bb {
namespace {

using Json = nlohmann::json;
constexpr const char* kFormat = "beliefbench-policy";
// Far above any policy this project trains (an input of a few dozen entries, 2 x 64 units), and
// small enough that every size and offset of the networks fits an int.
constexpr std::int64_t kMaxDim = 1 << 16;
constexpr std::int64_t kMaxParams = std::int64_t{1} << 26;

Json Params(const RawParams& raw) {
  Json out = Json::object();
  for (const auto& [key, value] : raw) out[key] = value;
  return out;
}

Json Layers(const Mlp& mlp, const double* params) {
  Json layers = Json::array();
  std::vector<int> widths{mlp.input_dim()};
  widths.insert(widths.end(), mlp.hidden().begin(), mlp.hidden().end());
  widths.push_back(mlp.output_dim());
  const double* p = params;
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    const Eigen::Index rows = widths[l + 1], cols = widths[l];
    const Eigen::Map<const Mat> w(p, rows, cols);
    Json weight = Json::array();
    for (int i = 0; i < rows; ++i) {
      Json row = Json::array();
      for (int j = 0; j < cols; ++j) row.push_back(w(i, j));
      weight.push_back(std::move(row));
    }
    Json bias = Json::array();
    for (int i = 0; i < rows; ++i) bias.push_back(p[rows * cols + i]);
    layers.push_back(Json{{"weight", std::move(weight)}, {"bias", std::move(bias)}});
    p += rows * cols + rows;
  }
  return layers;
}

Json Values(const VecRef& v) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

// Reading: every accessor names the key path it reads, so a bad file's message says where.
class Reader {
 public:
  explicit Reader(std::string where) : where_(std::move(where)) {}

  const Json& At(const Json& parent, const std::string& path, const std::string& key) const {
    if (!parent.is_object() || !parent.contains(key)) Fail(Join(path, key), "missing");
    return parent.at(key);
  }
  std::string String(const Json& parent, const std::string& path, const std::string& key) const {
    const Json& v = At(parent, path, key);
    if (!v.is_string()) Fail(Join(path, key), "expected a string");
    return v.get<std::string>();
  }
  double Number(const Json& v, const std::string& path) const {
    if (!v.is_number()) Fail(path, "expected a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(path, "not finite");
    return x;
  }
  double Number(const Json& parent, const std::string& path, const std::string& key) const {
    return Number(At(parent, path, key), Join(path, key));
  }
  std::int64_t Integer(const Json& parent, const std::string& path, const std::string& key,
                       std::int64_t min,
                       std::int64_t max = std::numeric_limits<std::int64_t>::max()) const {
    const Json& v = At(parent, path, key);
    if (!v.is_number_integer()) Fail(Join(path, key), "expected an integer");
    // An unsigned number above 2^63 - 1 would wrap negative in get<std::int64_t>.
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(max)) {
      Fail(Join(path, key), fmt::format("{} is above {}", v.get<std::uint64_t>(), max));
    }
    const auto x = v.get<std::int64_t>();
    if (x < min) Fail(Join(path, key), fmt::format("{} is below {}", x, min));
    if (x > max) Fail(Join(path, key), fmt::format("{} is above {}", x, max));
    return x;
  }
  bool Bool(const Json& parent, const std::string& path, const std::string& key) const {
    const Json& v = At(parent, path, key);
    if (!v.is_boolean()) Fail(Join(path, key), "expected true or false");
    return v.get<bool>();
  }
  RawParams Params(const Json& parent, const std::string& path, const std::string& key) const {
    const Json& v = At(parent, path, key);
    if (!v.is_object()) Fail(Join(path, key), "expected an object of parameter texts");
    RawParams out;
    for (const auto& [name, value] : v.items()) {
      if (!value.is_string()) Fail(Join(Join(path, key), name), "expected a string");
      out[name] = value.get<std::string>();
    }
    return out;
  }
  // An array of exactly `size` entries.
  void CheckLength(const Json& v, const std::string& path, Eigen::Index size) const {
    if (!v.is_array()) Fail(path, "expected an array");
    if (static_cast<Eigen::Index>(v.size()) != size) {
      Fail(path, fmt::format("{} entries, the architecture needs {}", v.size(), size));
    }
  }
  // An array of exactly `size` finite numbers.
  Vec Numbers(const Json& v, const std::string& path, Eigen::Index size) const {
    CheckLength(v, path, size);
    Vec out(size);
    for (Eigen::Index i = 0; i < size; ++i) {
      out(i) = Number(v[static_cast<std::size_t>(i)], fmt::format("{}[{}]", path, i));
    }
    return out;
  }
  // The shape of a network's layers in the file (their number, the rows of each weight matrix
  // and their lengths, the biases' lengths), checked before its weights are allocated: a file of
  // a few bytes may declare an architecture of up to kMaxParams weights.
  void CheckLayerShapes(const Json& v, const std::string& path, const Mlp& mlp) const {
    const std::vector<int> widths = Widths(mlp);
    if (!v.is_array() || v.size() + 1 != widths.size()) {
      Fail(path, fmt::format("expected {} layers", widths.size() - 1));
    }
    for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
      const Eigen::Index rows = widths[l + 1], cols = widths[l];
      const std::string layer = fmt::format("{}[{}]", path, l);
      const Json& weight = At(v[l], layer, "weight");
      if (!weight.is_array() || static_cast<int>(weight.size()) != rows) {
        Fail(layer + ".weight", fmt::format("expected {} rows of {}", rows, cols));
      }
      for (int i = 0; i < rows; ++i) {
        CheckLength(weight[static_cast<std::size_t>(i)], fmt::format("{}.weight[{}]", layer, i),
                    cols);
      }
      CheckLength(At(v[l], layer, "bias"), layer + ".bias", rows);
    }
  }
  // The weights of layers whose shapes CheckLayerShapes accepted.
  void Layers(const Json& v, const std::string& path, const Mlp& mlp, double* params) const {
    const std::vector<int> widths = Widths(mlp);
    double* p = params;
    for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
      const Eigen::Index rows = widths[l + 1], cols = widths[l];
      const std::string layer = fmt::format("{}[{}]", path, l);
      const Json& weight = v[l].at("weight");
      Eigen::Map<Mat> w(p, rows, cols);
      for (int i = 0; i < rows; ++i) {
        w.row(i) = Numbers(weight[static_cast<std::size_t>(i)],
                           fmt::format("{}.weight[{}]", layer, i), cols)
                       .transpose();
      }
      Eigen::Map<Vec>(p + static_cast<std::ptrdiff_t>(rows) * cols, rows) =
          Numbers(v[l].at("bias"), layer + ".bias", rows);
      p += rows * cols + rows;
    }
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(where_, fmt::format("{}: {}", key, what));
  }

 private:
  static std::vector<int> Widths(const Mlp& mlp) {
    std::vector<int> widths{mlp.input_dim()};
    widths.insert(widths.end(), mlp.hidden().begin(), mlp.hidden().end());
    widths.push_back(mlp.output_dim());
    return widths;
  }
  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  std::string where_;
};

}  // namespace

std::string PolicyFileText(const PolicyFile& policy) {
  const ActorCritic agent = policy.MakeAgent();
  if (policy.params.size() != agent.param_count() || !AllFinite(policy.params)) {
    throw std::invalid_argument(fmt::format(
        "PolicyFileText: {} parameters for an architecture of {}, or a weight is not finite",
        policy.params.size(), agent.param_count()));
  }
  const RunningNormalizer& norm = policy.normalizer;
  if (norm.dim() != policy.input_dim || !AllFinite(norm.mean()) || !AllFinite(norm.var())) {
    throw std::invalid_argument("PolicyFileText: the normaliser does not fit the input");
  }
  Json doc;
  doc["format"] = kFormat;
  doc["version"] = kPolicyFileVersion;
  doc["partial"] = policy.partial;
  doc["architecture"] = {{"kind", "gaussian-mlp-actor-critic"},
                         {"input_dim", policy.input_dim},
                         {"action_dim", policy.action_dim},
                         {"hidden", policy.hidden},
                         {"activation", "tanh"}};
  doc["features"] = {{"map", std::string(ToString(policy.features))},
                     {"dim", policy.feature_dim},
                     {"context", "target-relative"}};
  doc["estimator"] = {{"type", policy.estimator}, {"params", Params(policy.estimator_params)}};
  doc["task"] = {{"type", policy.task},
                 {"params", Params(policy.task_params)},
                 {"noise", policy.noise},
                 {"noise_params", Params(policy.noise_params)}};
  doc["normalizer"] = {{"mean", Values(norm.mean())},
                       {"var", Values(norm.var())},
                       {"count", norm.count()},
                       {"clip", norm.clip()}};
  doc["weights"] = {
      {"actor", Layers(agent.actor(), policy.params.data() + agent.actor_offset())},
      {"critic", Layers(agent.critic(), policy.params.data() + agent.critic_offset())},
      {"log_std", Values(policy.params.segment(agent.log_std_offset(), agent.action_dim()))}};
  doc["training"] = {{"seed", policy.seed},
                     {"steps", policy.steps},
                     {"updates", policy.updates},
                     {"wall_seconds", policy.wall_seconds},
                     {"ppo", Params(policy.ppo_params)}};
  doc["beliefbench"] = {{"version", policy.beliefbench_version}, {"commit", policy.git_commit}};
  return doc.dump(1) + "\n";
}

PolicyFile ParsePolicyFile(const std::string& text, const std::string& where) {
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const Json::exception& e) {
    // nlohmann's message names the byte; a truncated file ends "unexpected end of input". Not
    // only parse_error: a number too large for a double (1e999) is an out_of_range.
    throw InputError(where, fmt::format("not a valid policy file (JSON: {})", e.what()));
  }
  const Reader r(where);
  if (!doc.is_object()) r.Fail("(top level)", "expected a JSON object");
  if (r.String(doc, "", "format") != kFormat) {
    r.Fail("format", fmt::format("expected \"{}\"", kFormat));
  }
  const std::int64_t version = r.Integer(doc, "", "version", 1);
  if (version != kPolicyFileVersion) {
    r.Fail("version",
           fmt::format("{}; this beliefbench reads version {}", version, kPolicyFileVersion));
  }
  PolicyFile p;
  p.partial = r.Bool(doc, "", "partial");

  const Json& arch = r.At(doc, "", "architecture");
  p.input_dim = static_cast<int>(r.Integer(arch, "architecture", "input_dim", 1, kMaxDim));
  p.action_dim = static_cast<int>(r.Integer(arch, "architecture", "action_dim", 1, kMaxDim));
  if (r.String(arch, "architecture", "activation") != "tanh") {
    r.Fail("architecture.activation", "expected \"tanh\"");
  }
  const Json& hidden = r.At(arch, "architecture", "hidden");
  if (!hidden.is_array()) r.Fail("architecture.hidden", "expected an array of widths");
  for (std::size_t l = 0; l < hidden.size(); ++l) {
    // Read as 64 bits: get<int> would wrap 2^32 + 5 to 5.
    if (!hidden[l].is_number_integer() || hidden[l].get<std::int64_t>() < 1 ||
        hidden[l].get<std::int64_t>() > 4096) {
      r.Fail(fmt::format("architecture.hidden[{}]", l), "expected a width in [1, 4096]");
    }
    p.hidden.push_back(static_cast<int>(hidden[l].get<std::int64_t>()));
  }
  // Before the networks are built: a corrupt size must not overflow an offset or exhaust memory.
  std::int64_t param_count = p.action_dim;  // log_std
  for (const std::int64_t out : {std::int64_t{p.action_dim}, std::int64_t{1}}) {
    std::int64_t in = p.input_dim;
    for (const int width : p.hidden) {
      param_count += (in + 1) * width;
      in = width;
    }
    param_count += (in + 1) * out;
  }
  if (param_count > kMaxParams) {
    r.Fail("architecture",
           fmt::format("{} parameters; at most {} are read", param_count, kMaxParams));
  }

  const Json& features = r.At(doc, "", "features");
  try {
    p.features = FeatureKindFromString(r.String(features, "features", "map"));
  } catch (const InputError& e) {
    r.Fail("features.map", e.what());
  }
  p.feature_dim = static_cast<int>(r.Integer(features, "features", "dim", 1, kMaxDim));
  if (LearnedInputDim(p.feature_dim) != p.input_dim) {
    r.Fail("features.dim", fmt::format("{} features do not make the input of {} entries",
                                       p.feature_dim, p.input_dim));
  }
  if (r.String(features, "features", "context") != "target-relative") {
    r.Fail("features.context", "expected \"target-relative\"");
  }

  const Json& estimator = r.At(doc, "", "estimator");
  p.estimator = r.String(estimator, "estimator", "type");
  p.estimator_params = r.Params(estimator, "estimator", "params");
  const Json& task = r.At(doc, "", "task");
  p.task = r.String(task, "task", "type");
  p.task_params = r.Params(task, "task", "params");
  p.noise = r.String(task, "task", "noise");
  p.noise_params = r.Params(task, "task", "noise_params");

  const Json& norm = r.At(doc, "", "normalizer");
  Vec mean = r.Numbers(r.At(norm, "normalizer", "mean"), "normalizer.mean", p.input_dim);
  Vec var = r.Numbers(r.At(norm, "normalizer", "var"), "normalizer.var", p.input_dim);
  if ((var.array() < 0).any()) r.Fail("normalizer.var", "a variance is negative");
  const double count = r.Number(norm, "normalizer", "count");
  const double clip = r.Number(norm, "normalizer", "clip");
  if (count <= 0 || clip <= 0) r.Fail("normalizer", "count and clip must be > 0");
  p.normalizer = RunningNormalizer(std::move(mean), std::move(var), count, clip);

  const ActorCritic agent = p.MakeAgent();
  const Json& weights = r.At(doc, "", "weights");
  const Json& actor = r.At(weights, "weights", "actor");
  const Json& critic = r.At(weights, "weights", "critic");
  const Json& log_std = r.At(weights, "weights", "log_std");
  // Memory for the weights only once the file is known to hold them all.
  r.CheckLayerShapes(actor, "weights.actor", agent.actor());
  r.CheckLayerShapes(critic, "weights.critic", agent.critic());
  r.CheckLength(log_std, "weights.log_std", p.action_dim);
  p.params = Vec::Zero(agent.param_count());
  r.Layers(actor, "weights.actor", agent.actor(), p.params.data() + agent.actor_offset());
  r.Layers(critic, "weights.critic", agent.critic(), p.params.data() + agent.critic_offset());
  p.params.segment(agent.log_std_offset(), agent.action_dim()) =
      r.Numbers(log_std, "weights.log_std", p.action_dim);

  const Json& training = r.At(doc, "", "training");
  p.seed = static_cast<std::uint64_t>(r.Integer(training, "training", "seed", 0));
  p.steps = r.Integer(training, "training", "steps", 0);
  p.updates = r.Integer(training, "training", "updates", 0);
  p.wall_seconds = r.Number(training, "training", "wall_seconds");
  p.ppo_params = r.Params(training, "training", "ppo");
  const Json& build = r.At(doc, "", "beliefbench");
  p.beliefbench_version = r.String(build, "beliefbench", "version");
  p.git_commit = r.String(build, "beliefbench", "commit");
  return p;
}

PolicyFile ReadPolicyFile(const std::string& path) {
  return ParsePolicyFile(ReadTextFile(path), path);
}

}  // namespace bb
