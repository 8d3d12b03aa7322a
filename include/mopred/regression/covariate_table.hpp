#pragma once
/// @file covariate_table.hpp
/// The covariates of n motions (one row each): named columns, numeric (stature_m, target
/// coordinates, age) or factors (string-valued: sex, subject). Built column by column, then
/// read by design_matrix (design_matrix.hpp). A factor's levels are its distinct strings in byte
/// order (R's sort() in the C locale); the first is the baseline of the treatment contrasts.
///
/// Usage:
///   CovariateTable t;
///   t.add_numeric("stature", {1.71, 1.64, 1.80});
///   t.add_factor("sex", {"f", "m", "m"});
///
/// Checks (ParameterError, naming the column and row): empty or duplicate names, a column whose
/// length differs from the earlier ones, non-finite numbers, empty factor strings. Pure
/// computation; a const table may be shared between threads.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mopred/error.hpp"

namespace mopred::regression {

class CovariateTable {
 public:
  enum class Type { Numeric, Factor };

  /// Adds a numeric column. Throws ParameterError on a bad or repeated name, a length different
  /// from the table's rows (once a column exists), or a NaN/inf value (naming its row).
  void add_numeric(std::string name, std::vector<double> values);
  /// Same from an Eigen vector.
  void add_numeric(std::string name, const Eigen::Ref<const Eigen::VectorXd>& values);
  /// Adds a factor column (each string one level). Throws ParameterError on a bad or repeated
  /// name, a wrong length or an empty string (naming its row).
  void add_factor(std::string name, std::vector<std::string> values);

  /// Number of rows (motions); 0 before the first column.
  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }
  /// Column names in the order they were added.
  [[nodiscard]] const std::vector<std::string>& names() const noexcept { return names_; }
  [[nodiscard]] bool contains(std::string_view name) const noexcept;
  /// The type of a column. Throws ParameterError for an unknown name, listing the columns.
  [[nodiscard]] Type type(std::string_view name) const;
  /// A numeric column. Throws ParameterError for an unknown name or a factor column.
  [[nodiscard]] const Eigen::VectorXd& numeric(std::string_view name) const;
  /// A factor column. Throws ParameterError for an unknown name or a numeric column.
  [[nodiscard]] const std::vector<std::string>& factor(std::string_view name) const;
  /// The distinct values of a factor column in byte order (R's levels of factor(x) in the C
  /// locale). Throws as factor().
  [[nodiscard]] std::vector<std::string> levels(std::string_view name) const;

  /// The table restricted to `rows` (indices into this table, in the given order; repeats
  /// allowed), e.g. the motions of one target region. Throws ParameterError on an index >= rows().
  [[nodiscard]] CovariateTable subset(const std::vector<std::size_t>& rows) const;

  /// "stature, target_x, sex" (for error messages).
  [[nodiscard]] std::string describe_columns() const;

 private:
  struct Column {
    Type type;
    Eigen::VectorXd numbers;
    std::vector<std::string> strings;
  };
  std::size_t index_of(std::string_view name) const;  // throws when absent
  void check_new(const std::string& name, std::size_t length) const;

  std::size_t rows_ = 0;
  std::vector<std::string> names_;
  std::vector<Column> columns_;
};

/// A covariate value given as text (a metadata label): the number it spells in full (strtod, the
/// whole text, finite), or nullopt (empty, trailing characters, NaN, inf) — then it is a factor
/// level. Shared by `mopred regress` and the evaluation's regression method.
[[nodiscard]] std::optional<double> numeric_value(const std::string& text);

}  // namespace mopred::regression
