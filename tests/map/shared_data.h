// Where the shared data sets live: $COBOT_DATA_DIR, else ../shared/data beside the checkout.
#pragma once

#include <cstdlib>
#include <filesystem>

namespace cobot::test {

inline std::filesystem::path sharedData(const std::filesystem::path& relative) {
  const char* dir = std::getenv("COBOT_DATA_DIR");
  const std::filesystem::path root =
      dir && *dir ? std::filesystem::path(dir) : std::filesystem::path(COBOT_SOURCE_DIR) / ".." / "shared" / "data";
  return root / relative;
}

inline std::filesystem::path ghc4VectorMap() { return sharedData("maps/ghc4/GHC4_vector.txt"); }

}  // namespace cobot::test
