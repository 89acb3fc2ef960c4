#include "robot/dialog/intent_model.h"

#include <algorithm>
#include <cmath>
#include <istream>
#include <map>
#include <numeric>
#include <ostream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace cobot::dialog {
namespace {

std::string classOf(const std::string& word, const WordClasses& classes) {
  if (isNumber(word)) return word.size() >= 3 ? "<number>" : "<digits>";
  if (classes.person_words.count(word)) return "<person>";
  if (classes.place_words.count(word)) return "<place>";
  return word;
}

void softmax(IntentProbabilities& scores) {
  const double top = *std::max_element(scores.begin(), scores.end());
  double sum = 0.0;
  for (double& s : scores) sum += (s = std::exp(s - top));
  for (double& s : scores) s /= sum;
}

}  // namespace

std::vector<std::string> intentFeatures(std::string_view utterance, const WordClasses& classes) {
  std::vector<std::string> tokens;
  for (const auto& w : readSpokenNumbers(tokenize(utterance))) {
    std::string c = classOf(w.text, classes);
    // A run of one class is one token: "<place> <place>" (a two-word alias) reads as one place.
    if (c.front() == '<' && !tokens.empty() && tokens.back() == c) continue;
    tokens.push_back(std::move(c));
  }
  std::vector<std::string> out;
  out.push_back("^" + (tokens.empty() ? std::string("$") : tokens.front()));
  if (!tokens.empty()) out.push_back(tokens.back() + "$");
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    out.push_back(tokens[i]);
    if (i + 1 < tokens.size()) out.push_back(tokens[i] + " " + tokens[i + 1]);
  }
  out.push_back(tokens.size() <= 2 ? "#short" : tokens.size() <= 6 ? "#medium" : "#long");
  return out;
}

std::pair<Intent, double> mostProbable(const IntentProbabilities& probabilities) {
  const auto top = std::max_element(probabilities.begin(), probabilities.end());
  return {static_cast<Intent>(top - probabilities.begin()), *top};
}

bool modelOverrides(Intent grammar, Intent model, double probability, double threshold, double floor) {
  return model != grammar && probability >= (grammar == Intent::Unknown ? floor : threshold);
}

IntentModel IntentModel::train(const std::vector<IntentExample>& examples, const TrainOptions& options) {
  std::map<std::string, std::size_t> counts;
  for (const auto& e : examples)
    for (const auto& f : e.features) ++counts[f];
  // Features by index, for the training loop.
  std::unordered_map<std::string, std::size_t> index;
  std::vector<std::string> names;
  for (const auto& [f, n] : counts)
    if (n >= options.min_count) {
      index.emplace(f, names.size());
      names.push_back(f);
    }
  std::vector<std::vector<std::size_t>> rows;
  for (const auto& e : examples) {
    std::vector<std::size_t> row;
    for (const auto& f : e.features)
      if (auto it = index.find(f); it != index.end()) row.push_back(it->second);
    rows.push_back(std::move(row));
  }
  std::vector<IntentProbabilities> w(names.size(), IntentProbabilities{});
  IntentProbabilities bias{};
  std::vector<std::size_t> order(examples.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 shuffle(1);
  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), shuffle);
    const double rate = options.learning_rate / (1.0 + 0.1 * epoch);
    for (std::size_t i : order) {
      IntentProbabilities p = bias;
      for (std::size_t f : rows[i])
        for (std::size_t k = 0; k < kIntentCount; ++k) p[k] += w[f][k];
      softmax(p);
      p[static_cast<std::size_t>(examples[i].intent)] -= 1.0;  // the gradient of the cross-entropy
      for (std::size_t k = 0; k < kIntentCount; ++k) bias[k] -= rate * p[k];
      for (std::size_t f : rows[i])
        for (std::size_t k = 0; k < kIntentCount; ++k) w[f][k] -= rate * (p[k] + options.l2 * w[f][k]);
    }
  }
  IntentModel model;
  model.bias_ = bias;
  for (std::size_t f = 0; f < names.size(); ++f) model.weights_.emplace(names[f], w[f]);
  return model;
}

IntentProbabilities IntentModel::predict(const std::vector<std::string>& features) const {
  IntentProbabilities p = bias_;
  for (const auto& f : features)
    if (auto it = weights_.find(f); it != weights_.end())
      for (std::size_t k = 0; k < kIntentCount; ++k) p[k] += it->second[k];
  softmax(p);
  return p;
}

// The text form: a first line "cobot-intent-model 1 <intents>", the bias line "bias w0 w1 ...",
// then one line per feature, "<feature>\tw0 w1 ...", weights in intent order.
void IntentModel::save(std::ostream& out) const {
  out << "cobot-intent-model 1 " << kIntentCount << "\n";
  out.precision(9);
  out << "bias";
  for (double b : bias_) out << ' ' << b;
  out << "\n";
  std::vector<std::string> names;
  for (const auto& [f, w] : weights_) names.push_back(f);
  std::sort(names.begin(), names.end());
  for (const auto& f : names) {
    out << f << '\t';
    const auto& w = weights_.at(f);
    for (std::size_t k = 0; k < kIntentCount; ++k) out << (k ? " " : "") << w[k];
    out << "\n";
  }
}

IntentModel IntentModel::load(std::istream& in) {
  const auto fail = [](std::size_t line, const std::string& why) {
    throw std::runtime_error("intent model line " + std::to_string(line) + ": " + why);
  };
  std::string line;
  if (!std::getline(in, line) || line != "cobot-intent-model 1 " + std::to_string(kIntentCount))
    fail(1, "not an intent model of this version with " + std::to_string(kIntentCount) + " intents");
  const auto numbers = [&](std::istringstream& s, IntentProbabilities& into, std::size_t at) {
    for (double& v : into)
      if (!(s >> v) || !std::isfinite(v)) fail(at, "expected " + std::to_string(kIntentCount) + " finite weights");
  };
  IntentModel model;
  if (!std::getline(in, line) || !line.starts_with("bias ")) fail(2, "no bias line");
  std::istringstream bias(line.substr(5));
  numbers(bias, model.bias_, 2);
  for (std::size_t at = 3; std::getline(in, line); ++at) {
    const auto tab = line.find('\t');
    if (tab == std::string::npos || tab == 0) fail(at, "expected a feature, a tab and its weights");
    std::istringstream weights(line.substr(tab + 1));
    IntentProbabilities w{};
    numbers(weights, w, at);
    model.weights_.emplace(line.substr(0, tab), w);
  }
  return model;
}

}  // namespace cobot::dialog
