#pragma once
/// @file output_file.hpp
/// The one way motomu writes a file: into a temporary file beside the target, every write and
/// the close checked, renamed onto the target only when all of it succeeded (docs/reliability.md,
/// "Output files"). A failed or abandoned output leaves no file under its final name and no
/// temporary; the error names the reason (`strerror`, e.g. "No space left on device").

#include <cstddef>
#include <cstdio>
#include <deque>
#include <memory>
#include <string>
#include <string_view>

namespace motomu {

/// An output file being written. Not copyable; movable.
///
/// Example:
/// ```
/// OutputFile out("est.csv", "--out");
/// std::fprintf(out.stream(), "t,mu\n");
/// out.commit();  // or the destructor removes the temporary
/// ```
class OutputFile {
 public:
  /// Creates the temporary `DIR/.NAME.tmp-PID-N` beside `path` (same file system, so the
  /// rename is atomic). `key` is the option or key named in errors (e.g. "--out").
  /// @throws InputError(path, 0, key, "cannot create a temporary file beside it: REASON") when
  ///   the directory does not exist or cannot be written; "is a directory" when `path` is one.
  explicit OutputFile(const std::string& path, const std::string& key = "");
  OutputFile(OutputFile&& other) noexcept;
  OutputFile& operator=(OutputFile&&) = delete;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  /// Not committed: closes and removes the temporary (the target is left as it was).
  ~OutputFile();

  /// The buffered stream of the temporary (fprintf, fwrite). Its write errors are recorded with
  /// their errno and reported by commit(); a failed write makes the later ones fail too.
  std::FILE* stream();
  /// Writes `text` to the stream. @throws InputError naming the reason when a write failed.
  void write(std::string_view text);
  /// Writes raw bytes at the file descriptor's offset (for writers that seek, e.g. libsndfile's
  /// virtual I/O); the stream must not be used on the same file. Returns the bytes written, or
  /// -1 with the error recorded (reported by commit()).
  long writeRaw(const void* data, std::size_t n);
  /// The temporary's file descriptor (seek, read back; not for close).
  int descriptor() const;
  /// Records an error that a writer on descriptor() saw (errno value); commit() reports it.
  void recordError(int errno_value);

  /// Flushes and closes the temporary, checks that every write and the close succeeded, then
  /// renames it onto the target. @throws InputError(path, 0, key, "cannot write the file:
  /// REASON") on any failure, after removing the temporary.
  void commit();
  /// Closes and removes the temporary now (as the destructor does).
  void discard() noexcept;

  const std::string& path() const;
  const std::string& temporaryPath() const;
  const std::string& key() const;
  bool committed() const;

  struct State;  ///< opaque (output_file.cpp)

 private:
  friend class OutputSet;
  std::unique_ptr<State> s_;  ///< on the heap: the stream's cookie points at it across moves
};

/// Writes `text` to `path` through an OutputFile (temporary, checked, renamed).
/// @throws InputError naming `path`, `key` and the reason.
void writeFileAtomically(const std::string& path, std::string_view text,
                         const std::string& key = "");

/// Several outputs that appear together or not at all: each is written to its temporary; commit()
/// renames them in the order they were added (put the file whose presence means "complete",
/// e.g. summary.json, last), and only after every one was written without error.
class OutputSet {
 public:
  /// Adds an output; the reference stays valid until commit() or destruction.
  OutputFile& add(const std::string& path, const std::string& key = "");
  /// Adds an output holding `text`.
  void addText(const std::string& path, std::string_view text, const std::string& key = "");
  /// Checks and closes every temporary (the first error is thrown, every temporary removed),
  /// then renames them all in order.
  void commit();

 private:
  std::deque<OutputFile> files_;  // a deque: add() keeps earlier references valid
};

namespace testing {
/// Test hook (documented in docs/reliability.md): while `errno_value` is non-zero, every write of
/// an OutputFile whose path ends with `path_suffix` (every one if empty) fails with that errno
/// (e.g. ENOSPC, as on a full disk). Not for production use; not thread-safe.
void setOutputWriteFailure(int errno_value, const std::string& path_suffix = "");
}  // namespace testing

}  // namespace motomu
