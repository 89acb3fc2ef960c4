// A statistical intent classifier for the dialog: multinomial logistic regression over the words
// of an utterance, their pairs, and word classes, so that it learns from phrasings instead of
// rules and carries over to a building it was not trained in.
//
// Features of an utterance (intentFeatures): each word and each pair of neighbouring words, with
// the words of the building (a room number, a place's name or alias, a person's name, as the
// WordClasses say) replaced by their class (<place>, <person>) and room numbers by <number>; plus
// the first and last word. The model is a weight per (feature, intent) and a bias per intent;
// predict() gives every intent's probability (softmax). train() minimizes the cross-entropy
// with L2 regularization (on the weights an example touches) by stochastic gradient descent over
// a fixed number of epochs in a seeded order, so a corpus gives the same model every time. save()/load() write it as
// text.
//
// Pure: no clock, no files but the stream given.
#pragma once

#include "robot/dialog/parser.h"
#include "robot/dialog/text.h"

#include <array>
#include <cstddef>
#include <iosfwd>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace cobot::dialog {

inline constexpr std::size_t kIntentCount = static_cast<std::size_t>(Intent::Unknown) + 1;
using IntentProbabilities = std::array<double, kIntentCount>;

// Which words are the building's: the words of its places' names and aliases, and of its
// people's names (lower case).
struct WordClasses {
  std::set<std::string> place_words;
  std::set<std::string> person_words;
};

// The features of what was said (tokenized, room numbers in words read as digits).
std::vector<std::string> intentFeatures(std::string_view utterance, const WordClasses& classes);

struct IntentExample {
  std::vector<std::string> features;
  Intent intent = Intent::Unknown;
};

struct TrainOptions {
  int epochs = 300;
  double learning_rate = 0.5;
  double l2 = 1e-4;           // per example
  std::size_t min_count = 1;  // features seen fewer times than this are left out
};

// The most probable intent and its probability.
std::pair<Intent, double> mostProbable(const IntentProbabilities& probabilities);

// How the dialog joins the two: the model's intent replaces the grammar's when the model is at
// least `threshold` sure of another one, or when the grammar found none and the model is at least
// `floor` sure.
bool modelOverrides(Intent grammar, Intent model, double probability, double threshold, double floor);

class IntentModel {
 public:
  static IntentModel train(const std::vector<IntentExample>& examples, const TrainOptions& options = {});

  IntentProbabilities predict(const std::vector<std::string>& features) const;
  std::pair<Intent, double> best(const std::vector<std::string>& features) const {
    return mostProbable(predict(features));
  }

  void save(std::ostream& out) const;
  // Throws std::runtime_error naming the line that is not a model's.
  static IntentModel load(std::istream& in);

  std::size_t featureCount() const { return weights_.size(); }

 private:
  std::unordered_map<std::string, IntentProbabilities> weights_;
  IntentProbabilities bias_{};
};

}  // namespace cobot::dialog
