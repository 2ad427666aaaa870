#pragma once
/// @file output_stage.h
/// All-or-nothing output sets for the subcommands (DESIGN §5, docs/robustness.md row 32).
///
/// Each output file of lsmap is written atomically (lsmap::write_file_atomically),
/// but a command that writes several files must not leave some of them behind
/// when a later one fails. An OutputStage collects the files of one run in a
/// hidden staging folder beside each destination (`<folder>/.lsmap-staging-XXXXXX`,
/// made by mkdtemp, so that moving a file into place is one rename(2) on one file
/// system) and moves them into place only in commit(), after checking every
/// destination. Until commit() succeeds nothing is visible under the
/// destinations' names; if the run fails (an exception unwinds past the stage,
/// or commit() throws), the destructor removes the staging folders and any output
/// folder the stage created, and existing files keep their old contents.

#include <map>
#include <string>
#include <vector>

namespace lsmap::cli {

/// Blocks SIGINT/SIGTERM in the calling thread (call it before any other thread
/// exists, so that all inherit the mask) and starts a thread that takes them:
/// it removes the registered temporary files, staging folders and the output
/// folders an OutputStage made (lsmap/io/cleanup_registry.h), then exits with
/// 128 + the signal (130 for SIGINT, 143 for SIGTERM). A signal that arrives
/// while OutputStage::commit() moves files into place is taken when the commit
/// is complete (the outputs are then all there), so an output set is never left
/// half moved. No computation is interrupted by a handler.
void install_cleanup_on_signals();

/// What the lsmap command sets up first: install_cleanup_on_signals() for every
/// subcommand but `pick` (which takes both signals itself and exits 0), and input
/// tracking (lsmap/io/input_file.h), so that no output replaces an input.
void prepare_run(int argc, char** argv);

/// Prefix of the staging folders: `.lsmap-staging-<pid>-XXXXXX`.
constexpr const char* staging_prefix = ".lsmap-staging-";

/// Stages the output files of one command run; see the file comment.
class OutputStage {
 public:
  OutputStage() = default;
  /// Removes whatever was staged and not committed, then the folders create_folder()
  /// made (if they are empty). Never throws.
  ~OutputStage();
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;

  /// Makes `folder` (and missing parents) if it does not exist, remembering the
  /// ones it made so that a failed run removes them again. Throws InputError
  /// naming `folder` if it cannot be made or names something that is not a folder
  /// (`afile: cannot create the output folder (Not a directory)`).
  void create_folder(const std::string& folder);

  /// Where to write the output that is to end up at `destination`: a path of the
  /// same file name in the staging folder of the destination's folder (made on
  /// first use; that folder must exist, see create_folder()). On first use of a
  /// folder, staging folders there whose process is gone (a run killed with
  /// SIGKILL) are removed. Throws InputError
  /// naming the folder if the staging folder cannot be made, UsageError if
  /// `destination` was staged already (two outputs of one run on one path).
  std::string path_for(const std::string& destination);

  /// Moves every staged file onto its destination. First checks all of them
  /// (each staged file exists, no destination is a folder, every destination
  /// folder is writable) and throws InputError naming the first destination that
  /// fails, before anything is moved. Then renames the files one by one; should a
  /// rename still fail, the ones already moved are put back (the earlier file, if
  /// there was one, is restored from a hard link kept in the staging folder) and
  /// InputError names the destination. Afterwards the staging folders are gone.
  void commit();

  /// Final destinations staged so far, in path_for() order.
  const std::vector<std::string>& destinations() const { return destinations_; }

 private:
  struct Entry {
    std::string staged;       ///< the file in the staging folder
    std::string destination;  ///< where commit() moves it
    std::string backup;       ///< hard link to the file `destination` held before (if any)
    bool existed = false;     ///< `destination` named a file before commit()
    bool moved = false;
  };
  void clean_up() noexcept;

  std::map<std::string, std::string> staging_;  ///< destination folder -> its staging folder
  std::vector<int> cleanup_handles_;            ///< lsmap::register_cleanup() handles
  std::vector<Entry> entries_;
  std::vector<std::string> destinations_;
  std::vector<std::string> created_folders_;  ///< by create_folder(), outermost first
  bool committed_ = false;
};

}  // namespace lsmap::cli
