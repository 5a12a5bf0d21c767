#include "ehs/tune/metric_expression.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <utility>

#include <fmt/core.h>

#include "ehs/core/analysis/metric_registry.hpp"

namespace ehs::tune {

namespace {

using Getter = std::function<double(const PlantFigures&)>;

struct NamedMetric {
  std::string name;
  Getter get;
};

// The worst of one step metric over the moves; `length` counts a move that lacks the time.
template <class Field>
double worst_over_moves(const Metrics& m, Field field) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const MoveMetrics& mv : m.moves) worst = std::max(worst, field(mv));
  return m.moves.empty() ? std::nan("") : worst;
}
double or_length(double t, const MoveMetrics& mv) { return std::isnan(t) ? mv.t_end_s - mv.t_start_s : t; }

// The step metrics (a reference of moves).
const std::vector<NamedMetric>& step_metrics() {
  static const std::vector<NamedMetric> list = {
      {"rise_time_s",
       [](const PlantFigures& p) {
         return worst_over_moves(*p.run, [](const MoveMetrics& mv) { return or_length(mv.rise_time_s, mv); });
       }},
      {"settling_time_s",
       [](const PlantFigures& p) {
         return worst_over_moves(*p.run, [](const MoveMetrics& mv) { return or_length(mv.settling_time_s, mv); });
       }},
      {"overshoot_percent",
       [](const PlantFigures& p) {
         return worst_over_moves(*p.run, [](const MoveMetrics& mv) { return mv.overshoot_percent; });
       }},
      {"steady_state_error_m",
       [](const PlantFigures& p) {
         return worst_over_moves(*p.run, [](const MoveMetrics& mv) { return std::abs(mv.steady_state_error_m); });
       }},
  };
  return list;
}

// The loop metrics (a linearisation at the tuning's operating point).
const std::vector<NamedMetric>& loop_metrics() {
  static const auto get = [](double LoopFigures::*f) {
    return [f](const PlantFigures& p) { return p.loop != nullptr ? p.loop->*f : std::nan(""); };
  };
  static const std::vector<NamedMetric> list = {
      {"gain_margin_db", get(&LoopFigures::gain_margin_db)},
      {"phase_margin_deg", get(&LoopFigures::phase_margin_deg)},
      {"disk_margin", get(&LoopFigures::disk_margin)},
      {"peak_sensitivity", get(&LoopFigures::peak_sensitivity)},
      {"peak_complementary", get(&LoopFigures::peak_complementary)},
      {"bandwidth_hz", get(&LoopFigures::bandwidth_hz)},
  };
  return list;
}

// Every registered metric (analysis/metric_registry.hpp), each by its name and its alias, then
// the final cycle's.
const std::vector<NamedMetric>& scalar_metrics() {
  static const std::vector<NamedMetric> list = [] {
    std::vector<NamedMetric> v;
    for (const RunMetric& r : kRunMetrics) {
      const Getter get = [r](const PlantFigures& p) { return r.value(*p.run); };
      v.push_back({std::string(r.name), get});
      if (!r.alias.empty()) v.push_back({std::string(r.alias), get});
    }
    v.push_back({"final_cycle.max_abs_error_m", [](const PlantFigures& p) { return p.run->final_cycle.max_abs_error_m; }});
    v.push_back({"final_cycle_error_m", [](const PlantFigures& p) { return p.run->final_cycle.max_abs_error_m; }});
    v.push_back({"final_cycle.rms_error_m", [](const PlantFigures& p) { return p.run->final_cycle.rms_error_m; }});
    return v;
  }();
  return list;
}

enum class Aggregate { mean, max, min, std, percentile };

// Edit distance, for "did you mean".
std::size_t distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

struct MetricExpression::Node {
  enum class Kind { number, metric, negate, add, subtract, multiply, divide, aggregate } kind = Kind::number;
  double number = 0.0;
  Getter metric;
  Aggregate aggregate = Aggregate::mean;
  double quantile = 0.0;
  std::unique_ptr<Node> a, b;

  [[nodiscard]] std::unique_ptr<Node> clone() const {
    auto n = std::make_unique<Node>();
    n->kind = kind;
    n->number = number;
    n->metric = metric;
    n->aggregate = aggregate;
    n->quantile = quantile;
    if (a) n->a = a->clone();
    if (b) n->b = b->clone();
    return n;
  }

  // On one plant's metrics (inside an aggregate).
  [[nodiscard]] double on(const PlantFigures& m) const {
    switch (kind) {
      case Kind::number: return number;
      case Kind::metric: return metric(m);
      case Kind::negate: return -a->on(m);
      case Kind::add: return a->on(m) + b->on(m);
      case Kind::subtract: return a->on(m) - b->on(m);
      case Kind::multiply: return a->on(m) * b->on(m);
      case Kind::divide: return a->on(m) / b->on(m);
      case Kind::aggregate: break;  // refused by the parser
    }
    return std::nan("");
  }

