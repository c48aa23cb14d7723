#pragma once
// Time-series CSV written by rank 0: a header line, then one row per record. Values
// are printed with 10 significant digits; the file is flushed after every row so a
// crashed run keeps everything up to its last record.
#include <cstdio>
#include <string>
#include <vector>

namespace rockdem {

class CsvWriter {
 public:
  CsvWriter() = default;
  // Only the rank with `active` true opens the file; others ignore all calls.
  // resume_after >= 0 (a restart from a checkpoint at that step): an existing file with the
  // same header keeps its rows whose first column is <= resume_after and is appended to.
  CsvWriter(const std::string& path, std::vector<std::string> columns, bool active, double resume_after = -1.0);
  // A restart of a run whose checkpoint was written when this file had `keep_rows` rows
  // (rows()): an existing file with the same header keeps its first keep_rows rows and is
  // appended to; without one (or with a different header) it starts afresh.
  static CsvWriter resume_rows(const std::string& path, std::vector<std::string> columns, bool active, long keep_rows);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  CsvWriter(CsvWriter&& o) noexcept;
  CsvWriter& operator=(CsvWriter&& o) noexcept;
  void row(const std::vector<double>& values);
  const std::vector<std::string>& columns() const { return columns_; }
  // Data rows in the file (those kept on a resume included); 0 on inactive ranks.
  long rows() const { return rows_; }

 private:
  std::FILE* f_ = nullptr;
  long rows_ = 0;
  std::vector<std::string> columns_;
};

// A CSV file of numbers as CsvWriter writes it, read back whole (a run's own output, for the
// summaries made at its end). Throws std::runtime_error naming the file when it cannot be
// read or a row has the wrong number of values.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  // Index of the named column; throws std::runtime_error when there is none.
  std::size_t column(const std::string& name) const;
};
CsvTable read_csv(const std::string& path);

}  // namespace rockdem
