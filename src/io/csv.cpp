// A small CSV reader and writer (RFC 4180 with a header row) for the files cylpack exchanges.
#include "io/csv.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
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

CsvTable parse_csv(std::string_view text) {
    // Spreadsheet programs often start UTF-8 files with a byte-order mark; it is not data.
    constexpr std::string_view bom = "\xEF\xBB\xBF";
    if (text.starts_with(bom)) text.remove_prefix(bom.size());

    std::vector<CsvRecord> records;
    std::size_t line = 1;
    std::size_t i = 0;
    const std::size_t n = text.size();
    while (i < n) {
        CsvRecord record;
        record.line = line;
        bool any_quoted = false;
        while (true) {
            std::string field;
            const std::size_t field_number = record.fields.size() + 1;
            if (i < n && text[i] == '"') {
                any_quoted = true;
                const std::size_t opened_on = line;
                ++i;
                while (true) {
                    if (i >= n) {
                        throw CsvError(opened_on, "field " + std::to_string(field_number) +
                                                      ": quoted field is never closed");
                    }
                    const char c = text[i];
                    if (c == '"') {
                        if (i + 1 < n && text[i + 1] == '"') {
                            field += '"';
                            i += 2;
                            continue;
                        }
                        ++i;
                        break;
                    }
                    // A line break inside quotes is data, but later lines still count.
                    if (c == '\n' || (c == '\r' && (i + 1 >= n || text[i + 1] != '\n'))) ++line;
                    field += c;
                    ++i;
                }
                if (i < n && text[i] != ',' && !is_record_end(text[i])) {
                    throw CsvError(line, "field " + std::to_string(field_number) +
                                             ": unexpected text after the closing quote");
                }
            } else {
                while (i < n && text[i] != ',' && !is_record_end(text[i])) {
                    if (text[i] == '"') {
                        throw CsvError(line, "field " + std::to_string(field_number) +
                                                 ": quote inside an unquoted field (enclose "
                                                 "the field in quotes and double the quote)");
                    }
                    field += text[i];
                    ++i;
                }
            }
            record.fields.push_back(std::move(field));
            if (i < n && text[i] == ',') {
                ++i;
                continue;
            }
            // End of record: CRLF, LF, a lone CR, or the end of the text.
            if (i < n) {
                if (text[i] == '\r' && i + 1 < n && text[i + 1] == '\n') ++i;
                ++i;
                ++line;
            }
            break;
        }
        if (!any_quoted && record.fields.size() == 1 && is_blank(record.fields.front())) continue;
        records.push_back(std::move(record));
    }

    if (records.empty()) throw CsvError(0, "empty file: no header row");
    CsvTable table;
    table.header = std::move(records.front());
    const std::size_t expected = table.header.fields.size();
    for (std::size_t k = 1; k < records.size(); ++k) {
        const std::size_t found = records[k].fields.size();
        if (found != expected) {
            throw CsvError(records[k].line,
                           (found < expected ? "too few fields: " : "too many fields: ") +
                               std::to_string(found) + " where the header has " +
                               std::to_string(expected));
        }
    }
    table.rows.assign(std::make_move_iterator(records.begin() + 1),
                      std::make_move_iterator(records.end()));
    return table;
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
