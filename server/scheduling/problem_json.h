// The scheduling problem as a JSON file (read and written), and the offline entry point
// `cobotctl solve PROBLEM.json` calls. The format is documented in README.md next to this
// header; server/scheduling/examples/ has an example.
#pragma once

#include "server/scheduling/problem.h"
#include "server/scheduling/service.h"
#include "server/scheduling/solver.h"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace cobot::scheduling {

struct ProblemFile {
  Problem problem;
  SolveOptions options;                // from "options" (defaults where absent)
  std::vector<std::string> locations;  // names of the matrix rows, if given
};

// Parses a problem file. Typed tasks ("type": GoToLocation, DeliverObject, ...) are reduced
// to blocks with `service` (overridable by the file's "service") and the file's matrix.
// Errors name the field ("tasks[2].window: expected [start, end] in ms"); unknown keys are
// errors too.
std::variant<ProblemFile, Invalid> parseProblem(std::string_view text, const ServiceTimes& service = {});

// The problem in block form (what parseProblem reads back to an equal Problem).
nlohmann::json problemToJson(const Problem& problem);

// A result as JSON: {"status": "solved" | "infeasible" | "invalid", ...} (see README.md).
nlohmann::json resultToJson(const SolveResult& result);

// Parses, solves with the file's options and returns the result as JSON.
nlohmann::json solveProblemFile(std::string_view text);

}  // namespace cobot::scheduling
