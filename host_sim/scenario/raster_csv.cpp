#include "scenario/raster_csv.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>

#include "scenario/file_text.hpp"
#include "scenario/number_text.hpp"
#include "scenario/raster_value_check.hpp"

namespace dfcov::sim::scenario_read {

namespace {

// A wrong raster is often wrong everywhere; a few lines of messages say enough.
constexpr std::size_t kMaxErrorsPerFile = 20;

bool is_blank(char c) { return c == ' ' || c == '\t'; }

// Trims blanks; `offset` is advanced by what was cut on the left.
std::string_view trim(std::string_view s, std::size_t& offset) {
  while (!s.empty() && is_blank(s.front())) {
    s.remove_prefix(1);
    ++offset;
  }
  while (!s.empty() && (is_blank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::optional<double> parse_number(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);  // from_chars rejects '+'
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

class CsvReport {
 public:
  CsvReport(const std::string& path, Place anchor, Diagnostics& diag)
      : path_(path), anchor_(anchor), diag_(diag) {}
  void error(int line, int column, const std::string& message) {
    ++count_;
    if (count_ <= kMaxErrorsPerFile) {
      diag_.error_in(path_, Place{line, column}, anchor_, message);
    } else if (count_ == kMaxErrorsPerFile + 1) {
      diag_.error_in(path_, Place{line, column}, anchor_, "further errors in this file are not shown");
    }
  }
  bool clean() const { return count_ == 0; }

 private:
  const std::string& path_;
  Place anchor_;
  Diagnostics& diag_;
  std::size_t count_ = 0;
};

}  // namespace

std::optional<std::vector<float>> parse_raster_csv(const std::string& text,
                                                   const std::string& csv_path, std::int32_t cols,
                                                   std::int32_t rows, Place anchor,
                                                   Diagnostics& diag) {
  CsvReport report(csv_path, anchor, diag);
  // Built once per thread, not per file: it holds a whole map (half a megabyte, zeroed), and
  // building it for every parse was what made the loader's fuzz target slow (docs/fuzzing.md).
  static thread_local RasterValueCheck value_check;
  const std::size_t cell_count = static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows);
  std::vector<float> values(cell_count, 0.0f);
  std::string_view rest(text);
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);  // a UTF-8 byte-order mark

  std::int32_t file_row = 0;  // data rows seen; 0 is the top of the map
  int line = 0;
  while (!rest.empty()) {
    ++line;
    const std::size_t end = rest.find('\n');
    std::string_view raw = rest.substr(0, end);
    rest.remove_prefix(end == std::string_view::npos ? rest.size() : end + 1);
    std::size_t offset = 0;
    const std::string_view content = trim(raw, offset);
    if (content.empty() || content.front() == '#') continue;
    if (file_row == rows) {
      report.error(line, 0, "more rows than the grid's " + std::to_string(rows) +
                                " (world height / cell_m)");
      break;
    }
    const std::int32_t map_row = rows - 1 - file_row;  // the first line is the top row
    std::int32_t col = 0;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = raw.find(',', start);
      std::size_t field_offset = start;
      const std::string_view field =
          trim(raw.substr(start, comma == std::string_view::npos ? raw.size() - start : comma - start),
               field_offset);
      const int column = static_cast<int>(field_offset) + 1;
      const std::optional<double> number = parse_number(field);
      if (!number) {
        report.error(line, column, field.empty() ? std::string("empty value")
                                                 : "'" + std::string(field) + "' is not a number");
      } else if (std::fabs(*number) > static_cast<double>(std::numeric_limits<float>::max())) {
        report.error(line, column, "value " + std::string(field) + " is beyond the range of a float");
      } else {
        const float value = static_cast<float>(*number);
        const Status status = value_check.check(value);
        if (status == Status::not_finite) {
          report.error(line, column, "value " + std::string(field) + " is not finite");
        } else if (!is_ok(status)) {
          report.error(line, column, "value " + std::string(field) + " must be ≥ 0 (it is a density)");
        } else if (col < cols) {
          values[static_cast<std::size_t>(map_row) * static_cast<std::size_t>(cols) +
                 static_cast<std::size_t>(col)] = value;
        }
      }
      ++col;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (col != cols) {
      report.error(line, 0, "expected " + std::to_string(cols) + " values (the grid's columns), got " +
                                std::to_string(col));
    }
    ++file_row;
  }
  if (file_row < rows) {
    report.error(0, 0, "has " + std::to_string(file_row) + (file_row == 1 ? " row" : " rows") +
                           " of values, the grid needs " + std::to_string(rows) +
                           " (world height / cell_m)");
  }
  if (!report.clean()) return std::nullopt;
  return values;
}

std::optional<std::vector<float>> read_raster_csv(const std::string& csv_path, std::int32_t cols,
                                                  std::int32_t rows, const std::string& key_path,
                                                  Place anchor, Diagnostics& diag) {
  std::string reason;
  const std::optional<std::string> text = read_file_text(csv_path, reason);
  if (!text) {
    diag.error(anchor, key_path + ": cannot read the raster file '" + csv_path + "': " + reason);
    return std::nullopt;
  }
  return parse_raster_csv(*text, csv_path, cols, rows, anchor, diag);
}

}  // namespace dfcov::sim::scenario_read
