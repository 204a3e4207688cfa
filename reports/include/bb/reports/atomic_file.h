// Writing output files so that a reader never sees a half-written one.
#pragma once

#include <filesystem>
#include <string>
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

}  // namespace bb
