// cobot-train-intents: trains the dialog's intent model (intent_model.h) from the corpus
// (corpus.h) filled in from a map, and writes it. The build runs it on the shipped corpus and the
// default map; nothing is learned at run time.
//
//   cobot-train-intents --corpus robot/dialog/corpus/phrasings.tsv --map deploy/maps/office_floor.yaml --out MODEL
#include "common/map.h"
#include "robot/dialog/corpus.h"
#include "robot/dialog/intent_model.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <fstream>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app("cobot-train-intents: the dialog's intent model from its corpus");
  std::string corpus = cobot::dialog::defaultCorpusPath().string(), map_file = cobot::defaultMapPath().string(), out;
  int copies = 4;
  app.add_option("--corpus", corpus, "phrasings (TSV)")->capture_default_str();
  app.add_option("--map", map_file, "the map whose places and people fill the placeholders")->capture_default_str();
  app.add_option("--copies", copies, "fills per phrasing with placeholders")
      ->capture_default_str()
      ->check(CLI::Range(1, 50));
  app.add_option("--out", out, "where to write the model")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    auto loaded = cobot::loadMap(map_file);
    if (auto* error = std::get_if<cobot::MapError>(&loaded)) throw std::runtime_error(error->message());
    const auto& map = std::get<cobot::Map>(loaded);
    const auto phrasings = cobot::dialog::loadPhrasings(corpus);
    const auto start = std::chrono::steady_clock::now();
    const auto examples = cobot::dialog::examplesOf(phrasings, map, copies, 1);
    const auto model = cobot::dialog::IntentModel::train(examples);
    std::ofstream file(out);
    model.save(file);
    if (!file.flush()) throw std::runtime_error(out + ": cannot be written");
    std::cout << "cobot-train-intents: " << phrasings.size() << " phrasings, " << examples.size() << " examples, "
              << model.featureCount() << " features, trained in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s -> " << out
              << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cobot-train-intents: " << e.what() << "\n";
    return 1;
  }
}
