// What the map tests share: the default map, loaded once, and where the shared data sets live
// ($COBOT_DATA_DIR, else ../shared/data beside the checkout).
#pragma once

#include "common/map.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace cobot::test {

inline const Map& defaultMap() {
  static const Map map = [] {
    auto result = loadMap(defaultMapPath());
    if (auto* e = std::get_if<MapError>(&result)) ADD_FAILURE() << e->message();
    return std::holds_alternative<Map>(result) ? std::get<Map>(result) : Map();
  }();
  return map;
}

inline std::filesystem::path sharedData(const std::filesystem::path& relative) {
  const char* dir = std::getenv("COBOT_DATA_DIR");
  const std::filesystem::path root =
      dir && *dir ? std::filesystem::path(dir) : std::filesystem::path(COBOT_SOURCE_DIR) / ".." / "shared" / "data";
  return root / relative;
}

inline std::filesystem::path ghc4VectorMap() { return sharedData("maps/ghc4/GHC4_vector.txt"); }

}  // namespace cobot::test
