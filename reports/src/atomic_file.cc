#include "bb/reports/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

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

// Creates a fresh temporary beside `path`; returns its name and sets `fd`.
std::string CreateTemporary(const std::filesystem::path& path, int& fd) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  // Built with fmt rather than operator+: GCC 12 emits a false -Wrestrict for the latter.
  std::string name = (dir / fmt::format(".{}.tmp-XXXXXX", path.filename().string())).string();
  fd = ::mkstemp(name.data());
  if (fd < 0) throw InputError(path.string(), Reason("cannot create a file there"));
  return name;
}

// Writes all of `text` to `fd`; the reason on failure, empty on success.
std::string WriteAll(int fd, std::string_view text) {
  const char* data = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      return Reason("cannot write");
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  return {};
}

// Sets the mode, flushes and closes `fd` (closed in every case); the reason on failure.
std::string FinishTemporary(int fd) {
  std::string reason;
  if (::fchmod(fd, 0666 & ~CurrentUmask()) != 0) {
    reason = Reason("cannot set permissions");
  } else if (::fsync(fd) != 0) {
    reason = Reason("cannot flush");
  }
  if (::close(fd) != 0 && reason.empty()) reason = Reason("cannot close");
  return reason;
}

// Writes the content to a fresh temporary beside `path`; returns the temporary's name.
std::string WriteTemporary(const std::filesystem::path& path, const std::string& content) {
  int fd = -1;
  std::string name = CreateTemporary(path, fd);
  std::string reason = WriteAll(fd, content);
  if (reason.empty()) {
    reason = FinishTemporary(fd);
  } else {
    ::close(fd);
  }
  if (!reason.empty()) {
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
    for (const OutputFile& file : files) {
      temporaries.push_back(WriteTemporary(file.path, file.content));
    }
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

AtomicFileWriter::AtomicFileWriter(std::filesystem::path path) : path_(std::move(path)) {
  temporary_ = CreateTemporary(path_, fd_);
}

AtomicFileWriter::~AtomicFileWriter() { Discard(); }

void AtomicFileWriter::Discard() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(temporary_.c_str());
  fd_ = -1;
}

void AtomicFileWriter::Append(std::string_view text) {
  if (fd_ < 0) throw std::logic_error("AtomicFileWriter: Append after Commit or a failed write");
  const std::string reason = WriteAll(fd_, text);
  if (!reason.empty()) {
    Discard();
    throw InputError(path_.string(), reason);
  }
}

void AtomicFileWriter::Commit() {
  if (fd_ < 0) throw std::logic_error("AtomicFileWriter: Commit after Commit or a failed write");
  const int fd = std::exchange(fd_, -1);
  std::string reason = FinishTemporary(fd);
  if (reason.empty() && std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    reason = Reason("cannot rename the temporary file into place");
  }
  if (!reason.empty()) {
    ::unlink(temporary_.c_str());
    throw InputError(path_.string(), reason);
  }
}

}  // namespace bb
