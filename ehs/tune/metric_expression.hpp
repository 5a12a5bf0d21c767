#pragma once
/// \file The objective and the constraints of `ehsctl tune`: arithmetic over the metrics that
/// summary.json reports, with aggregates over the plants of a robust tuning.
///
///   expression  := term (('+' | '-') term)*
///   term        := unary (('*' | '/') unary)*
///   unary       := '-' unary | primary
///   primary     := number | metric | aggregate '(' expression ')' | '(' expression ')'
///   constraint  := expression ('<=' | '>=' | '<' | '>') expression
///
/// A metric is a summary.json name: every whole-run metric of the registry
/// (analysis/metric_registry.hpp) by its name or its alias (chattering, control_energy),
/// final_cycle.max_abs_error_m (alias final_cycle_error_m), final_cycle.rms_error_m,
/// windows[K].max_abs_error_m and windows[K].rms_error_m.
///
/// The step metrics (a step or S-curve reference, analysis/step_metrics.hpp), each the worst
/// over the moves: rise_time_s and settling_time_s (a move that never rises or never settles
/// counts its whole length, longer than any that did), overshoot_percent and
/// steady_state_error_m (|to − y| at the move's end).
///
/// The loop metrics, of the loop broken at the spool command at the tuning's operating point
/// (freq/margins.hpp; LoopFigures): gain_margin_db, phase_margin_deg, disk_margin (α),
/// peak_sensitivity (M_S), peak_complementary (M_T) and bandwidth_hz (the closed loop's −3 dB).
///
/// Aggregates reduce an expression over the plants of one candidate: mean, max (alias worst),
/// min, std and pQ (p95, p50, ...: the Q-th percentile, linear between order statistics).
/// Outside an aggregate a metric means its mean over the plants. With a single plant (a
/// nominal tuning) every aggregate of x is x itself, except std, which is 0.

#include <cstddef>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "ehs/core/analysis/metrics.hpp"

namespace ehs::tune {

/// A malformed expression: what is wrong and at which column (1-based) of the text.
class ExpressionError : public std::invalid_argument {
 public:
  ExpressionError(const std::string& what, std::size_t column)
      : std::invalid_argument(what), column_(column) {}
  [[nodiscard]] std::size_t column() const noexcept { return column_; }

 private:
  std::size_t column_;
};

/// Every metric name an expression may use, for messages and docs.
[[nodiscard]] const std::vector<std::string>& metric_names();

/// What the scenario offers an expression: the step metrics need a reference of moves, and a
/// windows[K] needs the K-th window.
struct MetricScope {
  MetricScope(std::size_t windows_ = 0, bool moves_ = false) noexcept  // NOLINT: a count is a scope
      : windows(windows_), moves(moves_) {}
  std::size_t windows = 0;  ///< metrics.windows of the scenario
  bool moves = false;       ///< the reference is made of moves (step, scurve)
};

/// The loop's figures at an operating point, as the loop metrics read them. An unstable
/// closed loop has no margin: its margins are −inf and its peaks +inf, so that every
/// requirement on them fails. No gain (phase) crossover in the band: the phase (gain) margin
/// is +inf (so an objective that maximises a margin, −phase_margin_deg, has no finite value
/// there and the candidate is not scored: require margins as constraints). An unstable loop's
/// bandwidth_hz is NaN; a closed loop that stays within 3 dB over the band has its top.
struct LoopFigures {
  double gain_margin_db = 0.0;
  double phase_margin_deg = 0.0;
  double disk_margin = 0.0;
  double peak_sensitivity = 0.0;
  double peak_complementary = 0.0;
  double bandwidth_hz = 0.0;
};

/// One plant of a candidate: its run's metrics and, when an expression reads loop metrics,
/// its loop's figures (null: not computed, and a loop metric reads NaN).
struct PlantFigures {
  const Metrics* run = nullptr;
  const LoopFigures* loop = nullptr;
};

class MetricExpression {
 public:
  /// Parses `text` for a scenario of `scope` (a windows[K] beyond its windows, a step metric
  /// without moves are refused). Throws ExpressionError.
  MetricExpression(const std::string& text, const MetricScope& scope);
  MetricExpression(MetricExpression&&) noexcept;
  MetricExpression& operator=(MetricExpression&&) noexcept;
  MetricExpression(const MetricExpression&);
  MetricExpression& operator=(const MetricExpression&);
  ~MetricExpression();

  /// The value over the metrics of one candidate's plants (at least one).
  [[nodiscard]] double evaluate(std::span<const PlantFigures> plants) const;
  /// The same without loop figures.
  [[nodiscard]] double evaluate(std::span<const Metrics> plants) const;
  [[nodiscard]] const std::string& text() const noexcept { return text_; }
  /// Whether it reads a loop metric (so the loop must be linearised for it).
  [[nodiscard]] bool needs_loop() const noexcept { return needs_loop_; }

  struct Node;

 private:
  std::string text_;
  std::unique_ptr<Node> root_;
  bool needs_loop_ = false;
};

/// `lhs OP rhs`, held as g = lhs − rhs ≤ 0 (or rhs − lhs for >=). Strict and non-strict
/// comparisons are the same to an optimiser.
class MetricConstraint {
 public:
  /// Throws ExpressionError for a text without exactly one comparison, or a malformed side.
  MetricConstraint(const std::string& text, const MetricScope& scope);

  /// g: ≤ 0 when the constraint holds.
  [[nodiscard]] double violation(std::span<const PlantFigures> plants) const;
  [[nodiscard]] double violation(std::span<const Metrics> plants) const;
  /// The scale g is measured against: |rhs| on these plants, or 1 when that is 0 (a
  /// penalty then weighs g / scale, so one weight fits constraints in different units).
  [[nodiscard]] double scale(std::span<const PlantFigures> plants) const;
  [[nodiscard]] double scale(std::span<const Metrics> plants) const;
  [[nodiscard]] const std::string& text() const noexcept { return text_; }
  [[nodiscard]] bool needs_loop() const noexcept { return lhs_.needs_loop() || rhs_.needs_loop(); }

 private:
  std::string text_;
  MetricExpression lhs_;
  MetricExpression rhs_;
  bool less_ = true;  // lhs <= rhs
};

}  // namespace ehs::tune
