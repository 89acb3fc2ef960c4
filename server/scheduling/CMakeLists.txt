# The scheduler core: problem types, service times, solvers (heuristic, CBC MIP, one-robot
# dynamic program, brute force), checker, problem JSON. Pure: no DDS, no database, no clock reads but its own
# elapsed time. CBC stays inside mip.cc.
cobot_library(cobot_scheduling
  SRCS problem.cc route.cc service.cc checker.cc heuristic.cc diagnose.cc offer.cc brute_force.cc dynamic_program.cc mip.cc solver.cc
       problem_json.cc random_problem.cc
  DEPS cobot_common nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::CBC)
