// output_files.hpp — the files of one `scarp run`, written under temporary names (<name>.part) in the output
// directory and renamed to their final names when the run ends (also when it is interrupted). If the run fails,
// they are removed, and so is the directory if the run created it: a failed run leaves nothing behind.
#pragma once

#include <string>
#include <vector>

namespace scarp::native {

class OutputFiles {
 public:
  // Creates the directory (and its parents) if needed. Throws Error if it cannot.
  explicit OutputFiles(const std::string& directory);
  ~OutputFiles();  // not committed: removes what was written
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  // Registers `name` (a file name in the directory); returns the temporary path to write it to.
  std::string add(const std::string& name);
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
};

}  // namespace scarp::native
