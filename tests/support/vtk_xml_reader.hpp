// An independent reader of VTK XML files (reference for tests): the markup, and the data arrays
// in either encoding the writers use, decoded from the format's own description alone.
//
// It shares no code with src/io. The markup is read by a minimal XML parser, enough of XML 1.0
// for what the writers emit (elements, attributes, character data, the prolog) and strict about
// nesting, so that a malformed file fails the test. An ASCII DataArray is read with strtod. An
// appended one as VTK's format defines it: its offset attribute counts bytes from just after the
// "_" that opens <AppendedData encoding="raw">; there, with header_type="UInt64" and
// compressor="vtkZLibDataCompressor", a header of UInt64 words {number of blocks, uncompressed
// block size, uncompressed size of the last block (0 = a full one), compressed size of each block}
// precedes the blocks, each inflated with zlib's uncompress alone. Anything else in the layout
// (another header type, compressor or encoding, a block that does not inflate to its size, data
// that run past the appended block) throws std::runtime_error saying what.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace cylpack::reference {

struct XmlElement {
    std::string name;
    std::map<std::string, std::string> attributes;
    std::string text;
    std::vector<XmlElement> children;

    // Each throws std::runtime_error when the attribute, child or array is not there (once).
    const std::string& attribute(const std::string& key) const;
    long long integer_attribute(const std::string& key) const;
    std::vector<const XmlElement*> children_named(const std::string& child) const;
    const XmlElement& child(const std::string& child_name) const;
    const XmlElement& array(const std::string& array_name) const;  // a DataArray child by Name
};

// Parses a whole XML document; throws std::runtime_error at the first error, with its byte.
XmlElement parse_xml(std::string text);

// A VTK XML file: its markup, and (binary files) the raw bytes of its appended block.
struct VtkXmlDocument {
    XmlElement root;  // the VTKFile element
    bool has_appended_data = false;
    std::string appended;  // from just after the "_" to the end of the block's content
};

// Reads a VTK XML file. Where it has <AppendedData, the markup before it is parsed (closed as
// VTK's reader closes it) and the element's content kept as bytes; the file must end with
// "</AppendedData>\n</VTKFile>\n".
VtkXmlDocument read_vtk_xml(const std::filesystem::path& path);

// The layout of one appended, compressed DataArray, as its header gives it.
struct AppendedArray {
    std::uint64_t offset = 0;  // of its header in the appended block, bytes
    std::uint64_t block_count = 0;
    std::uint64_t block_size = 0;       // uncompressed, bytes
    std::uint64_t last_block_size = 0;  // uncompressed; 0 when the last block is full
    std::vector<std::uint64_t> compressed_sizes;
    std::uint64_t encoded_size = 0;  // header and blocks, bytes
    std::string bytes;               // the inflated data
};

// Decodes one format="appended" DataArray of the document.
AppendedArray decode_appended(const VtkXmlDocument& document, const XmlElement& array);

// Every value of a DataArray (ascii or appended; Float64, Float32, Int64, Int32, UInt8) as a
// double: exact for all but Int64 values beyond 2^53.
std::vector<double> array_values(const VtkXmlDocument& document, const XmlElement& array);

// NumberOfComponents, 1 when absent.
int array_components(const XmlElement& array);

}  // namespace cylpack::reference
