#pragma once
// The paper's numbers, in one table (paper.cpp): what the shear summary, band.json and the
// campaign's results.json set beside the computed values. SI units, except where the unit says
// otherwise (degrees, D50s, darcy, mm: the paper's own units for those numbers).
#include <span>
#include <string_view>

namespace shearperm::paper {

struct Value {
  const char* name;
  double value;
  const char* unit;
  const char* where;  // where in the paper the number is stated
};

/// Every entry, in the table's order.
std::span<const Value> values();
/// The entry called `name`; throws std::out_of_range for a name the table lacks (a typo in the code).
const Value& entry(std::string_view name);
/// entry(name).value
double value(std::string_view name);

}  // namespace shearperm::paper
