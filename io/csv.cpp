#include "io/csv.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace rockdem {

CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> columns, bool active, double resume_after)
    : columns_(std::move(columns)) {
  if (!active) return;
  const std::string header = fmt::format("{}", fmt::join(columns_, ","));
  if (resume_after >= 0.0) {
    std::ifstream in(path);
    std::string line;
    std::vector<std::string> keep;
    if (in && std::getline(in, line) && line == header) {
      while (std::getline(in, line))
        if (!line.empty() && std::strtod(line.c_str(), nullptr) <= resume_after) keep.push_back(line);
      in.close();
      f_ = std::fopen(path.c_str(), "w");
      if (!f_) throw std::runtime_error(fmt::format("{}: cannot open for writing", path));
      std::fputs((header + "\n").c_str(), f_);
      for (const auto& l : keep) std::fputs((l + "\n").c_str(), f_);
      std::fflush(f_);
      rows_ = static_cast<long>(keep.size());
      return;
    }
  }
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error(fmt::format("{}: cannot open for writing", path));
  std::fputs(fmt::format("{}\n", fmt::join(columns_, ",")).c_str(), f_);
  std::fflush(f_);
}

CsvWriter CsvWriter::resume_rows(const std::string& path, std::vector<std::string> columns, bool active,
                                 long keep_rows) {
  CsvWriter w;
  w.columns_ = std::move(columns);
  if (!active) return w;
  const std::string header = fmt::format("{}", fmt::join(w.columns_, ","));
  std::vector<std::string> keep;
  {
    std::ifstream in(path);
    std::string line;
    if (in && std::getline(in, line) && line == header)
      while (static_cast<long>(keep.size()) < keep_rows && std::getline(in, line)) keep.push_back(line);
  }
  w.f_ = std::fopen(path.c_str(), "w");
  if (!w.f_) throw std::runtime_error(fmt::format("{}: cannot open for writing", path));
  std::fputs((header + "\n").c_str(), w.f_);
  for (const auto& l : keep) std::fputs((l + "\n").c_str(), w.f_);
  std::fflush(w.f_);
  w.rows_ = static_cast<long>(keep.size());
  return w;
}

CsvWriter::~CsvWriter() {
  if (f_) std::fclose(f_);
}

CsvWriter::CsvWriter(CsvWriter&& o) noexcept
    : f_(std::exchange(o.f_, nullptr)), rows_(std::exchange(o.rows_, 0)), columns_(std::move(o.columns_)) {}

CsvWriter& CsvWriter::operator=(CsvWriter&& o) noexcept {
  if (this != &o) {
    if (f_) std::fclose(f_);
    f_ = std::exchange(o.f_, nullptr);
    rows_ = std::exchange(o.rows_, 0);
    columns_ = std::move(o.columns_);
  }
  return *this;
}

void CsvWriter::row(const std::vector<double>& values) {
  if (!f_) return;
  if (values.size() != columns_.size())
    throw std::logic_error(fmt::format("CSV row has {} values for {} columns", values.size(), columns_.size()));
  std::string line;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k) line += ',';
    line += fmt::format("{:.10g}", values[k]);
  }
  line += '\n';
  std::fputs(line.c_str(), f_);
  std::fflush(f_);
  ++rows_;
}

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return k;
  throw std::runtime_error(fmt::format("CSV table has no column '{}'", name));
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open for reading", path));
  CsvTable t;
  std::string line, cell;
  if (!std::getline(in, line)) throw std::runtime_error(fmt::format("{}: empty, no header", path));
  for (std::istringstream head(line); std::getline(head, cell, ',');) t.columns.push_back(cell);
  long number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::vector<double> row;
    for (std::istringstream cells(line); std::getline(cells, cell, ',');) {
      char* end = nullptr;
      row.push_back(std::strtod(cell.c_str(), &end));
      if (end == cell.c_str()) throw std::runtime_error(fmt::format("{}:{}: '{}' is not a number", path, number, cell));
    }
    if (row.size() != t.columns.size())
      throw std::runtime_error(
          fmt::format("{}:{}: {} values for {} columns", path, number, row.size(), t.columns.size()));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace rockdem
