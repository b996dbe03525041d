#pragma once
// Write-then-rename for stage outputs: each output is written under a temporary name in the
// same directory and renamed into place only when the stage succeeded; the manifest is
// written last, so an interrupted stage never leaves a file that looks complete.
#include <string>
#include <vector>

#include "io/manifest.h"

namespace bonnet {

class StagedOutputs {
 public:
  StagedOutputs() = default;
  StagedOutputs(const StagedOutputs&) = delete;
  StagedOutputs& operator=(const StagedOutputs&) = delete;
  /// Removes temporaries of an uncommitted stage.
  ~StagedOutputs();

  /// Registers `final_path` and returns the temporary path to write it to
  /// ("<final>.tmp.<pid>"). Creates the parent directory.
  std::string stage(const std::string& final_path);

  /// Renames every temporary into place, records hashes in `manifest.outputs`, then writes
  /// the manifest atomically to `manifest_path()`. Throws IOError if an output is missing.
  void commit(Manifest& manifest);

  /// "<first output>.manifest.json"
  std::string manifest_path() const;
  const std::vector<std::string>& finals() const { return finals_; }

 private:
  std::vector<std::string> finals_;
  std::vector<std::string> temps_;
  bool committed_ = false;
};

/// Writes text to `path` through a temporary and rename.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace bonnet
