// Reading a user's model file (YAML) and logged data (CSV). See docs/file-formats.md.
#pragma once

#include <string>
#include <vector>

#include "bb/core/linear_model.h"
#include "bb/core/system_model.h"
#include "bb/core/trajectory.h"

namespace YAML {
class Node;
}

namespace bb {

// Keys: A (n x n), optional B (n x m), C (p x n), process_noise and observation_noise each
// {box: [half-widths]} or {ellipsoid: [[shape]]}, initial_set {center, shape} or {center, box}.
// Anything else, a missing key, a size mismatch, a negative half-width, a non-PSD shape, NaN or
// infinity: InputError naming the file and key.
LinearModel ReadModelFile(const std::string& path);
// The same for a model file's text; `where` names it in messages (ReadModelFile passes the path).
LinearModel ParseModelFile(const std::string& text, const std::string& where);
// The same for a document already in memory (the Python module builds one from numpy arrays):
// the same checks and messages, without a line and column where the node has none.
LinearModel ModelFromNode(const YAML::Node& root, const std::string& where);

// Header t,u0..u{m-1},y0..y{p-1}[,x0..x{n-1}] in this order (a UTF-8 byte-order mark before it is
// ignored). Row t: y_t (all y cells empty = no observation), u_t; the t column strictly
// increasing. Wrong header, wrong cell count, a non-number, NaN or infinity, a t that does not
// increase, lines that end in CR only: InputError naming the file and row (1-based line number,
// "d.csv:10"). `file_lines`, when given, receives the file line of each step, so that later
// messages about step t use the same numbering.
Trajectory ReadDataFile(const std::string& path, const SystemModel& model,
                        std::vector<int>* file_lines = nullptr);
// The same for a data file's text; `where` names it in messages ("<where>:10").
Trajectory ParseDataFile(const std::string& text, const std::string& where,
                         const SystemModel& model, std::vector<int>* file_lines = nullptr);

}  // namespace bb