  // Over every plant (outside any aggregate).
  [[nodiscard]] double over(std::span<const PlantFigures> plants) const {
    switch (kind) {
      case Kind::number: return number;
      case Kind::metric: {
        double sum = 0.0;
        for (const auto& m : plants) sum += metric(m);
        return sum / static_cast<double>(plants.size());
      }
      case Kind::negate: return -a->over(plants);
      case Kind::add: return a->over(plants) + b->over(plants);
      case Kind::subtract: return a->over(plants) - b->over(plants);
      case Kind::multiply: return a->over(plants) * b->over(plants);
      case Kind::divide: return a->over(plants) / b->over(plants);
      case Kind::aggregate: {
        std::vector<double> v;
        v.reserve(plants.size());
        for (const auto& m : plants) v.push_back(a->on(m));
        switch (aggregate) {
          case Aggregate::mean: return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
          case Aggregate::max: return *std::max_element(v.begin(), v.end());
          case Aggregate::min: return *std::min_element(v.begin(), v.end());
          case Aggregate::std: {
            if (v.size() < 2) return 0.0;
            const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
            double s2 = 0.0;
            for (const double x : v) s2 += (x - mean) * (x - mean);
            return std::sqrt(s2 / static_cast<double>(v.size() - 1));
          }
          case Aggregate::percentile: return percentile(std::move(v), quantile);
        }
      }
    }
    return std::nan("");
  }
};

namespace {

using Node = MetricExpression::Node;

class Parser {
 public:
  Parser(const std::string& text, const MetricScope& scope, std::size_t column_offset)
      : s_(text), windows_(scope.windows), moves_(scope.moves), offset_(column_offset) {}

  [[nodiscard]] bool needs_loop() const noexcept { return needs_loop_; }

  std::unique_ptr<Node> parse() {
    skip();
    if (pos_ == s_.size()) fail("an empty expression; write a metric, e.g. rms_error_m", 0);
    auto n = expression(false);
    skip();
    if (pos_ != s_.size()) fail(fmt::format("unexpected '{}'", s_.substr(pos_, 12)), pos_);
    return n;
  }

 private:
  [[noreturn]] void fail(const std::string& what, std::size_t at) const {
    throw ExpressionError(fmt::format("column {}: {}", at + 1 + offset_, what), at + 1 + offset_);
  }
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool eat(char c) {
    skip();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  static std::unique_ptr<Node> binary(Node::Kind k, std::unique_ptr<Node> a, std::unique_ptr<Node> b) {
    auto n = std::make_unique<Node>();
    n->kind = k;
    n->a = std::move(a);
    n->b = std::move(b);
    return n;
  }

  std::unique_ptr<Node> expression(bool in_aggregate) {
    auto n = term(in_aggregate);
    for (;;) {
      if (eat('+')) {
        n = binary(Node::Kind::add, std::move(n), term(in_aggregate));
      } else if (eat('-')) {
        n = binary(Node::Kind::subtract, std::move(n), term(in_aggregate));
      } else {
        return n;
      }
    }
  }
  std::unique_ptr<Node> term(bool in_aggregate) {
    auto n = unary(in_aggregate);
    for (;;) {
      if (eat('*')) {
        n = binary(Node::Kind::multiply, std::move(n), unary(in_aggregate));
      } else if (eat('/')) {
        n = binary(Node::Kind::divide, std::move(n), unary(in_aggregate));
      } else {
        return n;
      }
    }
  }
  std::unique_ptr<Node> unary(bool in_aggregate) {
    if (eat('-')) return binary(Node::Kind::negate, unary(in_aggregate), nullptr);
    return primary(in_aggregate);
  }

  std::unique_ptr<Node> primary(bool in_aggregate) {
    skip();
    if (pos_ == s_.size()) fail("the expression ends where a metric, a number or '(' was expected", pos_);
    const char c = s_[pos_];
    if (c == '(') {
      const std::size_t open = pos_++;
      auto n = expression(in_aggregate);
      if (!eat(')')) fail("this '(' is not closed", open);
      return n;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return name(in_aggregate);
    fail(fmt::format("unexpected '{}'; expected a metric, a number or '('", c), pos_);
  }

  std::unique_ptr<Node> number() {
    const std::size_t start = pos_;
    double v = 0.0;
    const auto r = std::from_chars(s_.data() + pos_, s_.data() + s_.size(), v);
    if (r.ec != std::errc() || !std::isfinite(v)) fail("not a finite number", start);
    pos_ = static_cast<std::size_t>(r.ptr - s_.data());
    auto n = std::make_unique<Node>();
    n->number = v;
    return n;
  }

  std::unique_ptr<Node> name(bool in_aggregate) {
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_' ||
                                s_[pos_] == '.' || s_[pos_] == '[' || s_[pos_] == ']')) {
      ++pos_;
    }
    const std::string word = s_.substr(start, pos_ - start);
    skip();
    if (pos_ < s_.size() && s_[pos_] == '(') return aggregate(word, start, in_aggregate);
    auto n = std::make_unique<Node>();
    n->kind = Node::Kind::metric;
    n->metric = metric(word, start);
    return n;
  }

