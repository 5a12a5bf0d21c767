#pragma once
/// \file A command's output directory, written as one set: every file of a command is
/// written into a staging directory beside its target (`DIR/.ehsctl-stage-PID-N/`, with the
/// same relative names, so figures drawn by gnuplot from the data files find them), and
/// commit() moves them into DIR together. If a move fails, the files already moved are put
/// back as they were, so DIR holds the previous set or the new one, never a mix.
///
/// DIR/.ehsctl-manifest lists the files ehsctl wrote there last time; commit() removes those
/// the new set does not have (old figures after --no-figures, the folder of a controller a
/// smaller `compare` left out) and nothing else, so a user's own files in DIR are safe.
///
/// Every staging directory of the process is registered, so that an interrupted command
/// (SIGINT, SIGTERM) can remove what it had not committed: abandon_uncommitted_outputs().

#include <filesystem>
#include <string>
#include <vector>

namespace ehs::io {

class OutputDir {
 public:
  /// Creates `dir` if needed and a staging directory inside it. Throws std::runtime_error
  /// naming the directory when it cannot be created or written. The folders it creates are
  /// removed again (when empty) if the set is never committed.
  explicit OutputDir(std::filesystem::path dir);
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  /// Removes the staging directory and what it holds unless commit() succeeded, and then the
  /// folders the constructor made, if they are empty.
  ~OutputDir();

  /// Where the command writes its files, under their final relative names.
  [[nodiscard]] const std::filesystem::path& stage() const noexcept { return stage_; }
  /// The output directory itself.
  [[nodiscard]] const std::filesystem::path& target() const noexcept { return target_; }

  /// Moves every file of the stage into the target as one set, removes the files of the
  /// previous set that this one does not have, and writes the manifest. Throws
  /// std::runtime_error (with the target as it was) when a file cannot be moved.
  void commit();

  /// The files of the committed set, relative to target(), sorted.
  [[nodiscard]] const std::vector<std::string>& files() const noexcept { return files_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path stage_;
  std::filesystem::path created_;  ///< the topmost folder the constructor made ("" when none)
  std::vector<std::string> files_;
  bool committed_ = false;
};

/// The name of the manifest in an output directory.
inline constexpr const char* kManifestName = ".ehsctl-manifest";

/// Removes every staging directory not yet committed (and the folders made for it, when they
/// are empty), waiting for a commit in progress to finish first, and returns the output
/// directories they belonged to. For a signal handler
/// thread: after it, no further commit happens in this process.
std::vector<std::filesystem::path> abandon_uncommitted_outputs();

}  // namespace ehs::io
