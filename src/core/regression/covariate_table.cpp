// Covariate table. See include/mopred/regression/covariate_table.hpp.
#include "mopred/regression/covariate_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace mopred::regression {

void CovariateTable::check_new(const std::string& name, std::size_t length) const {
  if (name.empty()) throw ParameterError("covariate table: a column name is empty");
  if (contains(name)) throw ParameterError("covariate table: the column '" + name + "' exists already");
  if (!columns_.empty() && length != rows_)
    throw ParameterError("covariate table: column '" + name + "' has " + std::to_string(length) +
                         " rows; expected " + std::to_string(rows_) + " like the columns before it");
}

void CovariateTable::add_numeric(std::string name, std::vector<double> values) {
  add_numeric(std::move(name),
              Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size())));
}

void CovariateTable::add_numeric(std::string name, const Eigen::Ref<const Eigen::VectorXd>& values) {
  const auto n = static_cast<std::size_t>(values.size());
  check_new(name, n);
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (!std::isfinite(values(i)))
      throw ParameterError("covariate table: column '" + name + "' holds a non-finite value at row " +
                           std::to_string(i + 1));
  rows_ = n;
  names_.push_back(std::move(name));
  columns_.push_back(Column{Type::Numeric, values, {}});
}

void CovariateTable::add_factor(std::string name, std::vector<std::string> values) {
  check_new(name, values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i].empty())
      throw ParameterError("covariate table: factor '" + name + "' has an empty level at row " +
                           std::to_string(i + 1));
  rows_ = values.size();
  names_.push_back(std::move(name));
  columns_.push_back(Column{Type::Factor, {}, std::move(values)});
}

bool CovariateTable::contains(std::string_view name) const noexcept {
  return std::find(names_.begin(), names_.end(), name) != names_.end();
}

std::string CovariateTable::describe_columns() const {
  if (names_.empty()) return "(no columns)";
  std::string out;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (i > 0) out += ", ";
    out += names_[i];
  }
  return out;
}

std::size_t CovariateTable::index_of(std::string_view name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end())
    throw ParameterError("covariate table: no column '" + std::string(name) + "'; columns: " +
                         describe_columns());
  return static_cast<std::size_t>(it - names_.begin());
}

CovariateTable::Type CovariateTable::type(std::string_view name) const {
  return columns_[index_of(name)].type;
}

const Eigen::VectorXd& CovariateTable::numeric(std::string_view name) const {
  const Column& c = columns_[index_of(name)];
  if (c.type != Type::Numeric)
    throw ParameterError("covariate table: column '" + std::string(name) + "' is a factor, not numeric");
  return c.numbers;
}

const std::vector<std::string>& CovariateTable::factor(std::string_view name) const {
  const Column& c = columns_[index_of(name)];
  if (c.type != Type::Factor)
    throw ParameterError("covariate table: column '" + std::string(name) + "' is numeric, not a factor");
  return c.strings;
}

std::vector<std::string> CovariateTable::levels(std::string_view name) const {
  std::vector<std::string> out = factor(name);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

CovariateTable CovariateTable::subset(const std::vector<std::size_t>& rows) const {
  for (std::size_t r : rows)
    if (r >= rows_)
      throw ParameterError("covariate table: subset row index " + std::to_string(r) +
                           " is out of range (the table has " + std::to_string(rows_) + " rows)");
  CovariateTable out;
  out.names_ = names_;
  out.rows_ = rows.size();
  for (const Column& c : columns_) {
    Column s{c.type, {}, {}};
    if (c.type == Type::Numeric) {
      s.numbers.resize(static_cast<Eigen::Index>(rows.size()));
      for (std::size_t i = 0; i < rows.size(); ++i)
        s.numbers(static_cast<Eigen::Index>(i)) = c.numbers(static_cast<Eigen::Index>(rows[i]));
    } else {
      s.strings.reserve(rows.size());
      for (std::size_t r : rows) s.strings.push_back(c.strings[r]);
    }
    out.columns_.push_back(std::move(s));
  }
  return out;
}

std::optional<double> numeric_value(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace mopred::regression
