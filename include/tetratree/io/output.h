// Safe output files.
//
// AtomicFile and write_text_file serve one file: the content goes to a
// temporary beside the file's resolved target (symlinks followed, so a link is
// written through and kept) and is renamed onto it at the end, so a failed run
// never leaves a partial file. A special file (a device such as /dev/null, a
// FIFO) cannot be replaced by a rename: its content is staged in a temporary
// of the system's temporary directory and written into it in place on commit
// (which cannot be rolled back).
//
// OutputSet serves a whole run (the CLI's commands): every output is
// registered, with every input, before any work; an output that is the same
// file as an input or as another output is refused then; at the end the
// regular outputs are renamed together, once every one of them is complete,
// and the special ones written after that, so the outputs of a run appear all
// together or not at all (but for a special file, which is written in place).
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace tetratree {

// A path's extension in lower case, with its dot ("" if none).
std::string lower_extension(const std::string& path);
// Whether `path` names a special file: an existing device (/dev/null) or
// FIFO, links followed, or a stream name (/dev/stdout, /dev/stderr,
// /dev/fd/N, /proc/self/fd/N), which is written to that descriptor itself.
bool is_special_file(const std::string& path);
// The extension that names an output's format: the path's own; for a special
// file without one, `fallback` (so `-o /dev/stdout` writes the command's
// default format); else "".
std::string output_format(const std::string& path, const std::string& fallback);

// One output file. The temporary's name is short (".tt-<pid>-<n>" and the
// target's extension, in the target's directory), so any legal target name
// works, and writers that go by the extension can write to it.
class AtomicFile {
 public:
  // Creates the temporary; throws OutputError (missing directory, a directory
  // as target, no permission...). `format` (an extension) names the
  // temporary when the target has no extension of its own (output_format).
  explicit AtomicFile(std::string path, const std::string& format = "");
  ~AtomicFile();  // uncommitted: removes the temporary
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_; }  // where the writer writes
  bool special() const { return special_; }  // a device or FIFO: written in place on commit
  void commit();  // throws OutputError

 private:
  std::string path_, target_, temp_;
  bool special_ = false, committed_ = false;
};

// Writes text to a file through an AtomicFile; throws OutputError.
void write_text_file(const std::string& path, const std::string& text);

// The outputs of one run (see above).
class OutputSet {
 public:
  OutputSet();
  ~OutputSet();  // uncommitted: removes every temporary, touches no output
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // An input of the run (ignored if it does not exist: its reader reports that).
  void add_input(const std::string& path);
  // Registers an output (an empty path is ignored). Throws UsageError
  // "OUT: is the input IN ..." if it is the same file (device and inode,
  // through symlinks, or the same resolved path for a file not yet existing)
  // as an input, or as another output (two names of one character device,
  // e.g. /dev/null twice, are allowed); OutputError if it cannot be created.
  // `format`: as for AtomicFile (the default format of an extensionless special file).
  void add_output(const std::string& path, const std::string& format = "");
  // Where the writers write the registered output `path` (its temporary).
  const std::string& path(const std::string& output) const;
  // Renames every regular output onto its target, then writes the special
  // ones. Throws OutputError.
  void commit();

 private:
  struct Entry;
  std::vector<std::unique_ptr<Entry>> outputs_, inputs_;
};

}  // namespace tetratree
