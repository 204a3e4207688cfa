// Writing output files so that a reader never sees a half-written one.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace bb {

struct OutputFile {
  std::filesystem::path path;
  std::string content;
};

// Writes `content` to a temporary file in the same directory as `path` (".<name>.tmp-XXXXXX"),
// flushes it to disk and renames it over `path`: rename within one directory is atomic on POSIX,
// so `path` holds either its old content or all of the new one. The file gets mode 0666 & ~umask.
// On failure the temporary file is removed and InputError(path, reason) is thrown; the directory
// must exist.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

// Writes every file's temporary first and renames them only when all were written, so a failure
// (a full disk, a missing directory) leaves none of the outputs behind. The renames themselves are
// each atomic; if one of them fails the remaining temporaries are removed before the throw.
void WriteFilesAtomically(const std::vector<OutputFile>& files);

// The streaming form of WriteFileAtomically, for an output too large to hold in memory: the
// pieces go to the same kind of temporary beside `path` as they are appended, and Commit() flushes
// it to disk and renames it over `path`. Destroyed without a Commit (an exception, an interrupt),
// it removes the temporary, so `path` keeps its old content or does not appear. Errors are
// InputError(path, reason), and the temporary is removed before they are thrown.
class AtomicFileWriter {
 public:
  // Creates the temporary; the directory must exist.
  explicit AtomicFileWriter(std::filesystem::path path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void Append(std::string_view text);
  // Sets the mode (0666 & ~umask), flushes, closes and renames into place. Once only: after a
  // Commit or a failed Append, Append and Commit throw std::logic_error.
  void Commit();

 private:
  void Discard();  // closes and removes the temporary (no-op once committed or discarded)

  std::filesystem::path path_;
  std::string temporary_;
  int fd_ = -1;
};

}  // namespace bb
