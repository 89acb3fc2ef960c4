// A task as JSON, one shape for every client that prints or serves tasks (cobotctl --json, the
// website's API): the fields, the stops, with the times written as the caller's `time` says
// (ISO 8601 text, or fleet milliseconds). Header-only; needs nlohmann-json.
#pragma once

#include "common/task.h"
#include "common/time.h"

#include <nlohmann/json.hpp>

namespace cobot {

// A fleet time as ISO 8601 text, null when it is 0 (not set).
inline nlohmann::json isoOrNull(TimeMs t) {
  return t == 0 ? nlohmann::json(nullptr) : nlohmann::json(formatIso8601(t));
}

template <typename TimeField>
nlohmann::json taskJson(const Task& t, TimeField&& time) {
  nlohmann::json stops = nlohmann::json::array();
  for (const auto& s : t.stops)
    stops.push_back({{"place", s.place}, {"action", toString(s.action)}, {"object", s.object}});
  return {{"id", t.id},
          {"type", toString(t.type)},
          {"status", toString(t.status)},
          {"robot", t.robot},
          {"from", t.start_location},
          {"to", t.destination},
          {"object", t.object},
          {"message", t.message},
          {"stops", stops},
          {"owner", t.owner_name},
          {"email", t.owner_email},
          {"priority", t.priority},
          {"window_start", time(t.window_start)},
          {"window_end", time(t.window_end)},
          {"planned_start", time(t.planned_start)},
          {"planned_end", time(t.planned_end)}};
}

}  // namespace cobot
