#include "bb/reports/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "bb/core/error.h"

namespace bb {
namespace {

std::string Reason(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

mode_t CurrentUmask() {
  // umask() can only be read by setting it; restore it at once.
  const mode_t mask = ::umask(022);
  ::umask(mask);
  return mask;
}

// Writes the content to a fresh temporary beside `path`; returns the temporary's name.
std::string WriteTemporary(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  // Built with fmt rather than operator+: GCC 12 emits a false -Wrestrict for the latter.
  std::string name = (dir / fmt::format(".{}.tmp-XXXXXX", path.filename().string())).string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw InputError(path.string(), Reason("cannot create a file there"));
  const char* data = content.data();
  std::size_t left = content.size();
  bool ok = true;
  std::string reason;
  while (ok && left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      ok = false;
      reason = Reason("cannot write");
    } else {
      data += written;
      left -= static_cast<std::size_t>(written);
    }
  }
  if (ok && ::fchmod(fd, 0666 & ~CurrentUmask()) != 0) {
    ok = false;
    reason = Reason("cannot set permissions");
  }
  if (ok && ::fsync(fd) != 0) {
    ok = false;
    reason = Reason("cannot flush");
  }
  if (::close(fd) != 0 && ok) {
    ok = false;
    reason = Reason("cannot close");
  }
  if (!ok) {
    ::unlink(name.c_str());
    throw InputError(path.string(), reason);
  }
  return name;
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, const std::string& content) {
  WriteFilesAtomically({{path, content}});
}

void WriteFilesAtomically(const std::vector<OutputFile>& files) {
  std::vector<std::string> temporaries;
  try {
    for (const OutputFile& file : files)
      temporaries.push_back(WriteTemporary(file.path, file.content));
  } catch (...) {
    for (const std::string& name : temporaries) ::unlink(name.c_str());
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (std::rename(temporaries[i].c_str(), files[i].path.c_str()) != 0) {
      const std::string reason = Reason("cannot rename the temporary file into place");
      for (std::size_t j = i; j < files.size(); ++j) ::unlink(temporaries[j].c_str());
      throw InputError(files[i].path.string(), reason);
    }
  }
}

}  // namespace bb
