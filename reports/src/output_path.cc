#include "bb/reports/output_path.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "bb/core/error.h"

namespace bb {
namespace fs = std::filesystem;

fs::path ResolvedPath(const fs::path& path) {
  std::error_code ec;
  fs::path resolved = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) resolved = fs::absolute(path, ec).lexically_normal();
  if (!resolved.has_filename() && resolved.has_relative_path()) resolved = resolved.parent_path();
  return resolved;
}

bool IsInsideFolder(const fs::path& path, const fs::path& folder) {
  const fs::path inner = ResolvedPath(path);
  const fs::path outer = ResolvedPath(folder);
  auto a = outer.begin();
  auto b = inner.begin();
  for (; a != outer.end(); ++a, ++b) {
    if (b == inner.end() || *a != *b) return false;
  }
  return true;
}

fs::path CheckOutputFile(const std::string& text, const std::string& option,
                         const std::vector<fs::path>& inputs) {
  if (text.empty()) throw InputError(option, "is empty; give a file name");
  const std::string where = option + " " + text;
  if (text == "-") {
    throw InputError(where, "standard output is not supported here; give a file name");
  }
  std::error_code ec;
  fs::path path = text;
  // Written through a symbolic link: the link stays, the file it names gets the new content.
  if (fs::is_symlink(fs::symlink_status(path, ec))) path = ResolvedPath(path);
  if (fs::is_directory(path, ec)) throw InputError(where, "is a folder; give a file name");
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) throw InputError(where, "its folder does not exist");
  for (const fs::path& input : inputs) {
    if (fs::equivalent(path, input, ec)) {
      throw InputError(
          where, fmt::format("is also an input file ({}); choose another name", input.string()));
    }
  }
  // The folder may exist and still refuse files (/proc, a read-only mount, no permission): try.
  std::string probe = (dir / fmt::format(".{}.tmp-XXXXXX", path.filename().string())).string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) {
    throw InputError(where, fmt::format("cannot create a file there: {}", std::strerror(errno)));
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return path;
}

}  // namespace bb
