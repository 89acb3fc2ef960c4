// The intent model (robot/dialog/intent_model.h) measured, beside the grammar's intents
// (robot/dialog/parser.h):
// 1. 5-fold cross-validation on the corpus (robot/dialog/corpus/phrasings.tsv): folds by
//    phrasing (every fill of a phrasing is in one fold), trained on four filled from the default
//    map, tested on the fifth filled once; accuracy per intent and per register, calibration
//    (expected calibration error over 10 bins of the top probability), and the accuracy of the
//    grammar and of the combination (the model's intent where its probability is at least a
//    threshold, else the grammar's) for a few thresholds.
// 2. The held-out phrasings (benchmarks/dialog/heldout_phrasings.tsv, or --data DIR's, over that
//    folder's bench_floor.tsv, a building the model was not trained in): the model trained on the
//    whole corpus (as the build trains it), the grammar, and the combination.
// A confusion matrix of each is drawn as SVG (--svg DIR).
//
//   intent_benchmark [--data DIR] [--svg DIR] [--corpus FILE]
#include "benchmarks/dialog/bench_data.h"
#include "robot/dialog/corpus.h"
#include "robot/dialog/dialog_manager.h"
#include "robot/dialog/intent_model.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>

namespace cobot::dialog {
namespace {

constexpr std::array<double, 4> kThresholds{0.5, 0.7, 0.8, 0.9};

struct Judged {
  Intent truth, rules, model;
  double p = 0;  // the model's probability of its intent
  std::string register_;
  std::string text;
};

// As the dialog joins them (modelOverrides), at `threshold` and the dialog's floor.
Intent combined(const Judged& j, double threshold) {
  return modelOverrides(j.rules, j.model, j.p, threshold, DialogOptions{}.model_floor) ? j.model : j.rules;
}

double accuracy(const std::vector<Judged>& all, auto pick) {
  if (all.empty()) return 0.0;
  int ok = 0;
  for (const auto& j : all) ok += pick(j) == j.truth;
  return 100.0 * ok / static_cast<double>(all.size());
}

double calibrationError(const std::vector<Judged>& all) {
  std::array<double, 10> conf{}, right{}, n{};
  for (const auto& j : all) {
    const std::size_t b = std::min<std::size_t>(9, static_cast<std::size_t>(j.p * 10));
    conf[b] += j.p;
    right[b] += j.model == j.truth;
    n[b] += 1;
  }
  double ece = 0;
  for (std::size_t b = 0; b < 10; ++b)
    if (n[b] > 0) ece += n[b] / static_cast<double>(all.size()) * std::abs(conf[b] / n[b] - right[b] / n[b]);
  return 100.0 * ece;
}

void report(const char* title, const std::vector<Judged>& all) {
  std::printf("\n%s: %zu utterances\n", title, all.size());
  std::printf("  intent accuracy: model %.1f %%, grammar %.1f %%", accuracy(all, [](auto& j) { return j.model; }),
              accuracy(all, [](auto& j) { return j.rules; }));
  for (double t : kThresholds)
    std::printf(", combined@%.1f %.1f %%", t, accuracy(all, [&](auto& j) { return combined(j, t); }));
  std::printf("\n  model calibration error (ECE, 10 bins): %.1f points\n", calibrationError(all));
  std::map<Intent, std::vector<Judged>> by_intent;
  std::map<std::string, std::vector<Judged>> by_register;
  for (const auto& j : all) by_intent[j.truth].push_back(j), by_register[j.register_].push_back(j);
  std::printf("  %-14s %5s %8s %8s\n", "intent", "n", "model", "grammar");
  for (const auto& [i, js] : by_intent)
    std::printf("  %-14s %5zu %7.1f%% %7.1f%%\n", std::string(toString(i)).c_str(), js.size(),
                accuracy(js, [](auto& j) { return j.model; }), accuracy(js, [](auto& j) { return j.rules; }));
  if (by_register.size() > 1) {
    std::printf("  %-14s %5s %8s %8s\n", "register", "n", "model", "grammar");
    for (const auto& [r, js] : by_register)
      std::printf("  %-14s %5zu %7.1f%% %7.1f%%\n", r.c_str(), js.size(), accuracy(js, [](auto& j) { return j.model; }),
                  accuracy(js, [](auto& j) { return j.rules; }));
  }
}

// Rows: the true intent; columns: what `pick` said; cells shaded by the share of the row.
void writeConfusion(const std::filesystem::path& file, const std::string& title, const std::vector<Judged>& all,
                    auto pick) {
  std::array<std::array<int, kIntentCount>, kIntentCount> m{};
  std::array<int, kIntentCount> rows{};
  for (const auto& j : all) {
    ++m[static_cast<std::size_t>(j.truth)][static_cast<std::size_t>(pick(j))];
    ++rows[static_cast<std::size_t>(j.truth)];
  }
  const int cell = 44, left = 130, top = 150;
  const int size = static_cast<int>(kIntentCount) * cell;
  std::ofstream svg(file);
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << left + size + 20 << "' height='" << top + size + 40
      << "' font-family='sans-serif' font-size='11'>\n<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='10' y='18' font-size='14'>" << title << "</text>\n"
      << "<text x='10' y='36'>rows: the intent said; columns: the intent understood; shade: share of the row</text>\n";
  for (std::size_t k = 0; k < kIntentCount; ++k) {
    const std::string name(toString(static_cast<Intent>(k)));
    svg << "<text x='" << left - 6 << "' y='" << top + k * cell + cell / 2 + 4 << "' text-anchor='end'>" << name
        << "</text>\n";
    svg << "<text transform='translate(" << left + k * cell + cell / 2 + 4 << "," << top - 6 << ") rotate(-60)'>"
        << name << "</text>\n";
  }
  for (std::size_t r = 0; r < kIntentCount; ++r)
    for (std::size_t c = 0; c < kIntentCount; ++c) {
      const double share = rows[r] ? static_cast<double>(m[r][c]) / rows[r] : 0.0;
      const int shade = static_cast<int>(255 - 200 * share);
      const std::string fill =
          r == c ? "rgb(" + std::to_string(shade) + "," + std::to_string(255) + "," + std::to_string(shade) + ")"
                 : "rgb(255," + std::to_string(shade) + "," + std::to_string(shade) + ")";
      svg << "<rect x='" << left + c * cell << "' y='" << top + r * cell << "' width='" << cell << "' height='" << cell
          << "' fill='" << fill << "' stroke='#ccc'/>\n";
      if (m[r][c])
        svg << "<text x='" << left + c * cell + cell / 2 << "' y='" << top + r * cell + cell / 2 + 4
            << "' text-anchor='middle'>" << m[r][c] << "</text>\n";
    }
  svg << "</svg>\n";
}

int run(const std::string& data, const std::string& corpus_file, const std::string& svg_dir) {
  auto loaded = loadMap(defaultMapPath());
  if (auto* error = std::get_if<MapError>(&loaded)) throw std::runtime_error(error->message());
  const Map& home = std::get<Map>(loaded);
  const auto phrasings = loadPhrasings(corpus_file);
  const WordClasses home_classes = wordClassesOf(home);
  const Lexicon home_lexicon{{home_classes.person_words.begin(), home_classes.person_words.end()}};

  // 1. Cross-validation on the corpus.
  std::vector<Judged> cv;
  double train_s = 0;
  for (std::size_t fold = 0; fold < 5; ++fold) {
    std::vector<Phrasing> train, test;
    for (std::size_t i = 0; i < phrasings.size(); ++i) (i % 5 == fold ? test : train).push_back(phrasings[i]);
    const auto start = std::chrono::steady_clock::now();
    const IntentModel model = IntentModel::train(examplesOf(train, home, 4, 1));
    train_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::mt19937 rng(100 + fold);
    for (const auto& p : test) {
      const std::string text = fillIn(p, home, rng);
      const auto [intent, prob] = model.best(intentFeatures(text, home_classes));
      cv.push_back({p.intent, parse(text, home_lexicon).intent, intent, prob, p.register_, text});
    }
  }
  std::printf("corpus: %zu phrasings (%s); 5-fold cross-validation, %.2f s of training per fold\n", phrasings.size(),
              corpus_file.c_str(), train_s / 5);
  report("cross-validation on the corpus (filled from the default map)", cv);

  // 2. The held-out phrasings, on their own floor.
  const Map floor = loadFloor(data + "/bench_floor.tsv");
  const auto examples = loadExamples(data + "/heldout_phrasings.tsv");
  const WordClasses floor_classes = wordClassesOf(floor);
  const Lexicon floor_lexicon{{floor_classes.person_words.begin(), floor_classes.person_words.end()}};
  const IntentModel model = IntentModel::train(examplesOf(phrasings, home, 4, 1));
  std::vector<Judged> held;
  const auto start = std::chrono::steady_clock::now();
  for (const auto& ex : examples) {
    const auto [intent, prob] = model.best(intentFeatures(ex.text, floor_classes));
    held.push_back({ex.intent, parse(ex.text, floor_lexicon).intent, intent, prob, "held-out", ex.text});
  }
  const double per_utterance_us =
      1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / examples.size();
  report(("held-out phrasings (" + data + ", its own floor)").c_str(), held);
  std::printf("  model: %zu features; features and prediction %.1f us per utterance\n", model.featureCount(),
              per_utterance_us);
  std::printf("  the model's misses:\n");
  for (const auto& j : held)
    if (j.model != j.truth)
      std::printf("    %-50s said %-14s understood %s (p %.2f; grammar %s)\n", j.text.c_str(),
                  std::string(toString(j.truth)).c_str(), std::string(toString(j.model)).c_str(), j.p,
                  std::string(toString(j.rules)).c_str());
  if (!svg_dir.empty()) {
    std::filesystem::create_directories(svg_dir);
    writeConfusion(std::filesystem::path(svg_dir) / "intent_confusion_cv.svg",
                   "Intent model, 5-fold cross-validation on the corpus", cv, [](auto& j) { return j.model; });
    writeConfusion(std::filesystem::path(svg_dir) / "intent_confusion_heldout.svg", "Intent model, held-out phrasings",
                   held, [](auto& j) { return j.model; });
    writeConfusion(std::filesystem::path(svg_dir) / "intent_confusion_heldout_grammar.svg",
                   "Grammar, held-out phrasings", held, [](auto& j) { return j.rules; });
    std::printf("figures: %s/intent_confusion_{cv,heldout,heldout_grammar}.svg\n", svg_dir.c_str());
  }
  return 0;
}

}  // namespace
}  // namespace cobot::dialog

int main(int argc, char** argv) {
  CLI::App app("intent_benchmark: the dialog's intent model against its grammar");
  std::string data = COBOT_SOURCE_DIR "/benchmarks/dialog", svg, corpus = cobot::dialog::defaultCorpusPath().string();
  app.add_option("--data", data, "folder with heldout_phrasings.tsv and bench_floor.tsv")->capture_default_str();
  app.add_option("--corpus", corpus, "the training corpus")->capture_default_str();
  app.add_option("--svg", svg, "write the confusion matrices here");
  CLI11_PARSE(app, argc, argv);
  try {
    return cobot::dialog::run(data, corpus, svg);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "intent_benchmark: %s\n", e.what());
    return 1;
  }
}