  std::unique_ptr<Node> aggregate(const std::string& word, std::size_t start, bool in_aggregate) {
    auto n = std::make_unique<Node>();
    n->kind = Node::Kind::aggregate;
    if (word == "mean") {
      n->aggregate = Aggregate::mean;
    } else if (word == "max" || word == "worst") {
      n->aggregate = Aggregate::max;
    } else if (word == "min") {
      n->aggregate = Aggregate::min;
    } else if (word == "std") {
      n->aggregate = Aggregate::std;
    } else if (word.size() >= 2 && word[0] == 'p' &&
               word.find_first_not_of("0123456789.", 1) == std::string::npos) {
      double q = 0.0;
      const auto r = std::from_chars(word.data() + 1, word.data() + word.size(), q);
      if (r.ec != std::errc() || r.ptr != word.data() + word.size() || q < 0.0 || q > 100.0) {
        fail(fmt::format("'{}': a percentile is p0 to p100, e.g. p95", word), start);
      }
      n->aggregate = Aggregate::percentile;
      n->quantile = q / 100.0;
    } else {
      fail(fmt::format("'{}(': unknown function; the aggregates are mean, max (worst), min, std and pQ "
                       "(e.g. p95)", word),
           start);
    }
    if (in_aggregate) fail(fmt::format("'{}(' inside another aggregate; an aggregate is over plants, once", word), start);
    ++pos_;  // '('
    n->a = expression(true);
    if (!eat(')')) fail(fmt::format("'{}(' is not closed", word), start);
    return n;
  }

  Getter metric(const std::string& word, std::size_t start) {
    for (const auto& m : scalar_metrics()) {
      if (m.name == word) return m.get;
    }
    for (const auto& m : step_metrics()) {
      if (m.name != word) continue;
      if (!moves_) {
        fail(fmt::format("'{}': a step metric needs a reference of moves (reference.type = \"step\" or \"scurve\"); "
                         "this scenario's reference has none",
                         word),
             start);
      }
      return m.get;
    }
    for (const auto& m : loop_metrics()) {
      if (m.name != word) continue;
      needs_loop_ = true;
      return m.get;
    }
    // windows[K].max_abs_error_m / windows[K].rms_error_m
    if (word.rfind("windows[", 0) == 0) {
      const auto close = word.find(']');
      std::size_t k = 0;
      const auto r = std::from_chars(word.data() + 8, word.data() + (close == std::string::npos ? 8 : close), k);
      const std::string field = close == std::string::npos ? "" : word.substr(close + 1);
      if (close == std::string::npos || r.ec != std::errc() || r.ptr != word.data() + close ||
          (field != ".max_abs_error_m" && field != ".rms_error_m")) {
        fail(fmt::format("'{}': write windows[K].max_abs_error_m or windows[K].rms_error_m", word), start);
      }
      if (k >= windows_) {
        fail(fmt::format("'{}': the scenario has {} metrics window{} (metrics.windows){}", word, windows_,
                         windows_ == 1 ? "" : "s", windows_ == 0 ? "" : fmt::format(", windows[0] to windows[{}]", windows_ - 1)),
             start);
      }
      if (field == ".max_abs_error_m") {
        return [k](const PlantFigures& p) { return p.run->windows[k].max_abs_error_m; };
      }
      return [k](const PlantFigures& p) { return p.run->windows[k].rms_error_m; };
    }
    std::string guess;
    std::size_t best = 4;
    for (const auto& n : metric_names()) {
      // At least the difference of the lengths: a long word against short names costs nothing.
      if ((word.size() > n.size() ? word.size() - n.size() : n.size() - word.size()) >= best) continue;
      const std::size_t d = distance(word, n);
      if (d < best) {
        best = d;
        guess = n;
      }
    }
    std::string list;
    for (const auto& n : metric_names()) list.append(list.empty() ? "" : ", ").append(n);
    fail(fmt::format("'{}': unknown metric{}; the metrics are: {}", word,
                     guess.empty() ? std::string() : fmt::format(" (did you mean {}?)", guess), list),
         start);
  }

