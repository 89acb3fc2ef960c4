// Checks every scheduling test makes of a result: that it is a solution, and that the
// schedule passes the independent checker with the objective the solver claims.
#pragma once

#include "server/scheduling/checker.h"
#include "server/scheduling/problem.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <variant>

namespace cobot::scheduling {

inline const Solution& solved(const SolveResult& result) {
  if (const auto* i = std::get_if<Infeasible>(&result)) ADD_FAILURE() << "infeasible: " << i->reason;
  if (const auto* v = std::get_if<Invalid>(&result)) ADD_FAILURE() << "invalid: " << v->message();
  static const Solution none;
  const auto* s = std::get_if<Solution>(&result);
  return s ? *s : none;
}

inline void expectValid(const Problem& p, const Solution& s) {
  EXPECT_THAT(checkSchedule(p, s.schedule), ::testing::IsEmpty());
  EXPECT_NEAR(objectiveOf(p, s.schedule), s.objective, 1e-6 * std::max(1.0, std::abs(s.objective)));
}

}  // namespace cobot::scheduling
