// A small CSV reader and writer (RFC 4180 with a header row) for the files cylpack exchanges.
#include "io/csv.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <istream>
#include <memory>
#include <sstream>
#include <string_view>

namespace cylpack::io {
namespace {

bool is_blank(std::string_view s) {
    return s.find_first_not_of(" \t") == std::string_view::npos;
}

bool is_record_end(char c) {
    return c == '\n' || c == '\r';
}

}  // namespace

namespace {

// The text of a CSV file one character at a time: peek() is the next one (-1 at the end),
// advance() moves past it.
class TextSource {
  public:
    explicit TextSource(std::string_view text) : text_(text) {
        // Spreadsheet programs often start UTF-8 files with a byte-order mark; it is not data.
        constexpr std::string_view bom = "\xEF\xBB\xBF";
        if (text_.starts_with(bom)) text_.remove_prefix(bom.size());
    }
    int peek() const { return i_ < text_.size() ? static_cast<unsigned char>(text_[i_]) : -1; }
    void advance() { ++i_; }

  private:
    std::string_view text_;
    std::size_t i_ = 0;
};

class StreamSource {
  public:
    explicit StreamSource(std::istream& in) : buffer_(in.rdbuf()) {
        constexpr std::string_view bom = "\xEF\xBB\xBF";
        while (pending_.size() < bom.size() && buffer_ != nullptr) {
            const int c = buffer_->sbumpc();
            if (c == std::char_traits<char>::eof()) break;
            pending_.push_back(static_cast<char>(c));
            if (!bom.starts_with(pending_)) break;
        }
        if (pending_ == bom) pending_.clear();
    }
    int peek() const {
        if (next_ < pending_.size()) return static_cast<unsigned char>(pending_[next_]);
        if (buffer_ == nullptr) return -1;
        const int c = buffer_->sgetc();
        return c == std::char_traits<char>::eof() ? -1 : c;
    }
    void advance() {
        if (next_ < pending_.size())
            ++next_;
        else if (buffer_ != nullptr)
            buffer_->sbumpc();
    }

  private:
    std::streambuf* buffer_;
    std::string pending_;  // what the byte-order-mark check read that was not one
    std::size_t next_ = 0;
};

// The next record of source into record (not blank: blank lines are skipped); false at the end.
// line is the 1-based line the source is at, kept between calls.
template <class Source>
bool read_record(Source& in, std::size_t& line, CsvRecord& record) {
    while (in.peek() >= 0) {
        record.line = line;
        record.fields.clear();
        bool any_quoted = false;
        while (true) {
            std::string field;
            const std::size_t field_number = record.fields.size() + 1;
            if (in.peek() == '"') {
                any_quoted = true;
                const std::size_t opened_on = line;
                in.advance();
                while (true) {
                    const int c = in.peek();
                    if (c < 0) {
                        throw CsvError(opened_on, "field " + std::to_string(field_number) +
                                                      ": quoted field is never closed");
                    }
                    in.advance();
                    if (c == '"') {
                        if (in.peek() == '"') {
                            field += '"';
                            in.advance();
                            continue;
                        }
                        break;
                    }
                    field += static_cast<char>(c);
                    // A line break inside quotes is data, but later lines still count.
                    if (c == '\n' || (c == '\r' && in.peek() != '\n')) ++line;
                }
                const int after = in.peek();
                if (after >= 0 && after != ',' && !is_record_end(static_cast<char>(after))) {
                    throw CsvError(line, "field " + std::to_string(field_number) +
                                             ": unexpected text after the closing quote");
                }
            } else {
                for (int c = in.peek(); c >= 0 && c != ',' && !is_record_end(static_cast<char>(c));
                     c = in.peek()) {
                    if (c == '"') {
                        throw CsvError(line, "field " + std::to_string(field_number) +
                                                 ": quote inside an unquoted field (enclose "
                                                 "the field in quotes and double the quote)");
                    }
                    field += static_cast<char>(c);
                    in.advance();
                }
            }
            record.fields.push_back(std::move(field));
            if (in.peek() == ',') {
                in.advance();
                continue;
            }
            // End of record: CRLF, LF, a lone CR, or the end of the text.
            if (const int c = in.peek(); c >= 0) {
                in.advance();
                if (c == '\r' && in.peek() == '\n') in.advance();
                ++line;
            }
            break;
        }
        if (!any_quoted && record.fields.size() == 1 && is_blank(record.fields.front())) continue;
        return true;
    }
    return false;
}

void check_field_count(const CsvRecord& record, std::size_t expected) {
    const std::size_t found = record.fields.size();
    if (found != expected) {
        throw CsvError(record.line, (found < expected ? "too few fields: " : "too many fields: ") +
                                        std::to_string(found) + " where the header has " +
                                        std::to_string(expected));
    }
}

}  // namespace

CsvTable parse_csv(std::string_view text) {
    TextSource in(text);
    std::size_t line = 1;
    std::vector<CsvRecord> records;
    CsvRecord record;
    while (read_record(in, line, record)) records.push_back(std::move(record));

    if (records.empty()) throw CsvError(0, "empty file: no header row");
    CsvTable table;
    table.header = std::move(records.front());
    const std::size_t expected = table.header.fields.size();
    for (std::size_t k = 1; k < records.size(); ++k) check_field_count(records[k], expected);
    table.rows.assign(std::make_move_iterator(records.begin() + 1),
                      std::make_move_iterator(records.end()));
    return table;
}

struct CsvReader::Source : StreamSource {
    using StreamSource::StreamSource;
};

CsvReader::CsvReader(std::istream& in) : source_(std::make_unique<Source>(in)) {
    if (!read_record(*source_, line_, header_)) throw CsvError(0, "empty file: no header row");
}

CsvReader::~CsvReader() = default;

bool CsvReader::next(CsvRecord& row) {
    if (!read_record(*source_, line_, row)) return false;
    check_field_count(row, header_.fields.size());
    return true;
}

CsvTable read_csv_file(const std::filesystem::path& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        throw std::runtime_error("cannot read '" + path.string() + "': it is a directory");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw std::runtime_error("cannot open '" + path.string() + "': " + std::strerror(errno));
    }
    std::ostringstream content;
    content << in.rdbuf();
    if (in.bad()) throw std::runtime_error("cannot read '" + path.string() + "'");
    return parse_csv(content.str());
}

