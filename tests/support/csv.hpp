// SPDX-License-Identifier: GPL-2.0-or-later
// Reads sift's CSV output in tests: '#' provenance lines, a header row, numeric rows ("nan"
// and "inf" included).
#pragma once

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "run_sift.hpp"

namespace sift::test {

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

inline Csv parse_csv(const std::string& text) {
  Csv c;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (c.header.empty()) {
      c.header = std::move(cells);
      continue;
    }
    std::vector<double> row;
    row.reserve(cells.size());
    for (const auto& s : cells) row.push_back(std::strtod(s.c_str(), nullptr));
    c.rows.push_back(std::move(row));
  }
  return c;
}

inline Csv read_csv(const std::string& path) { return parse_csv(slurp(path)); }

}  // namespace sift::test
