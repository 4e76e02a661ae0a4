// csv.hpp — the CSV files scarp reads (a subfaults file, a gauge record): a header row of column names, then one
// row of values per line, separated by commas; blank lines and lines starting with '#' are skipped.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace scarp {

// The cells of one line, each without its surrounding blanks; a trailing comma is one more (empty) cell.
std::vector<std::string> split_csv(const std::string& line);
// A blank line or a comment ('#' first): not a row.
bool csv_line_skipped(const std::string& line);
// The cell as a finite number, or nothing if it is not one (the whole cell must be the number).
std::optional<double> csv_number(const std::string& cell);

}  // namespace scarp
