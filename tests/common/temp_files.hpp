#pragma once
/// @file temp_files.hpp
/// Temporary files of the tests (motomu_test_support): every path holds the process id and
/// the running test's name, so parallel ctest processes and the tests of one process never
/// share a file, and each directory is removed when its test (or the process) ends.
#include <filesystem>
#include <string>

namespace motomu::test_support {

/// The running test's own directory, TMP/motomu_PID_SUITE_TEST ('/' of parameterised names
/// -> '_'); outside a test body (SetUpTestSuite) TMP/motomu_PID_SUITE, outside any suite
/// TMP/motomu_PID_process. Created on first use; removed, with everything in it, when that
/// test ends (the suite's when the suite ends, the process's when the test program ends).
std::filesystem::path testDir();

/// testDir() / name as a directory, created (name may hold '/').
std::filesystem::path tempDir(const std::string& name);

/// testDir() / name, its parent directories created (name may hold '/').
std::filesystem::path tempPath(const std::string& name);

/// Writes `text` to tempPath(name) (replacing the file) and returns that path.
/// @throws std::runtime_error if the file cannot be written.
std::filesystem::path writeTempFile(const std::string& name, const std::string& text);

/// Writes `text` to `path` (replacing the file), its parent directories created.
/// @throws std::runtime_error if the file cannot be written.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

/// The whole content of a text file ("" if it cannot be read).
std::string readTextFile(const std::filesystem::path& path);

/// A directory shared by the tests of one process (a suite's fixture files written once):
/// TMP/motomu_PID_NAME, created (not emptied); removed when the test program ends.
std::filesystem::path scratchDir(const std::string& name);

}  // namespace motomu::test_support
