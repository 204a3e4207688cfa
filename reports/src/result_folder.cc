#include "bb/reports/result_folder.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "bb/core/error.h"
#include "bb/reports/output_path.h"

namespace bb {
namespace fs = std::filesystem;
namespace {

std::string Errno() { return std::strerror(errno); }

mode_t CurrentUmask() {
  // umask() can only be read by setting it; restore it at once.
  const mode_t mask = ::umask(022);
  ::umask(mask);
  return mask;
}

// Flushes a folder's entries (a rename, a new file) to disk; best effort, as not every file
// system supports fsync on a folder.
void SyncFolder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// mkdtemp's template suffix: the leftovers of a run into `name` are ".name.tmp-" or ".name.old-"
// followed by exactly these six characters (so "res" never matches the staging of "res.tmp-x").
constexpr std::size_t kTemplateChars = 6;

bool IsLeftover(const std::string& entry, const std::string& name) {
  for (const char* kind : {".tmp-", ".old-"}) {
    const std::string prefix = "." + name + kind;
    if (entry.size() == prefix.size() + kTemplateChars && entry.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

}  // namespace

ResultFolder::ResultFolder(const fs::path& target, const std::vector<Entry>& allowed,
                           const std::vector<fs::path>& inputs, const std::string& option,
                           Leftovers leftovers, const std::string& adopt_file)
    : option_(option) {
  if (target.empty()) throw InputError(option, "is empty; give a folder name");
  if (target == "-") {
    throw InputError(option + " -", "is not a folder name (results are files in a folder)");
  }
  const std::string where = option + " " + target.string();
  std::error_code ec;
  // ResolvedPath goes through symbolic links, so a link to a folder is written through.
  target_ = ResolvedPath(target);
  if (!target_.has_filename() || target_.filename() == "." || target_.filename() == "..") {
    throw InputError(where, "names no folder of its own; give a folder name");
  }
  // The checks that need no lock come first, so a refusal leaves no trace at all.
  if (fs::exists(target_, ec) && !fs::is_directory(target_, ec)) {
    throw InputError(where, "exists and is not a folder");
  }
  for (const fs::path& input : inputs) {
    if (IsInsideFolder(input, target_)) {
      throw InputError(where, fmt::format("holds the input {}, which the results would replace; "
                                          "choose another folder",
                                          input.string()));
    }
  }
  if (fs::is_directory(target_, ec)) {
    for (const auto& entry : fs::directory_iterator(target_, ec)) {
      const std::string entry_name = entry.path().filename().string();
      const bool folder = entry.is_directory(ec);
      const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const Entry& e) {
        return e.name == entry_name && e.folder == folder && (folder || entry.is_regular_file(ec));
      });
      if (!known) {
        throw InputError(where, fmt::format("holds '{}', which is not a result file of a run; "
                                            "give a new or empty folder, or one a run wrote",
                                            entry_name));
      }
    }
    if (ec) throw InputError(where, "cannot list the folder: " + ec.message());
  }
  const fs::path parent = target_.parent_path();
  // A leftover to adopt lives in the parent folder: without one there is nothing to adopt, and
  // the caller refuses the run, so nothing (not even the parent) is created.
  if (leftovers == Leftovers::kAdopt && !fs::is_directory(parent, ec)) return;
  fs::create_directories(parent, ec);
  if (ec) throw InputError(where, "cannot create its parent folder: " + ec.message());

  const std::string name = target_.filename().string();
  lock_path_ = parent / fmt::format(".{}.lock", name);
  Lock(where);
  // From here on Release() must run on failure: the lock is held.
  try {
    if (leftovers == Leftovers::kAdopt) {
      // Under the lock no other run owns a staging folder of this target: the newest one with
      // the file is what the last interrupted run left.
      fs::file_time_type newest{};
      for (const auto& entry : fs::directory_iterator(parent, ec)) {
        const std::string entry_name = entry.path().filename().string();
        if (!IsLeftover(entry_name, name) || entry_name.rfind("." + name + ".tmp-", 0) != 0) {
          continue;
        }
        const fs::path file = entry.path() / adopt_file;
        if (!fs::is_regular_file(file, ec)) continue;
        const fs::file_time_type written = fs::last_write_time(file, ec);
        if (ec) continue;
        if (staging_.empty() || written > newest) {
          staging_ = entry.path();
          newest = written;
        }
      }
      adopted_ = !staging_.empty();
      return;
    }
    // Under the lock no other run owns a staging folder of this target: what is left is garbage.
    for (const auto& entry : fs::directory_iterator(parent, ec)) {
      if (IsLeftover(entry.path().filename().string(), name)) fs::remove_all(entry.path(), ec);
    }
    std::string staging = (parent / fmt::format(".{}.tmp-XXXXXX", name)).string();
    if (::mkdtemp(staging.data()) == nullptr) {
      throw InputError(where, "cannot create files in " + parent.string() + ": " + Errno());
    }
    staging_ = staging;
    // mkdtemp makes the folder private (0700); the results get a new folder's usual mode.
    ::chmod(staging_.c_str(), 0777 & ~CurrentUmask());
  } catch (...) {
    Release();
    throw;
  }
}

void ResultFolder::Lock(const std::string& where) {
  // The lock file is deleted when the lock is released (Release), so a finished run leaves none.
  // A process that opened it just before that deletion would lock a file no longer in the folder
  // while a third process creates and locks a new one: so after locking, check that the path
  // still names the locked file, and start again if it does not.
  for (int attempt = 0; attempt < 100; ++attempt) {
    lock_fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (lock_fd_ < 0) {
      throw InputError(where, fmt::format("cannot create {}: {}", lock_path_.string(), Errno()));
    }
    if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      const bool busy = errno == EWOULDBLOCK;
      const std::string reason = Errno();
      ::close(lock_fd_);
      lock_fd_ = -1;
      if (busy) {
        throw InputError(where, "is in use by another beliefbench run (it holds " +
                                    lock_path_.string() +
                                    "); wait for it to end or choose another folder");
      }
      throw InputError(where, fmt::format("cannot lock {}: {}", lock_path_.string(), reason));
    }
    struct stat held {};
    struct stat named {};
    if (::fstat(lock_fd_, &held) == 0 && ::stat(lock_path_.c_str(), &named) == 0 &&
        held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
      return;
    }
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
  throw InputError(where, "cannot lock " + lock_path_.string() + ": it keeps being replaced");
}

ResultFolder::~ResultFolder() { Release(); }

void ResultFolder::ClearStagingExcept(const std::string& kept_prefix) {
  if (staging_.empty()) throw std::logic_error("ResultFolder::ClearStagingExcept: no staging");
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(staging_, ec)) {
    if (entry.path().filename().string().rfind(kept_prefix, 0) != 0) {
      fs::remove_all(entry.path(), ec);
      if (ec) {
        throw InputError(entry.path().string(), "cannot delete the file: " + ec.message());
      }
    }
  }
  if (ec) throw InputError(staging_.string(), "cannot list the folder: " + ec.message());
}

void ResultFolder::Release() {
  if (!committed_ && !staging_.empty() && !keep_ && !adopted_) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
    staging_.clear();
  }
  if (lock_fd_ >= 0) {
    ::unlink(lock_path_.c_str());  // while still holding it: see Lock()
    ::close(lock_fd_);             // releases the flock
    lock_fd_ = -1;
  }
}

