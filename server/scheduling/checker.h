// Independent verification of a schedule against every constraint of its problem: each task
// exactly once, on a robot it may use, inside its window, with its service duration; one
// task at a time per robot with the travel between them; the robot's free time and start
// place; `first` tasks first; the return to a robot's end location in time; the load within
// the robot's capacity; each pickup and its delivery on one robot, the pickup first. Tests run it on
// every result; the server may run it before publishing.
#pragma once

#include "server/scheduling/problem.h"

#include <string>
#include <vector>

namespace cobot::scheduling {

// Human-readable violations, empty if the schedule is valid.
std::vector<std::string> checkSchedule(const Problem& problem, const Schedule& schedule);

// The objective value of the schedule's planned times (assumes it passes the checker).
double objectiveOf(const Problem& problem, const Schedule& schedule);

}  // namespace cobot::scheduling
