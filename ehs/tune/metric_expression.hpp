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

class MetricExpression {
 public:
  /// Parses `text`. `windows` is the number of metrics windows the scenario has (a
  /// windows[K] beyond it is refused). Throws ExpressionError.
  MetricExpression(const std::string& text, std::size_t windows);
  MetricExpression(MetricExpression&&) noexcept;
  MetricExpression& operator=(MetricExpression&&) noexcept;
  MetricExpression(const MetricExpression&);
  MetricExpression& operator=(const MetricExpression&);
  ~MetricExpression();

  /// The value over the metrics of one candidate's plants (at least one).
  [[nodiscard]] double evaluate(std::span<const Metrics> plants) const;
  [[nodiscard]] const std::string& text() const noexcept { return text_; }

  struct Node;

 private:
  std::string text_;
  std::unique_ptr<Node> root_;
};

/// `lhs OP rhs`, held as g = lhs − rhs ≤ 0 (or rhs − lhs for >=). Strict and non-strict
/// comparisons are the same to an optimiser.
class MetricConstraint {
 public:
  /// Throws ExpressionError for a text without exactly one comparison, or a malformed side.
  MetricConstraint(const std::string& text, std::size_t windows);

  /// g: ≤ 0 when the constraint holds.
  [[nodiscard]] double violation(std::span<const Metrics> plants) const;
  /// The scale g is measured against: |rhs| on these plants, or 1 when that is 0 (a
  /// penalty then weighs g / scale, so one weight fits constraints in different units).
  [[nodiscard]] double scale(std::span<const Metrics> plants) const;
  [[nodiscard]] const std::string& text() const noexcept { return text_; }

 private:
  std::string text_;
  MetricExpression lhs_;
  MetricExpression rhs_;
  bool less_ = true;  // lhs <= rhs
};

}  // namespace ehs::tune