std::string csv_escape(std::string_view field) {
    const bool needs_quotes = field.find_first_of(",\"\r\n") != std::string_view::npos ||
                              (!field.empty() && (field.front() == ' ' || field.front() == '\t' ||
                                                  field.back() == ' ' || field.back() == '\t'));
    if (!needs_quotes) return std::string(field);
    std::string quoted = "\"";
    for (const char c : field) {
        if (c == '"') quoted += '"';
        quoted += c;
    }
    quoted += '"';
    return quoted;
}

void write_csv_record(std::ostream& out, const std::vector<std::string>& fields) {
    if (fields.size() == 1 && fields.front().empty()) {
        out << "\"\"\n";
        return;
    }
    for (std::size_t k = 0; k < fields.size(); ++k) {
        if (k > 0) out << ',';
        out << csv_escape(fields[k]);
    }
    out << '\n';
}

std::string format_number(double value) {
    if (value == 0.0) value = 0.0;  // "-0" would surprise readers of a table of results
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

std::string_view trim_field(std::string_view s) {
    const auto first = s.find_first_not_of(" \t");
    if (first == std::string_view::npos) return {};
    const auto last = s.find_last_not_of(" \t");
    return s.substr(first, last - first + 1);
}

// Appended piecewise: "\"" + std::string(...) trips GCC 12's false -Wrestrict (PR 105329).
std::string quoted(std::string_view text) {
    std::string out(1, '"');
    out.append(text);
    out.push_back('"');
    return out;
}

// A whole field as a finite double; otherwise false with the reason in `problem`.
bool parse_number(std::string_view field, double& value, std::string& problem) {
    std::string_view text = trim_field(field);
    if (text.empty()) {
        problem = "empty field where a number is expected";
        return false;
    }
    // from_chars refuses the leading '+' that many writers emit.
    if (text.size() > 1 && text.front() == '+' && text[1] != '-' && text[1] != '+') {
        text.remove_prefix(1);
    }
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec == std::errc::invalid_argument || ptr != end) {
        problem = "malformed number " + quoted(field);
        return false;
    }
    if (ec == std::errc::result_out_of_range) {
        // Overflow and underflow both land here; an underflow to a tiny value is harmless.
        value = std::strtod(std::string(text).c_str(), nullptr);
        if (std::isinf(value)) {
            problem = "number " + quoted(field) + " is out of the range of double";
            return false;
        }
    }
    if (!std::isfinite(value)) {
        problem = "non-finite number " + quoted(field);
        return false;
    }
    return true;
}

}  // namespace cylpack::io
