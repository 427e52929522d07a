// A numeric CSV read in float, for the PX4 reference files of the px4 data set: one header line,
// comma-separated, "nan" for not applicable. The files write %.9g of floats, so each value parses
// back to the exact float PX4 used or produced. Fails the calling test on a missing file, a
// missing column or a malformed row.
#pragma once

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

namespace leeway::test {

struct FloatTable {
  std::map<std::string, int> column;
  std::vector<std::vector<float>> rows;
  float at(std::size_t row, const char* name) const {
    const auto it = column.find(name);
    if (it == column.end()) FAIL("no column " << name);
    return rows[row][static_cast<std::size_t>(it->second)];
  }
};

inline FloatTable read_float_table(const std::string& path) {
  FloatTable t;
  std::ifstream f(path);
  REQUIRE(f.good());
  std::string line;
  REQUIRE(std::getline(f, line));
  {
    std::stringstream ss(line);
    std::string name;
    int i = 0;
    while (std::getline(ss, name, ',')) t.column[name] = i++;
  }
  while (std::getline(f, line)) {
    std::vector<float> r;
    r.reserve(t.column.size());
    const char* s = line.c_str();
    while (*s != '\0') {
      char* end = nullptr;
      r.push_back(std::strtof(s, &end));  // "nan" parses as NaN
      REQUIRE(end != s);
      s = *end == ',' ? end + 1 : end;
    }
    REQUIRE(r.size() == t.column.size());
    t.rows.push_back(r);
  }
  return t;
}

}  // namespace leeway::test
