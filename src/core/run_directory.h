// Atomic output directories. A run (or report, render, snapshot) writes into a
// staging directory next to its destination and renames it into place only when it
// is complete, so an existing directory is replaced only by a complete new one and
// an interrupted or failed run leaves nothing half-written behind.
#pragma once

#include <string>

namespace stonewalk {

class StagedDirectory {
 public:
  // Creates "<final>.partial-<pid>" beside `final_path`. Throws InputError (key
  // "--out") when the parent directory does not exist or is not writable.
  explicit StagedDirectory(const std::string& final_path);
  ~StagedDirectory();  // removes the staging directory unless committed
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::string& path() const { return staging_; }
  const std::string& final_path() const { return final_; }

  // Replaces `final_path` with the staging directory (an existing one is moved
  // aside first and deleted only after the rename succeeded).
  void Commit();

 private:
  std::string final_;
  std::string staging_;
  bool committed_ = false;
};

}  // namespace stonewalk
