// The folder of a command's result files (`run --out DIR`), replaced as a whole so that a reader
// sees every file of one run or none: never a mix of two runs, never a half-written set.
//
// Design (docs/file-formats.md, "Result folders"):
//  - A lock: DIR's parent holds ".DIR.lock", locked with flock(2) for the lifetime of the object
//    and deleted at its end. A second run into DIR is refused at once. The kernel drops the lock
//    when the process ends, however it ends, so a crash never leaves a stale lock (at most an
//    empty, unlocked file, which the next run reuses).
//  - Staging: the files are written into a fresh ".DIR.tmp-XXXXXX" beside DIR (same file system)
//    and flushed to disk.
//  - Commit: the staging folder is renamed onto DIR. rename(2) is atomic and replaces a missing or
//    empty DIR; a DIR that holds an earlier run's files is swapped with the staging folder in one
//    step (renameat2 RENAME_EXCHANGE, Linux), and the old files, now under the staging name, are
//    deleted. Where the exchange is not supported, DIR is first renamed aside: a reader may then
//    briefly find no DIR, never a mixed one.
//  - Anything else ends without a commit: the destructor deletes the staging folder, unless Keep()
//    was called (an interrupted run keeps its results database there, to be resumed). After a
//    crash (SIGKILL, power loss) the next run into DIR deletes the leftovers under the lock.
//  - Resuming (Leftovers::kAdopt): instead of deleting the leftovers, the newest staging folder
//    that holds a file named `adopt_file` becomes the staging folder, and is kept unless committed;
//    once committed, the other leftovers are deleted.
// Because the commit replaces DIR, a DIR holding anything other than result files (an input, a
// user's notes) is refused before any work.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace bb {

class ResultFolder {
 public:
  // What a result folder may hold: its top-level entries, by name, and whether each is a folder.
  struct Entry {
    std::string name;
    bool folder = false;
  };
  // What to do with the staging folders that interrupted or killed runs left beside the target.
  enum class Leftovers { kDelete, kAdopt };

  // Resolves `target` (a symbolic link to a folder is written through), creates its parent
  // folders, takes the lock, deletes the leftovers of interrupted runs and creates the staging
  // folder. InputError naming `option` and the path for: an empty path or "-", a path that exists
  // and is not a folder, a folder holding anything but `allowed` entries, a folder that contains
  // one of `inputs` (the commit would delete it), a lock held by another process, and any folder
  // or file that cannot be created.
  // With Leftovers::kAdopt nothing is deleted and no staging folder is created: the newest
  // leftover staging folder holding `adopt_file` is adopted (adopted() says whether there was one;
  // without one, staging() is empty and nothing may be written).
  ResultFolder(const std::filesystem::path& target, const std::vector<Entry>& allowed,
               const std::vector<std::filesystem::path>& inputs, const std::string& option,
               Leftovers leftovers = Leftovers::kDelete, const std::string& adopt_file = "");
  ResultFolder(const ResultFolder&) = delete;
  ResultFolder& operator=(const ResultFolder&) = delete;
  // Without a commit: deletes the staging folder (unless kept or adopted). Releases the lock.
  ~ResultFolder();

  bool adopted() const { return adopted_; }
  // The staging folder outlives this object (an interrupted run's database, to be resumed).
  void Keep() { keep_ = true; }
  // Deletes everything in the staging folder except the entries whose names start with
  // `kept_prefix` (the database and its -wal and -shm files): before an adopted folder's files are
  // written afresh, and when an interrupted run keeps only its database.
  void ClearStagingExcept(const std::string& kept_prefix);

  // Where the files will be once committed (resolved, absolute).
  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& staging() const { return staging_; }

  // Writes `content` to staging()/relative (creating its folders), flushed to disk.
  // InputError naming the final path when that fails.
  void Write(const std::filesystem::path& relative, const std::string& content);

  // Moves the staged files into place (see above); InputError when a rename fails, and then
  // target() is as it was. At most once.
  void Commit();

 private:
  // Takes the lock on lock_path_ (InputError when another process holds it).
  void Lock(const std::string& where);
  // Deletes the staging folder unless committed, and deletes and releases the lock file.
  void Release();

  std::string option_;
  std::filesystem::path target_;
  std::filesystem::path staging_;
  std::filesystem::path lock_path_;
  int lock_fd_ = -1;
  bool committed_ = false;
  bool adopted_ = false;
  bool keep_ = false;
};

}  // namespace bb
