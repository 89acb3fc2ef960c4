// The dialog benchmarks' data: the held-out phrasings (heldout_phrasings.tsv: utterance, intent,
// type and the slots) and the floor they are grounded on (bench_floor.tsv), read with errors that
// name the file and line.
#pragma once

#include "common/map.h"
#include "robot/dialog/parser.h"

#include <string>
#include <vector>

namespace cobot::dialog {

Map loadFloor(const std::string& path);

struct Example {
  std::string text;
  Intent intent;
  std::string type, destination, start, object, recipient, name;
};
std::vector<Example> loadExamples(const std::string& path);

}  // namespace cobot::dialog
