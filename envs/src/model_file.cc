#include "bb/envs/model_file.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <stdexcept>

#include "bb/core/box.h"
#include "bb/core/error.h"
#include "bb/core/linalg.h"
#include "bb/core/quote.h"
#include "bb/core/text_file.h"
#include "bb/yaml/strict_yaml.h"

namespace bb {
namespace {

using yaml::JoinKey;
using YamlReader = yaml::StrictReader;

bool Has(const std::vector<std::string>& keys, const std::string& key) {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

// Half-widths: `dim` entries, each >= 0.
Vec HalfWidths(const YamlReader& reader, const YAML::Node& node, const std::string& key, int dim,
               const char* dim_name) {
  Vec q = reader.Vector(node, key);
  if (q.size() != dim) {
    reader.Fail(
        node, key,
        fmt::format("expected {} entries (the {} dimension), got {}", dim, dim_name, q.size()));
  }
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (q(i) < 0) {
      reader.Fail(node[static_cast<std::size_t>(i)], fmt::format("{}[{}]", key, i),
                  fmt::format("negative half-width {}", q(i)));
    }
  }
  return q;
}

// A dim x dim symmetric positive semidefinite shape.
Mat Shape(const YamlReader& reader, const YAML::Node& node, const std::string& key, int dim,
          const char* dim_name) {
  Mat p = reader.Matrix(node, key);
  if (p.rows() != dim || p.cols() != dim) {
    reader.Fail(node, key,
                fmt::format("expected {} x {} (the {} dimension), got {} x {}", dim, dim, dim_name,
                            p.rows(), p.cols()));
  }
  if (!IsSymmetric(p)) {
    reader.Fail(node, key,
                fmt::format("not symmetric (largest |P - P^T| entry {:.3g})",
                            (p - p.transpose()).cwiseAbs().maxCoeff()));
  }
  if (!IsSymmetricPsd(p)) {
    const Mat sym = (p + p.transpose()) / 2;
    Eigen::SelfAdjointEigenSolver<Mat> eig(sym, Eigen::EigenvaluesOnly);
    if (!eig.eigenvalues().allFinite()) {
      // Entries near the largest double: the smallest eigenvalue would print as "nan".
      reader.Fail(node, key, "entries too large: an eigenvalue overflows a double");
    }
    reader.Fail(node, key,
                fmt::format("not positive semidefinite (smallest eigenvalue {:.3g})",
                            eig.eigenvalues().minCoeff()));
  }
  return p;
}

NoiseBound ReadNoise(const YamlReader& reader, const YAML::Node& node, const std::string& key,
                     int dim, const char* dim_name) {
  const std::vector<std::string> keys = reader.Keys(node, key, {"box", "ellipsoid"});
  if (keys.size() != 1) {
    reader.Fail(node, key,
                keys.empty() ? "expected one of box, ellipsoid"
                             : "expected exactly one of box, ellipsoid, got both");
  }
  try {
    if (keys[0] == "box") {
      return NoiseBound::MakeBox(HalfWidths(reader, node["box"], key + ".box", dim, dim_name));
    }
    return NoiseBound::MakeEllipsoid(
        Shape(reader, node["ellipsoid"], key + ".ellipsoid", dim, dim_name));
  } catch (const std::invalid_argument& e) {
    // Not reached after the checks above; kept so a stricter core check still yields one line.
    reader.Fail(node[keys[0]], JoinKey(key, keys[0]), e.what());
  }
}

Ellipsoid ReadInitialSet(const YamlReader& reader, const YAML::Node& node, int n) {
  const std::string key = "initial_set";
  const std::vector<std::string> keys =
      reader.Keys(node, key, {"center", "shape", "box"}, {"center"});
  const bool has_shape = Has(keys, "shape");
  const bool has_box = Has(keys, "box");
  if (has_shape == has_box) {
    reader.Fail(
        node, key,
        has_shape ? "expected exactly one of shape, box, got both" : "expected one of shape, box");
  }
  const Vec center = reader.Vector(node["center"], key + ".center");
  if (center.size() != n) {
    reader.Fail(node["center"], key + ".center",
                fmt::format("expected {} entries (the state dimension), got {}", n, center.size()));
  }
  try {
    if (has_shape) {
      return Ellipsoid(center, Shape(reader, node["shape"], key + ".shape", n, "state"));
    }
    const Vec q = HalfWidths(reader, node["box"], key + ".box", n, "state");
    // The box enters every estimator through its minimum-trace enclosing ellipsoid (a sound
    // outer bound of the box's axis segments).
    Ellipsoid set = Box::Centered(center, q).MinTraceEnclosingEllipsoid();
    if (!AllFinite(set.shape())) {
      reader.Fail(node["box"], key + ".box",
                  "half-widths too large: the enclosing ellipsoid's shape, (sum_j q_j) q_i on its "
                  "diagonal, overflows a double");
    }
    return set;
  } catch (const std::invalid_argument& e) {
    reader.Fail(node, key, e.what());
  }
}

LinearModel ReadModel(const YamlReader& reader, const YAML::Node& root) {
  const std::vector<std::string> keys =
      reader.Keys(root, "", {"A", "B", "C", "process_noise", "observation_noise", "initial_set"},
                  {"A", "C", "process_noise", "observation_noise", "initial_set"});
  LinearModel model;
  model.A = reader.Matrix(root["A"], "A");
  if (model.A.rows() != model.A.cols()) {
    reader.Fail(
        root["A"], "A",
        fmt::format("expected a square matrix, got {} x {}", model.A.rows(), model.A.cols()));
  }
  const int n = static_cast<int>(model.A.rows());
  if (Has(keys, "B")) {
    model.B = reader.Matrix(root["B"], "B");
    if (model.B.rows() != n) {
      reader.Fail(
          root["B"], "B",
          fmt::format("expected {} rows (the state dimension, from A), got {}", n, model.B.rows()));
    }
  } else {
    model.B = Mat(n, 0);
  }
  model.C = reader.Matrix(root["C"], "C");
  if (model.C.cols() != n) {
    reader.Fail(root["C"], "C",
                fmt::format("expected {} columns (the state dimension, from A), got {}", n,
                            model.C.cols()));
  }
  const int p = static_cast<int>(model.C.rows());
  model.process_noise = ReadNoise(reader, root["process_noise"], "process_noise", n, "state");
  model.observation_noise =
      ReadNoise(reader, root["observation_noise"], "observation_noise", p, "observation");
  model.initial_set = ReadInitialSet(reader, root["initial_set"], n);
  model.Validate(reader.file());
  return model;
}

}  // namespace

LinearModel ReadModelFile(const std::string& path) {
  return ParseModelFile(ReadTextFile(path), path);
}

LinearModel ParseModelFile(const std::string& text, const std::string& where) {
  return ModelFromNode(yaml::Load(text, where), where);
}

LinearModel ModelFromNode(const YAML::Node& root, const std::string& where) {
  const YamlReader reader(where);
  if (root.IsNull()) {
    reader.Fail(root, "",
                "empty model (expected keys A, C, process_noise, observation_noise, "
                "initial_set and optionally B)");
  }
  try {
    return ReadModel(reader, root);
  } catch (const YAML::Exception& e) {
    // yaml-cpp reports structural surprises (e.g. an alias to nothing) as exceptions too.
    throw InputError(where, OneLineMessage(e.msg, 200));
  }
}

}  // namespace bb
