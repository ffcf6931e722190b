// Where the tests find the public datasets (../shared/datasets by default) and small helpers.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace tetcast::testing {

// The configured data directory (TETCAST_DATA_DIR at run time, else at configure time).
inline std::string DataDir() {
  if (const char* env = std::getenv("TETCAST_DATA_DIR"); env && *env) return env;
  return TETCAST_DATA_DIR;
}

// Path of a dataset file, or "" if the data directory does not have it.
inline std::string DataFile(const std::string& rel) {
  const std::string p = DataDir() + "/" + rel;
  return std::filesystem::exists(p) ? p : "";
}

// True when a missing dataset must fail the test instead of skipping it: TETCAST_REQUIRE_DATA=1,
// which CI sets (.ci/run), since CI has the data and a skip there would hide a test that never ran.
// Anything else (unset, empty, "0") keeps the skip for users without the datasets.
inline bool DataRequired() {
  const char* env = std::getenv("TETCAST_REQUIRE_DATA");
  return env && *env && std::string(env) != "0";
}

inline std::string MissingDataMessage(const std::string& rel) {
  return "dataset file " + rel + " not found under " + DataDir() + "; set TETCAST_DATA_DIR" +
         (DataRequired() ? " (TETCAST_REQUIRE_DATA is set: a missing dataset is a failure)" : "");
}

// For a test that adds a dataset to its synthetic meshes when it is there: "" when it is absent,
// and then a failure (the test still runs its other meshes) when datasets are required.
inline std::string OptionalDataFile(const std::string& rel) {
  const std::string p = DataFile(rel);
  if (p.empty() && DataRequired()) ADD_FAILURE() << MissingDataMessage(rel);
  return p;
}

// Skips the current test with a notice when a dataset file is absent (a machine without
// ../shared); everything else in the suite still runs. Fails it instead when datasets are required.
#define TETCAST_REQUIRE_DATA(var, rel)                                                         \
  const std::string var = ::tetcast::testing::DataFile(rel);                                  \
  if (var.empty()) {                                                                          \
    if (::tetcast::testing::DataRequired()) GTEST_FAIL() << ::tetcast::testing::MissingDataMessage(rel); \
    GTEST_SKIP() << ::tetcast::testing::MissingDataMessage(rel);                              \
  }

// A scratch directory unique to the test, removed at the end.
class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("tetcast_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
             std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace tetcast::testing
