// Checks of an output path, made before a command does any work, so that a path that cannot be
// written (or that would destroy an input) fails at once instead of after the computation.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace bb {

// The file that writing `text` (the value of `option`, e.g. "--out") will replace, after checking
// that it can be written: InputError naming the option for an empty path, "-" (standard output is
// not an output file here), a folder, a folder that does not exist, a folder where no file can be
// created (tried with a temporary file, removed at once: /proc, a read-only mount), and a path
// that is one of `inputs` (std::filesystem::equivalent, so another name of the same file, a hard
// link or a symbolic link to it, counts too). A symbolic link is written through: the result is
// the file it points to, so WriteFileAtomically replaces that file and keeps the link.
std::filesystem::path CheckOutputFile(const std::string& text, const std::string& option,
                                      const std::vector<std::filesystem::path>& inputs);

// Whether `path` is `folder` or lies anywhere below it, both resolved first (absolute, normalised,
// the existing part through symbolic links), so "a/../d/x" and a link into d are inside d.
bool IsInsideFolder(const std::filesystem::path& path, const std::filesystem::path& folder);

// `path` absolute, normalised and resolved through the symbolic links of its existing part,
// without a trailing separator (the form the checks above compare).
std::filesystem::path ResolvedPath(const std::filesystem::path& path);

}  // namespace bb
