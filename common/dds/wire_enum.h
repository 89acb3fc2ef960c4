// Enums arriving from the wire may hold any value (internal to the convert files): unknown ones
// are clamped to a safe default so that validation, not undefined behaviour, reports them.
#pragma once

namespace cobot::dds {

template <typename Core, typename Wire>
Core enumFromWire(Wire w, Core max, Core fallback) {
  const auto v = static_cast<int>(w);
  return (v >= 0 && v <= static_cast<int>(max)) ? static_cast<Core>(v) : fallback;
}

}  // namespace cobot::dds
