// An independent reader of VTK XML files: a strict minimal XML parser and the appended-data
// decoder.
#include "support/vtk_xml_reader.hpp"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

namespace cylpack::reference {
namespace {

class XmlParser {
  public:
    explicit XmlParser(std::string text) : s_(std::move(text)) {}

    XmlElement parse_document() {
        skip_space();
        if (s_.compare(pos_, 5, "<?xml") == 0) {
            pos_ = s_.find("?>", pos_);
            if (pos_ == std::string::npos) fail("unterminated prolog");
            pos_ += 2;
        }
        skip_space();
        XmlElement root = parse_element();
        skip_space();
        if (pos_ != s_.size()) fail("text after the root element");
        return root;
    }

  private:
    [[noreturn]] void fail(const std::string& what) const {
        throw std::runtime_error("XML error at byte " + std::to_string(pos_) + ": " + what);
    }
    void skip_space() {
        while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    }
    void expect(char c) {
        if (pos_ >= s_.size() || s_[pos_] != c) fail(std::string("expected '") + c + "'");
        ++pos_;
    }
    std::string parse_name() {
        const std::size_t start = pos_;
        while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) ||
                                    s_[pos_] == '_' || s_[pos_] == ':' || s_[pos_] == '-')) {
            ++pos_;
        }
        if (pos_ == start) fail("expected a name");
        return s_.substr(start, pos_ - start);
    }
    std::string decode(const std::string& raw) const {
        static const std::pair<const char*, char> entities[] = {
            {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
        std::string out;
        for (std::size_t k = 0; k < raw.size();) {
            if (raw[k] == '<') fail("'<' in text or attribute");
            if (raw[k] != '&') {
                out += raw[k++];
                continue;
            }
            bool matched = false;
            for (const auto& [entity, c] : entities) {
                const std::string_view e(entity);
                if (raw.compare(k, e.size(), e) == 0) {
                    out += c;
                    k += e.size();
                    matched = true;
                    break;
                }
            }
            if (!matched) fail("unknown entity");
        }
        return out;
    }
    XmlElement parse_element() {
        expect('<');
        XmlElement element;
        element.name = parse_name();
        for (;;) {
            skip_space();
            if (pos_ >= s_.size()) fail("unterminated start tag");
            if (s_[pos_] == '/') {
                ++pos_;
                expect('>');
                return element;
            }
            if (s_[pos_] == '>') {
                ++pos_;
                break;
            }
            const std::string key = parse_name();
            skip_space();
            expect('=');
            skip_space();
            const char quote = s_[pos_];
            if (quote != '"' && quote != '\'') fail("unquoted attribute");
            const std::size_t end = s_.find(quote, ++pos_);
            if (end == std::string::npos) fail("unterminated attribute");
            if (!element.attributes.emplace(key, decode(s_.substr(pos_, end - pos_))).second) {
                fail("duplicate attribute " + key);
            }
            pos_ = end + 1;
        }
        for (;;) {
            const std::size_t lt = s_.find('<', pos_);
            if (lt == std::string::npos) fail("unterminated element " + element.name);
            element.text += decode(s_.substr(pos_, lt - pos_));
            pos_ = lt;
            if (s_.compare(pos_, 2, "</") == 0) {
                pos_ += 2;
                if (parse_name() != element.name) fail("mismatched end tag of " + element.name);
                skip_space();
                expect('>');
                return element;
            }
            element.children.push_back(parse_element());
        }
    }

    std::string s_;
    std::size_t pos_ = 0;
};

std::string read_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path.string());
    std::ostringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
}