  const std::string& s_;
  std::size_t windows_;
  bool moves_;
  std::size_t offset_;
  std::size_t pos_ = 0;
  bool needs_loop_ = false;
};

}  // namespace

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& m : scalar_metrics()) v.push_back(m.name);
    for (const auto& m : step_metrics()) v.push_back(m.name);
    for (const auto& m : loop_metrics()) v.push_back(m.name);
    v.emplace_back("windows[K].max_abs_error_m");
    v.emplace_back("windows[K].rms_error_m");
    return v;
  }();
  return names;
}

MetricExpression::MetricExpression(const std::string& text, const MetricScope& scope) : text_(text) {
  Parser parser(text, scope, 0);
  root_ = parser.parse();
  needs_loop_ = parser.needs_loop();
}
MetricExpression::MetricExpression(MetricExpression&&) noexcept = default;
MetricExpression& MetricExpression::operator=(MetricExpression&&) noexcept = default;
MetricExpression::MetricExpression(const MetricExpression& o)
    : text_(o.text_), root_(o.root_->clone()), needs_loop_(o.needs_loop_) {}
MetricExpression& MetricExpression::operator=(const MetricExpression& o) {
  if (this != &o) {
    text_ = o.text_;
    root_ = o.root_->clone();
    needs_loop_ = o.needs_loop_;
  }
  return *this;
}
MetricExpression::~MetricExpression() = default;

double MetricExpression::evaluate(std::span<const PlantFigures> plants) const {
  if (plants.empty()) return std::nan("");
  return root_->over(plants);
}

namespace {
std::vector<PlantFigures> without_loop(std::span<const Metrics> plants) {
  std::vector<PlantFigures> v;
  v.reserve(plants.size());
  for (const Metrics& m : plants) v.push_back({&m, nullptr});
  return v;
}
}  // namespace

double MetricExpression::evaluate(std::span<const Metrics> plants) const { return evaluate(without_loop(plants)); }

namespace {

struct Split {
  std::string lhs, rhs;
  std::size_t rhs_offset = 0;
  bool less = true;
};

Split split_comparison(const std::string& text) {
  std::size_t at = std::string::npos;
  std::size_t len = 0;
  bool less = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c != '<' && c != '>' && c != '=') continue;
    if (c == '=' && !(i + 1 < text.size() && text[i + 1] == '=')) {
      throw ExpressionError(fmt::format("column {}: '=': a constraint compares with <= or >=", i + 1), i + 1);
    }
    if (at != std::string::npos) {
      throw ExpressionError(
          fmt::format("column {}: a second comparison; a constraint is one 'lhs <= rhs' or 'lhs >= rhs'", i + 1),
          i + 1);
    }
    at = i;
    less = c == '<';
    len = i + 1 < text.size() && text[i + 1] == '=' ? 2 : 1;
    if (c == '=') {
      throw ExpressionError(fmt::format("column {}: '==': an equality cannot be a constraint here; use <= or >=", i + 1),
                            i + 1);
    }
    i += len - 1;
  }
  if (at == std::string::npos) {
    throw ExpressionError("column 1: no comparison; a constraint reads e.g. 'chattering <= 0.05'", 1);
  }
  return {text.substr(0, at), text.substr(at + len), at + len, less};
}

}  // namespace

MetricConstraint::MetricConstraint(const std::string& text, const MetricScope& scope)
    : text_(text),
      lhs_([&] {
        const auto s = split_comparison(text);
        return MetricExpression(s.lhs, scope);
      }()),
      rhs_([&] {
        const auto s = split_comparison(text);
        try {
          return MetricExpression(s.rhs, scope);
        } catch (const ExpressionError& e) {
          // Columns of the right-hand side, counted in the whole text.
          const std::string what = e.what();
          const auto colon = what.find(':');
          const std::size_t col = e.column() + s.rhs_offset;
          throw ExpressionError(fmt::format("column {}{}", col, colon == std::string::npos ? "" : what.substr(colon)),
                                col);
        }
      }()),
      less_(split_comparison(text).less) {}

double MetricConstraint::violation(std::span<const PlantFigures> plants) const {
  const double l = lhs_.evaluate(plants);
  const double r = rhs_.evaluate(plants);
  return less_ ? l - r : r - l;
}
double MetricConstraint::violation(std::span<const Metrics> plants) const { return violation(without_loop(plants)); }

double MetricConstraint::scale(std::span<const PlantFigures> plants) const {
  const double r = std::abs(rhs_.evaluate(plants));
  return r > 0.0 && std::isfinite(r) ? r : 1.0;
}
double MetricConstraint::scale(std::span<const Metrics> plants) const { return scale(without_loop(plants)); }

}  // namespace ehs::tune
