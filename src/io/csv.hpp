// A small CSV reader and writer (RFC 4180 with a header row) for the files cylpack exchanges.
#pragma once

#include <cstddef>
#include <filesystem>
#include <istream>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cylpack::io {

// A malformed CSV text; `line` is 1-based (0 when no line applies, e.g. an empty text).
class CsvError : public std::runtime_error {
  public:
    CsvError(std::size_t line, const std::string& message)
        : std::runtime_error(message), line_(line) {}
    std::size_t line() const { return line_; }

  private:
    std::size_t line_;
};

struct CsvRecord {
    std::size_t line = 0;  // 1-based line on which the record starts (quoted fields may span more)
    std::vector<std::string> fields;
};

struct CsvTable {
    CsvRecord header;
    std::vector<CsvRecord> rows;
};

// Parses CSV text: fields separated by commas, records by LF or CRLF; a field may be enclosed in
// double quotes, inside which commas, line breaks and doubled quotes ("") are literal. Blank lines
// (empty or only spaces and tabs) are skipped wherever they are, so a one-column file cannot
// hold empty values; a leading UTF-8 byte-order mark is dropped. Unquoted fields are kept
// verbatim, spaces included. The first record is the header; every other record must have as
// many fields as it. Throws CsvError naming the line for an empty text, an unterminated quote, a
// stray quote, text after a closing quote, or a record with the wrong number of fields.
CsvTable parse_csv(std::string_view text);

// Reads CSV text from a stream one record at a time, holding only that record: the format of
// parse_csv and its errors, found as the reading reaches them. The constructor reads the header
// (CsvError for a text with none); next() reads the next record into row and returns false at
// the end, throwing CsvError for a malformed one or one whose field count is not the header's.
class CsvReader {
  public:
    explicit CsvReader(std::istream& in);
    ~CsvReader();
    CsvReader(const CsvReader&) = delete;
    CsvReader& operator=(const CsvReader&) = delete;
    const CsvRecord& header() const { return header_; }
    bool next(CsvRecord& row);

  private:
    struct Source;
    std::unique_ptr<Source> source_;
    std::size_t line_ = 1;
    CsvRecord header_;
};

// Reads and parses a whole file; throws std::runtime_error (not CsvError) when it cannot be read.
CsvTable read_csv_file(const std::filesystem::path& path);

// The field as it must appear in a CSV file: quoted, with quotes doubled, when it holds a comma,
// quote, line break or leading/trailing space or tab.
std::string csv_escape(std::string_view field);

// Writes one record terminated by "\n"; a record of one empty field is written as "" so that it
// does not read back as a blank line.
void write_csv_record(std::ostream& out, const std::vector<std::string>& fields);

// The shortest decimal text that reads back as exactly `value` (std::to_chars), with -0 as 0.
std::string format_number(double value);

// The field without leading and trailing spaces and tabs.
std::string_view trim_field(std::string_view field);

// The text between double quotes, for error messages.
std::string quoted(std::string_view text);

// A whole field (spaces around it allowed, a leading '+' too) as a finite double; otherwise false
// with the reason in `problem` ("malformed number "abc"", out of range, non-finite).
bool parse_number(std::string_view field, double& value, std::string& problem);

}  // namespace cylpack::io