bool is_space(std::string_view bytes) {
    return std::all_of(bytes.begin(), bytes.end(),
                       [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
}

std::size_t word_size(const std::string& type) {
    if (type == "Float64" || type == "Int64") return 8;
    if (type == "Float32" || type == "Int32") return 4;
    if (type == "UInt8") return 1;
    throw std::runtime_error("unsupported DataArray type " + type);
}

// One word of `size` (at most 8) bytes at `at` into `word`, in the machine's order: reversed when
// the file's order is the other.
void load_word(const char* at, std::size_t size, bool swap, char* word) {
    if (size > 8) throw std::logic_error("words are at most 8 bytes");
    for (std::size_t k = 0; k < size && k < 8; ++k) word[k] = at[swap ? size - 1 - k : k];
}

bool file_is_swapped(const XmlElement& root) {
    const std::string& order = root.attribute("byte_order");
    if (order != "LittleEndian" && order != "BigEndian") {
        throw std::runtime_error("unknown byte_order " + order);
    }
    return (order == "LittleEndian") != (std::endian::native == std::endian::little);
}

double word_value(const std::string& type, const char* word) {
    if (type == "Float64") {
        double v;
        std::memcpy(&v, word, sizeof v);
        return v;
    }
    if (type == "Float32") {
        float v;
        std::memcpy(&v, word, sizeof v);
        return v;
    }
    if (type == "Int64") {
        std::int64_t v;
        std::memcpy(&v, word, sizeof v);
        return static_cast<double>(v);
    }
    if (type == "Int32") {
        std::int32_t v;
        std::memcpy(&v, word, sizeof v);
        return v;
    }
    return static_cast<unsigned char>(word[0]);
}

}  // namespace

const std::string& XmlElement::attribute(const std::string& key) const {
    const auto found = attributes.find(key);
    if (found == attributes.end()) throw std::runtime_error(name + " has no " + key);
    return found->second;
}

long long XmlElement::integer_attribute(const std::string& key) const {
    return std::stoll(attribute(key));
}

std::vector<const XmlElement*> XmlElement::children_named(const std::string& child_name) const {
    std::vector<const XmlElement*> found;
    for (const XmlElement& c : children) {
        if (c.name == child_name) found.push_back(&c);
    }
    return found;
}

const XmlElement& XmlElement::child(const std::string& child_name) const {
    const auto found = children_named(child_name);
    if (found.size() != 1) {
        throw std::runtime_error(name + " has " + std::to_string(found.size()) + " " + child_name);
    }
    return *found.front();
}

const XmlElement& XmlElement::array(const std::string& array_name) const {
    for (const XmlElement& c : children) {
        if (c.name == "DataArray" && c.attribute("Name") == array_name) return c;
    }
    throw std::runtime_error(name + " has no DataArray " + array_name);
}

XmlElement parse_xml(std::string text) {
    return XmlParser(std::move(text)).parse_document();
}

VtkXmlDocument read_vtk_xml(const std::filesystem::path& path) {
    const std::string bytes = read_bytes(path);
    VtkXmlDocument document;
    const std::size_t appended_tag = bytes.find("<AppendedData");
    if (appended_tag == std::string::npos) {
        document.root = parse_xml(bytes);
        return document;
    }
    // As VTK's reader does: the markup ends with the element's opening tag, closed artificially.
    const std::size_t tag_end = bytes.find('>', appended_tag);
    if (tag_end == std::string::npos) throw std::runtime_error("unterminated <AppendedData");
    document.root = parse_xml(bytes.substr(0, tag_end) + "/></VTKFile>");
    const std::size_t underscore = bytes.find('_', tag_end);
    if (underscore == std::string::npos ||
        !is_space(std::string_view(bytes).substr(tag_end + 1, underscore - tag_end - 1))) {
        throw std::runtime_error("no '_' after <AppendedData> in " + path.string());
    }
    const std::string_view trailer = "</AppendedData>\n</VTKFile>\n";
    if (!bytes.ends_with(trailer) || bytes.size() < underscore + 1 + trailer.size()) {
        throw std::runtime_error(path.string() + " does not end with </AppendedData></VTKFile>");
    }
    document.has_appended_data = true;
    document.appended =
        bytes.substr(underscore + 1, bytes.size() - trailer.size() - underscore - 1);
    return document;
}

AppendedArray decode_appended(const VtkXmlDocument& document, const XmlElement& array) {
    const XmlElement& root = document.root;
    const std::string name = array.attribute("Name");
    if (array.attribute("format") != "appended") {
        throw std::runtime_error("DataArray " + name + " is not appended");
    }
    if (!document.has_appended_data) throw std::runtime_error("no AppendedData for " + name);
    if (root.child("AppendedData").attribute("encoding") != "raw") {
        throw std::runtime_error("AppendedData encoding is not raw");
    }
    if (root.attribute("header_type") != "UInt64") {
        throw std::runtime_error("header_type " + root.attribute("header_type") + ", not UInt64");
    }
    if (root.attribute("compressor") != "vtkZLibDataCompressor") {
        throw std::runtime_error("compressor " + root.attribute("compressor"));
    }
    const bool swap = file_is_swapped(root);
    const std::string& data = document.appended;

    AppendedArray out;
    out.offset = std::stoull(array.attribute("offset"));
    std::uint64_t at = out.offset;
    const auto header_word = [&]() {
        if (at + 8 > data.size()) {
            throw std::runtime_error("header of " + name + " runs past the appended data");
        }
        std::uint64_t word;
        load_word(data.data() + at, 8, swap, reinterpret_cast<char*>(&word));
        at += 8;
        return word;
    };
    out.block_count = header_word();
    out.block_size = header_word();
    out.last_block_size = header_word();
    if (out.block_count > data.size() / 8) {
        throw std::runtime_error(name + ": implausible block count " +
                                 std::to_string(out.block_count));
    }
    for (std::uint64_t b = 0; b < out.block_count; ++b)
        out.compressed_sizes.push_back(header_word());
    for (std::uint64_t b = 0; b < out.block_count; ++b) {
        const std::uint64_t compressed = out.compressed_sizes[b];
        const bool partial_last = b + 1 == out.block_count && out.last_block_size != 0;
        const std::uint64_t expected = partial_last ? out.last_block_size : out.block_size;
        if (at + compressed > data.size()) {
            throw std::runtime_error(name + ": block " + std::to_string(b) +
                                     " runs past the appended data");
        }
        std::string block(expected, '\0');
        uLongf inflated = static_cast<uLongf>(expected);
        const int status = uncompress(reinterpret_cast<Bytef*>(block.data()), &inflated,
                                      reinterpret_cast<const Bytef*>(data.data() + at),
                                      static_cast<uLong>(compressed));
        if (status != Z_OK || inflated != expected) {
            throw std::runtime_error(name + ": block " + std::to_string(b) +
                                     " does not inflate to " + std::to_string(expected) +
                                     " bytes (zlib status " + std::to_string(status) + ", got " +
                                     std::to_string(inflated) + ")");
        }
        out.bytes += block;
        at += compressed;
    }
    out.encoded_size = at - out.offset;
    return out;
}

std::vector<double> array_values(const VtkXmlDocument& document, const XmlElement& array) {
    const std::string& type = array.attribute("type");
    const std::string& format = array.attribute("format");
    std::vector<double> out;
    if (format == "ascii") {
        // As VTK reads them: Float32 text to the nearest float, not the nearest double.
        const bool single = type == "Float32";
        const char* p = array.text.c_str();
        for (;;) {
            char* end = nullptr;
            const double v = single ? std::strtof(p, &end) : std::strtod(p, &end);
            if (end == p) break;
            out.push_back(v);
            p = end;
        }
        if (!is_space(p)) {
            throw std::runtime_error("junk in ascii DataArray " + array.attribute("Name"));
        }
        return out;
    }
    if (format != "appended") throw std::runtime_error("unsupported format " + format);
    const std::string bytes = decode_appended(document, array).bytes;
    const std::size_t size = word_size(type);
    if (bytes.size() % size != 0) {
        throw std::runtime_error(array.attribute("Name") + ": " + std::to_string(bytes.size()) +
                                 " bytes is not a whole number of " + type);
    }
    const bool swap = file_is_swapped(document.root);
    char word[8];
    for (std::size_t k = 0; k < bytes.size(); k += size) {
        load_word(bytes.data() + k, size, swap, word);
        out.push_back(word_value(type, word));
    }
    return out;
}

int array_components(const XmlElement& array) {
    const auto found = array.attributes.find("NumberOfComponents");
    return found == array.attributes.end() ? 1 : std::stoi(found->second);
}

}  // namespace cylpack::reference
