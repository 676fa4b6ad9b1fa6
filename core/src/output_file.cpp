/// @file output_file.cpp
/// OutputFile (output_file.hpp): a temporary beside the target written through a glibc cookie
/// stream whose write function records the first errno, then renamed into place.
#include "motomu/core/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "motomu/core/error.hpp"

namespace motomu {

namespace {

std::atomic<int> g_write_failure{0};
std::string g_write_failure_suffix;  // the test hook's file filter (set while no writes run)
std::atomic<unsigned> g_counter{0};

std::string reason(int err) { return err ? std::strerror(err) : "unknown error"; }

}  // namespace

namespace testing {
void setOutputWriteFailure(int errno_value, const std::string& path_suffix) {
  g_write_failure_suffix = path_suffix;
  g_write_failure = errno_value;
}
}  // namespace testing

struct OutputFile::State {
  std::string path, key, tmp;
  int fd = -1;
  std::FILE* stream = nullptr;
  int error = 0;  ///< errno of the first failed write or close
  bool committed = false;

  void record(int err) {
    if (error == 0) error = err ? err : EIO;
  }
  /// Writes all of `n` bytes to the descriptor (the stream's and writeRaw's path).
  long writeAll(const char* data, std::size_t n) {
    if (error != 0) {
      errno = error;
      return -1;
    }
    std::size_t done = 0;
    while (done < n) {
      const int injected = g_write_failure.load();
      if (injected != 0 && path.size() >= g_write_failure_suffix.size() &&
          path.compare(path.size() - g_write_failure_suffix.size(), std::string::npos,
                       g_write_failure_suffix) == 0) {
        record(injected);
        errno = injected;
        return -1;
      }
      const ssize_t w = ::write(fd, data + done, n - done);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        record(w < 0 ? errno : ENOSPC);
        errno = error;
        return -1;
      }
      done += static_cast<std::size_t>(w);
    }
    return static_cast<long>(done);
  }
  /// Closes the stream and the descriptor; records the first error.
  void closeAll() noexcept {
    if (stream) {
      if (std::fclose(stream) != 0) record(errno);
      stream = nullptr;
    }
    if (fd >= 0) {
      if (::close(fd) != 0) record(errno);
      fd = -1;
    }
  }
};

namespace {
ssize_t cookieWrite(void* cookie, const char* data, size_t n) {
  const long w = static_cast<OutputFile::State*>(cookie)->writeAll(data, n);
  return w < 0 ? 0 : static_cast<ssize_t>(w);  // 0: glibc sets the stream's error flag
}
}  // namespace

OutputFile::OutputFile(const std::string& path, const std::string& key)
    : s_(std::make_unique<State>()) {
  namespace fs = std::filesystem;
  s_->path = path, s_->key = key;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw InputError(path, 0, key, "is a directory: expected a file name");
  }
  const fs::path p(path);
  const fs::path dir = p.parent_path();
  s_->tmp = (dir / ("." + p.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                    std::to_string(g_counter++)))
                .string();
  s_->fd = ::open(s_->tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC,
                  0666);  // as fopen: umask applies
  if (s_->fd < 0) {
    const int err = errno;
    throw InputError(path, 0, key, "cannot create a temporary file beside it: " + reason(err));
  }
}

OutputFile::OutputFile(OutputFile&& other) noexcept = default;

OutputFile::~OutputFile() { discard(); }

std::FILE* OutputFile::stream() {
  if (!s_->stream) {
    if (s_->fd < 0) throw std::logic_error("OutputFile::stream after commit or discard");
    cookie_io_functions_t io{};
    io.write = &cookieWrite;
    s_->stream = fopencookie(s_.get(), "w", io);
    if (!s_->stream) {
      const int err = errno;
      throw InputError(s_->path, 0, s_->key, "cannot write the file: " + reason(err));
    }
  }
  return s_->stream;
}

void OutputFile::write(std::string_view text) {
  std::FILE* f = stream();
  if (std::fwrite(text.data(), 1, text.size(), f) != text.size() || s_->error != 0) {
    const int err = s_->error ? s_->error : EIO;
    discard();
    throw InputError(s_->path, 0, s_->key, "cannot write the file: " + reason(err));
  }
}

long OutputFile::writeRaw(const void* data, std::size_t n) {
  return s_->writeAll(static_cast<const char*>(data), n);
}

int OutputFile::descriptor() const { return s_->fd; }

void OutputFile::recordError(int errno_value) { s_->record(errno_value); }

void OutputFile::commit() {
  if (s_->committed) return;
  if (s_->fd < 0) throw std::logic_error("OutputFile::commit after discard");
  if (s_->stream && (std::fflush(s_->stream) != 0 || std::ferror(s_->stream))) {
    s_->record(errno);
  }
  s_->closeAll();
  if (s_->error == 0 && std::rename(s_->tmp.c_str(), s_->path.c_str()) != 0) s_->record(errno);
  if (s_->error != 0) {
    const int err = s_->error;
    ::unlink(s_->tmp.c_str());
    throw InputError(s_->path, 0, s_->key, "cannot write the file: " + reason(err));
  }
  s_->committed = true;
}

void OutputFile::discard() noexcept {
  if (!s_ || s_->committed || s_->tmp.empty()) return;
  s_->closeAll();
  ::unlink(s_->tmp.c_str());
  s_->tmp.clear();
}

const std::string& OutputFile::path() const { return s_->path; }
const std::string& OutputFile::temporaryPath() const { return s_->tmp; }
const std::string& OutputFile::key() const { return s_->key; }
bool OutputFile::committed() const { return s_->committed; }

void writeFileAtomically(const std::string& path, std::string_view text, const std::string& key) {
  OutputFile out(path, key);
  out.write(text);
  out.commit();
}

OutputFile& OutputSet::add(const std::string& path, const std::string& key) {
  files_.emplace_back(path, key);
  return files_.back();
}

void OutputSet::addText(const std::string& path, std::string_view text, const std::string& key) {
  add(path, key).write(text);
}

void OutputSet::commit() {
  // First every temporary complete and closed (its errors found), then the renames.
  for (OutputFile& f : files_) {
    if (f.s_->stream && (std::fflush(f.s_->stream) != 0 || std::ferror(f.s_->stream))) {
      f.s_->record(errno);
    }
    f.s_->closeAll();
    if (f.s_->error != 0) {
      const int err = f.s_->error;
      const std::string path = f.path(), key = f.key();
      files_.clear();  // removes every temporary
      throw InputError(path, 0, key, "cannot write the file: " + reason(err));
    }
  }
  for (OutputFile& f : files_) {
    if (std::rename(f.s_->tmp.c_str(), f.path().c_str()) != 0) {
      const int err = errno;
      const std::string path = f.path(), key = f.key();
      files_.clear();
      throw InputError(path, 0, key, "cannot write the file: " + reason(err));
    }
    f.s_->committed = true;
  }
  files_.clear();
}

}  // namespace motomu