void ResultFolder::Write(const fs::path& relative, const std::string& content) {
  const fs::path final_path = target_ / relative;
  const fs::path path = staging_ / relative;
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) throw InputError(final_path.string(), "cannot create the folder: " + ec.message());
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw InputError(final_path.string(), "cannot create the file: " + Errno());
  const char* data = content.data();
  std::size_t left = content.size();
  std::string reason;
  while (reason.empty() && left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno != EINTR) reason = "cannot write: " + Errno();
    } else {
      data += written;
      left -= static_cast<std::size_t>(written);
    }
  }
  if (reason.empty() && ::fsync(fd) != 0) reason = "cannot flush: " + Errno();
  if (::close(fd) != 0 && reason.empty()) reason = "cannot close: " + Errno();
  if (!reason.empty()) throw InputError(final_path.string(), reason);
}

void ResultFolder::Commit() {
  if (committed_ || staging_.empty()) throw std::logic_error("ResultFolder::Commit: called twice");
  const std::string where = option_ + " " + target_.string();
  SyncFolder(staging_);
  const fs::path parent = target_.parent_path();
  if (::rename(staging_.c_str(), target_.c_str()) != 0) {
    if (errno != ENOTEMPTY && errno != EEXIST) {
      throw InputError(where, "cannot move the results into place: " + Errno());
    }
    // An earlier run's files: swap both folders in one step, then delete the old one.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
      if (errno != EINVAL && errno != ENOSYS) {
        throw InputError(where, "cannot move the results into place: " + Errno());
      }
      // No exchange on this file system: the old folder moves aside first.
      std::string old =
          (parent / fmt::format(".{}.old-XXXXXX", target_.filename().string())).string();
      if (::mkdtemp(old.data()) == nullptr || ::rename(target_.c_str(), old.c_str()) != 0) {
        throw InputError(where, "cannot move the earlier results aside: " + Errno());
      }
      if (::rename(staging_.c_str(), target_.c_str()) != 0) {
        const std::string reason = Errno();
        ::rename(old.c_str(), target_.c_str());  // put the earlier results back
        throw InputError(where, "cannot move the results into place: " + reason);
      }
      staging_ = old;  // what is left to delete
    }
    std::error_code ignored;
    fs::remove_all(staging_, ignored);  // the earlier results
  }
  committed_ = true;
  staging_.clear();
  if (adopted_) {
    // The resumed run is in place: any older leftover is garbage now.
    std::error_code ignored;
    const std::string name = target_.filename().string();
    for (const auto& entry : fs::directory_iterator(parent, ignored)) {
      if (IsLeftover(entry.path().filename().string(), name)) fs::remove_all(entry.path(), ignored);
    }
  }
  SyncFolder(parent);
}

}  // namespace bb
