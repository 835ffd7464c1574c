// Safe output files (see output.h).
#include "tetratree/io/output.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "tetratree/error.h"

namespace fs = std::filesystem;

namespace tetratree {
namespace {

std::string errno_text() { return std::strerror(errno); }

// The file a write to `path` lands in: symlinks followed (also a dangling
// one, to the file it would create), the directories made canonical.
std::string resolve(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) break;
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  const fs::path r = fs::weakly_canonical(p, ec);
  return ec ? p.string() : r.string();
}

bool write_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

// Creates an empty file with a fresh short name in `dir` and returns its path:
// ".tt-PID-N" and the target's extension (up to 16 characters), so that a
// writer that goes by the extension (write_mesh, write_model) writes the
// target's format into it; at most 4 + 10 + 1 + 20 + 16 characters.
std::string create_temporary(const fs::path& dir, const std::string& target, const std::string& format) {
  static std::atomic<unsigned long> counter{0};
  std::string ext = fs::path(target).extension().string();
  if (ext.empty()) ext = format;
  if (ext.size() > 16) ext.clear();
  for (int attempt = 0;; ++attempt) {
    const std::string name = ".tt-" + std::to_string(::getpid()) + "-" + std::to_string(++counter) + ext;
    const std::string temp = (dir / name).string();
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return temp;
    }
    if (errno != EEXIST || attempt == 100)  // EEXIST: a stale temporary of a dead process
      throw OutputError(target, "cannot create file (" + errno_text() + ")");
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// AtomicFile. A regular target's temporary is in the target's directory, so
// that commit() is a rename within one file system: the target holds either
// its old or its new content.

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

namespace {
// The descriptor a stream name stands for (/dev/stdout, /dev/stderr,
// /dev/fd/N, /proc/self/fd/N), or -1. Such an output is written to the
// descriptor itself: reopening the name of a redirected stream would start at
// the file's beginning, and renaming onto it would detach it from the shell.
int stream_fd(const std::string& path) {
  if (path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  for (const char* dir : {"/dev/fd/", "/proc/self/fd/"}) {
    const std::string d = dir;
    if (path.size() > d.size() && path.compare(0, d.size(), d) == 0 && path.size() - d.size() <= 6 &&
        path.find_first_not_of("0123456789", d.size()) == std::string::npos)
      return std::stoi(path.substr(d.size()));
  }
  return -1;
}
}  // namespace

bool is_special_file(const std::string& path) {
  struct stat st;
  if (stream_fd(path) >= 0) return true;
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

std::string output_format(const std::string& path, const std::string& fallback) {
  const std::string ext = lower_extension(path);
  if (!ext.empty() || !is_special_file(path)) return ext;
  return fallback;
}

AtomicFile::AtomicFile(std::string path, const std::string& format) : path_(std::move(path)) {
  // A special file is written through the name given, which the kernel
  // resolves (/dev/stdout may link to a pipe that has no path).
  special_ = is_special_file(path_);
  target_ = special_ ? path_ : resolve(path_);
  struct stat st;
  if (!special_ && ::stat(target_.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw OutputError(path_, "is a directory");
  std::error_code ec;
  const fs::path dir = special_ ? fs::temp_directory_path(ec) : fs::path(target_).parent_path();
  temp_ = create_temporary(dir.empty() ? fs::path(".") : dir, path_, special_ ? format : std::string());
}

AtomicFile::~AtomicFile() {
  if (!committed_) ::unlink(temp_.c_str());
}

void AtomicFile::commit() {
  if (committed_) return;
  if (!special_) {
    if (std::rename(temp_.c_str(), target_.c_str()) != 0)
      throw OutputError(path_, "cannot replace the file with the new one (" + errno_text() + ")");
    committed_ = true;
    return;
  }
  // In place: a device or a FIFO (the open waits for a FIFO's reader).
  const int in = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) throw OutputError(path_, "cannot read back the staged content (" + errno_text() + ")");
  const int stream = stream_fd(path_);
  if (stream >= 0) std::fflush(nullptr);  // what the process wrote to it before comes first
  const int out = stream >= 0 ? stream : ::open(target_.c_str(), O_WRONLY | O_CLOEXEC);
  if (out < 0) {
    ::close(in);
    throw OutputError(path_, "cannot open for writing (" + errno_text() + ")");
  }
  bool ok = true;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(in, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = n == 0;
      break;
    }
    if (!(ok = write_all(out, buf, static_cast<std::size_t>(n)))) break;
  }
  const int err = errno;
  ::close(in);
  if (stream < 0 && ::close(out) != 0) ok = false;
  if (!ok) throw OutputError(path_, std::string("write failed (") + std::strerror(err) + ")");
  ::unlink(temp_.c_str());
  committed_ = true;
}

void write_text_file(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  const int fd = ::open(file.temp_path().c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) throw OutputError(path, "cannot create file (" + errno_text() + ")");
  bool ok = write_all(fd, text.data(), text.size());
  int err = errno;
  if (::close(fd) != 0 && ok) {
    ok = false;
    err = errno;
  }
  if (!ok) throw OutputError(path, std::string("write failed (") + std::strerror(err) + ")");
  file.commit();
}

// ---------------------------------------------------------------------------
// OutputSet.

struct OutputSet::Entry {
  std::string path, resolved;
  bool exists = false, char_device = false;
  dev_t dev = 0;
  ino_t ino = 0;
  std::unique_ptr<AtomicFile> file;  // outputs only

  explicit Entry(const std::string& p) : path(p), resolved(resolve(p)) {
    struct stat st;
    if (::stat(p.c_str(), &st) == 0) {
      exists = true;
      char_device = S_ISCHR(st.st_mode);
      dev = st.st_dev;
      ino = st.st_ino;
    }
  }
  bool same_file(const Entry& o) const {
    if (exists && o.exists) return dev == o.dev && ino == o.ino;
    return resolved == o.resolved;
  }
};

OutputSet::OutputSet() = default;
OutputSet::~OutputSet() = default;

void OutputSet::add_input(const std::string& path) {
  if (!path.empty()) inputs_.push_back(std::make_unique<Entry>(path));
}

void OutputSet::add_output(const std::string& path, const std::string& format) {
  if (path.empty()) return;
  auto e = std::make_unique<Entry>(path);
  for (const auto& in : inputs_)
    if (e->same_file(*in))
      throw UsageError(path + ": is the input " + in->path + " (an input is never overwritten)");
  for (const auto& out : outputs_)
    if (e->same_file(*out) && !(e->char_device && out->char_device))
      throw UsageError(path + ": is also the output " + out->path + " (each output must be its own file)");
  e->file = std::make_unique<AtomicFile>(path, format);
  outputs_.push_back(std::move(e));
}

const std::string& OutputSet::path(const std::string& output) const {
  for (const auto& e : outputs_)
    if (e->path == output) return e->file->temp_path();
  throw InternalError("internal: OutputSet::path: '" + output + "' was not registered");
}

void OutputSet::commit() {
  for (bool special : {false, true})
    for (const auto& e : outputs_)
      if (e->file->special() == special) e->file->commit();
}

}  // namespace tetratree
