// output_files.hpp — the files of one `scarp run`, written under temporary names (<name>.part) in the output
// directory and renamed to their final names when the run ends (also when it is interrupted). If the run fails,
// they are removed, and so is the directory if the run created it: a failed run leaves nothing behind.
#pragma once

#include <string>
#include <vector>

namespace scarp::native {

class OutputFiles {
 public:
  // Creates the directory (and its parents) if needed. Throws Error if it cannot. With `writes` false (the ranks
  // other than 0 of an MPI run) nothing is created, checked, renamed or removed: add() gives the same temporary
  // path as rank 0's (the files written by every rank together are opened there), commit and the removal on
  // failure do nothing.
  explicit OutputFiles(const std::string& directory, bool writes = true);
  ~OutputFiles();  // not committed: removes what was written
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  // Once a run has a checkpoint, a failure keeps its files (under their temporary names) for `scarp run --resume`.
  void keep_on_failure() { keep_ = true; }
  // Registers `name` (a file name in the directory); returns the temporary path to write it to.
  std::string add(const std::string& name);
  // fsync of every file written so far (sync_to_storage), e.g. before a checkpoint counts their records.
  void sync_to_storage() const;
  // Renames every file to its final name. The files must be closed.
  void commit();
  const std::string& directory() const { return directory_; }
  std::vector<std::string> final_paths() const;
  std::vector<std::string> names() const { return names_; }

 private:
  std::string directory_;
  std::vector<std::string> names_;  // file names, in the order added
  bool created_directory_ = false;
  bool committed_ = false;
  bool keep_ = false;
  bool writes_ = true;
};

// fsync of a file (its data on storage, not only in the kernel's cache: it survives a power cut, not only a kill);
// throws Error naming it if that fails.
void sync_to_storage(const std::string& path);
// fsync of a directory: a file renamed in it keeps its new name after a power cut.
void sync_directory_to_storage(const std::string& directory);

}  // namespace scarp::native
