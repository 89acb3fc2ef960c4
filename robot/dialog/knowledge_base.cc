#include "robot/dialog/knowledge_base.h"

#include "robot/dialog/text.h"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace cobot::dialog {
namespace {

struct Relation {
  RelationKind kind;
  std::string phrase;  // normalised
  std::string target;
  double weight;
};

std::string_view kindPhrase(PlaceKind kind) {
  switch (kind) {
    case PlaceKind::MeetingRoom: return "meeting room";
    case PlaceKind::Kitchen: return "kitchen";
    case PlaceKind::Elevator: return "elevator";
    case PlaceKind::Lab: return "lab";
    case PlaceKind::PrinterRoom: return "printer room";
    case PlaceKind::Restroom: return "restroom";
    case PlaceKind::Lobby: return "lobby";
    case PlaceKind::Storage: return "storage";
    case PlaceKind::Office:
    case PlaceKind::Other: return "";  // too common to point anywhere
  }
  return "";
}

std::vector<std::string> numbersIn(const std::vector<Word>& words) {
  std::vector<std::string> out;
  for (const auto& w : words)
    if (isNumber(w.text)) out.push_back(w.text);
  std::sort(out.begin(), out.end());
  return out;
}

// "brian office", "office of joydeep" -> the person part.
std::string personPart(std::string_view normalized) {
  const auto words = tokenize(normalized);
  std::string out;
  for (const auto& w : words)
    if (w.text != "office" && w.text != "of" && w.text != "desk" && w.text != "the")
      out += (out.empty() ? "" : " ") + w.text;
  return out;
}

class Statement {
 public:
  Statement(sqlite3* db, const char* sql) { sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr); }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return stmt_; }
  bool ok() const { return stmt_ != nullptr; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace

void KnowledgeOptions::validate() const {
  auto require = [](bool ok, const char* field, const char* why) {
    if (!ok) throw std::invalid_argument(std::string("KnowledgeOptions.") + field + ": " + why);
  };
  require(confirm_below > 0 && confirm_below <= 1, "confirm_below", "must be in (0, 1]");
  require(offer_below >= 0 && offer_below <= confirm_below, "offer_below", "must be in [0, confirm_below]");
  require(min_offer >= 0 && min_offer <= offer_below, "min_offer", "must be in [0, offer_below]");
  require(max_candidates >= 1, "max_candidates", "must be at least 1");
  require(unknown_mass > 0, "unknown_mass", "must be positive");
  require(min_similarity > 0 && min_similarity <= 1, "min_similarity", "must be in (0, 1]");
  require(confirm_boost > 0, "confirm_boost", "must be positive");
  require(reject_factor >= 0 && reject_factor < 1, "reject_factor", "must be in [0, 1)");
  for (double w :
       {id_weight, name_weight, alias_weight, kind_weight, full_name_weight, first_name_weight, last_name_weight})
    require(w > 0, "*_weight", "seed weights must be positive");
}

std::string normalizePhrase(std::string_view phrase) {
  const auto words = readSpokenNumbers(tokenize(phrase));
  std::size_t b = 0;
  while (b < words.size() && (words[b].text == "the" || words[b].text == "a" || words[b].text == "an" ||
                              words[b].text == "my" || words[b].text == "our" || words[b].text == "your"))
    ++b;
  std::string out;
  for (std::size_t i = b; i < words.size(); ++i) {
    const std::string& t = words[i].text;
    const bool before_number = i + 1 < words.size() && isNumber(words[i + 1].text);
    if (before_number && (t == "room" || t == "rm" || t == "office" || t == "number" || t == "no")) continue;
    if (t == "please") continue;
    out += (out.empty() ? "" : " ") + t;
  }
  return out;
}

double phraseSimilarity(std::string_view query, std::string_view phrase) {
  if (query == phrase) return 1.0;
  const auto qw = tokenize(query);
  const auto pw = tokenize(phrase);
  if (qw.empty() || pw.empty()) return 0.0;
  // A room number said must be the room number meant: 7413 is not 7412.
  const auto qn = numbersIn(qw);
  if (!qn.empty() && qn != numbersIn(pw)) return 0.0;
  const double longest = static_cast<double>(std::max(query.size(), phrase.size()));
  const double chars = 1.0 - static_cast<double>(editDistance(query, phrase)) / longest;
  std::size_t matched = 0;
  for (const auto& q : qw)
    for (const auto& p : pw)
      if (q.text == p.text ||
          (q.text.size() >= 4 && p.text.size() >= 4 && !isNumber(q.text) && editDistance(q.text, p.text) <= 1)) {
        ++matched;
        break;
      }
  const double words = 2.0 * static_cast<double>(matched) / static_cast<double>(qw.size() + pw.size());
  return std::max(chars, words);
}

struct KnowledgeBase::Impl {
  const Map* map = nullptr;
  KnowledgeOptions options;
  std::vector<Relation> relations;
  std::map<std::string, std::string> offices;  // person -> place id
  sqlite3* db = nullptr;
  std::optional<std::string> storage_error;

  ~Impl() {
    if (db) sqlite3_close(db);
  }

  std::vector<Relation> seeds() {
    std::vector<Relation> out;
    auto add = [&](RelationKind kind, std::string_view phrase, const std::string& target, double weight) {
      const std::string p = normalizePhrase(phrase);
      if (p.empty()) return;
      for (auto& r : out)
        if (r.kind == kind && r.phrase == p && r.target == target) {
          r.weight = std::max(r.weight, weight);
          return;
        }
      out.push_back({kind, p, target, weight});
    };
    for (const auto& place : map->places()) {
      add(RelationKind::PlaceName, place.id, place.id, options.id_weight);
      add(RelationKind::PlaceName, place.name, place.id, options.name_weight);
      for (const auto& alias : place.aliases) add(RelationKind::PlaceName, alias, place.id, options.alias_weight);
      add(RelationKind::PlaceName, kindPhrase(place.kind), place.id, options.kind_weight);
      if (place.occupant.empty()) continue;
      offices.emplace(place.occupant, place.id);
      const auto names = tokenize(place.occupant);
      add(RelationKind::PersonName, place.occupant, place.occupant, options.full_name_weight);
      if (names.size() > 1) {
        add(RelationKind::PersonName, names.front().text, place.occupant, options.first_name_weight);
        add(RelationKind::PersonName, names.back().text, place.occupant, options.last_name_weight);
      }
    }
    return out;
  }

  bool knownTarget(const Relation& r) const {
    return r.kind == RelationKind::PlaceName ? map->indexOf(r.target).has_value() : offices.count(r.target) > 0;
  }

  Relation* find(RelationKind kind, const std::string& phrase, std::string_view target) {
    for (auto& r : relations)
      if (r.kind == kind && r.phrase == phrase && r.target == target) return &r;
    return nullptr;
  }

  void persist(const Relation& r) {
    if (!db) return;
    Statement st(db,
                 "INSERT INTO relations(kind, phrase, target, weight) VALUES(?1, ?2, ?3, ?4) "
                 "ON CONFLICT(kind, phrase, target) DO UPDATE SET weight = excluded.weight");
    if (!st.ok()) {
      storage_error = sqlite3_errmsg(db);
      return;
    }
    sqlite3_bind_int(st.get(), 1, static_cast<int>(r.kind));
    sqlite3_bind_text(st.get(), 2, r.phrase.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st.get(), 3, r.target.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_double(st.get(), 4, r.weight);
    if (sqlite3_step(st.get()) != SQLITE_DONE) storage_error = sqlite3_errmsg(db);
  }

  // Best score per target over the relations of `kind`.
  std::map<std::string, double> scores(RelationKind kind, const std::string& query) const {
    std::map<std::string, double> out;
    for (const auto& r : relations) {
      if (r.kind != kind) continue;
      const double sim = phraseSimilarity(query, r.phrase);
      if (sim < options.min_similarity) continue;
      double& s = out[r.target];
      s = std::max(s, r.weight * std::pow(sim, 4));
    }
    return out;
  }

  Grounding decide(std::string_view phrase, const std::map<std::string, double>& scores,
                   const std::map<std::string, std::string>& via) const {
    Grounding g;
    g.phrase = std::string(phrase);
    double total = options.unknown_mass;
    for (const auto& [target, s] : scores) total += s;
    for (const auto& [target, s] : scores) {
      const double p = s / total;
      if (p < options.min_offer) continue;
      auto it = via.find(target);
      g.candidates.push_back({target, p, it == via.end() ? std::string() : it->second});
    }
    std::stable_sort(g.candidates.begin(), g.candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.probability > b.probability; });
    if (g.candidates.size() > options.max_candidates) g.candidates.resize(options.max_candidates);
    if (g.candidates.empty())
      g.decision = Decision::Unknown;
    else if (g.candidates.front().probability >= options.confirm_below)
      g.decision = Decision::Accept;
    else if (g.candidates.front().probability >= options.offer_below)
      g.decision = Decision::Confirm;
    else
      g.decision = Decision::Choose;
    return g;
  }
};

KnowledgeBase::KnowledgeBase(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

KnowledgeBase::KnowledgeBase(const Map& map, KnowledgeOptions options) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->map = &map;
  impl_->options = options;
  impl_->relations = impl_->seeds();
}

std::variant<KnowledgeBase, std::string> KnowledgeBase::open(const std::filesystem::path& path, const Map& map,
                                                             KnowledgeOptions options) {
  options.validate();
  auto impl = std::make_unique<Impl>();
  impl->map = &map;
  impl->options = options;
  const std::string where = path.string() + ": ";
  if (sqlite3_open(path.c_str(), &impl->db) != SQLITE_OK)
    return where + (impl->db ? sqlite3_errmsg(impl->db) : "cannot open");
  auto exec = [&](const char* sql) { return sqlite3_exec(impl->db, sql, nullptr, nullptr, nullptr) == SQLITE_OK; };
  if (!exec("CREATE TABLE IF NOT EXISTS relations(kind INTEGER NOT NULL, phrase TEXT NOT NULL, "
            "target TEXT NOT NULL, weight REAL NOT NULL, PRIMARY KEY(kind, phrase, target))"))
    return where + sqlite3_errmsg(impl->db);
  // Seeds go in only where nothing was learned yet.
  if (!exec("BEGIN")) return where + sqlite3_errmsg(impl->db);
  {
    Statement st(impl->db, "INSERT OR IGNORE INTO relations(kind, phrase, target, weight) VALUES(?1, ?2, ?3, ?4)");
    if (!st.ok()) return where + sqlite3_errmsg(impl->db);
    for (const auto& r : impl->seeds()) {
      sqlite3_reset(st.get());
      sqlite3_bind_int(st.get(), 1, static_cast<int>(r.kind));
      sqlite3_bind_text(st.get(), 2, r.phrase.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(st.get(), 3, r.target.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_double(st.get(), 4, r.weight);
      if (sqlite3_step(st.get()) != SQLITE_DONE) return where + sqlite3_errmsg(impl->db);
    }
  }
  if (!exec("COMMIT")) return where + sqlite3_errmsg(impl->db);
  Statement st(impl->db, "SELECT kind, phrase, target, weight FROM relations");
  if (!st.ok()) return where + sqlite3_errmsg(impl->db);
  while (sqlite3_step(st.get()) == SQLITE_ROW) {
    const int kind = sqlite3_column_int(st.get(), 0);
    if (kind != static_cast<int>(RelationKind::PlaceName) && kind != static_cast<int>(RelationKind::PersonName))
      continue;
    auto text = [&](int col) {
      const auto* p = sqlite3_column_text(st.get(), col);
      return p ? std::string(reinterpret_cast<const char*>(p)) : std::string();
    };
    Relation r{static_cast<RelationKind>(kind), text(1), text(2), sqlite3_column_double(st.get(), 3)};
    // Relations to places or people no longer on the map are kept in the file but not used.
    if (impl->knownTarget(r)) impl->relations.push_back(std::move(r));
  }
  return KnowledgeBase(std::move(impl));
}

KnowledgeBase::KnowledgeBase(KnowledgeBase&&) noexcept = default;
KnowledgeBase& KnowledgeBase::operator=(KnowledgeBase&&) noexcept = default;
KnowledgeBase::~KnowledgeBase() = default;

Grounding KnowledgeBase::groundPlace(std::string_view phrase) const {
  const std::string query = normalizePhrase(phrase);
  if (query.empty()) return impl_->decide(phrase, {}, {});
  auto scores = impl_->scores(RelationKind::PlaceName, query);
  std::map<std::string, std::string> via;
  const std::string person = personPart(query);
  if (!person.empty())
    for (const auto& [name, s] : impl_->scores(RelationKind::PersonName, person)) {
      auto office = impl_->offices.find(name);
      if (office == impl_->offices.end()) continue;
      double& best = scores[office->second];
      if (s > best) {
        best = s;
        via[office->second] = name;
      }
    }
  return impl_->decide(phrase, scores, via);
}

Grounding KnowledgeBase::groundPerson(std::string_view phrase) const {
  const std::string query = normalizePhrase(phrase);
  return impl_->decide(
      phrase, query.empty() ? std::map<std::string, double>{} : impl_->scores(RelationKind::PersonName, query), {});
}

std::optional<std::string> KnowledgeBase::officeOf(std::string_view person) const {
  auto it = impl_->offices.find(std::string(person));
  if (it == impl_->offices.end()) return std::nullopt;
  return it->second;
}

void KnowledgeBase::confirm(RelationKind kind, std::string_view phrase, std::string_view target) {
  const std::string p = normalizePhrase(phrase);
  if (p.empty() || target.empty()) return;
  Relation* r = impl_->find(kind, p, target);
  if (r)
    r->weight += impl_->options.confirm_boost;
  else
    r = &impl_->relations.emplace_back(Relation{kind, p, std::string(target), impl_->options.confirm_boost});
  impl_->persist(*r);
}

void KnowledgeBase::reject(RelationKind kind, std::string_view phrase, std::string_view target) {
  Relation* r = impl_->find(kind, normalizePhrase(phrase), target);
  if (!r) return;
  r->weight *= impl_->options.reject_factor;
  impl_->persist(*r);
}

double KnowledgeBase::weight(RelationKind kind, std::string_view phrase, std::string_view target) const {
  const Relation* r = impl_->find(kind, normalizePhrase(phrase), target);
  return r ? r->weight : 0.0;
}

std::vector<std::string> KnowledgeBase::personWords() const {
  std::vector<std::string> out;
  for (const auto& [person, office] : impl_->offices)
    for (const auto& w : tokenize(person))
      if (std::find(out.begin(), out.end(), w.text) == out.end()) out.push_back(w.text);
  return out;
}

std::string placeLabel(const Map& map, std::string_view id) {
  if (isNumber(id)) return "Room " + std::string(id);
  if (auto i = map.indexOf(id)) return map.places()[*i].name;
  return std::string(id);
}

const KnowledgeOptions& KnowledgeBase::options() const { return impl_->options; }

std::optional<std::string> KnowledgeBase::storageError() const { return impl_->storage_error; }

}  // namespace cobot::dialog
